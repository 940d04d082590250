#include "wake/rotor_wake.hpp"

#include <algorithm>
#include <cmath>

#include "wake/vortex_core.hpp"

namespace dustwake::wake {

BladeRelease release_from_sections(const rotor::RotorGeometry& g,
                                   const std::vector<rotor::Section>& sections, TrailedModel model,
                                   double tip_core_r0) {
  const int n = g.panels();
  const auto& node_r = g.node_r();
  BladeRelease rel;
  if (model == TrailedModel::full_sheet) {
    rel.node_r = node_r;
    for (const auto& s : sections) rel.gamma.push_back(s.gamma);
    rel.r0.assign(node_r.size(), tip_core_r0);
    rel.bound_gamma = rel.gamma;
    for (int j = 0; j <= n; ++j) rel.rolls_into.push_back(j);
    for (int j = 0; j < n; ++j) rel.strip_source.push_back(j);
    return rel;
  }
  // Betz roll-up (Betz 1932; Leishman, Principles of Helicopter Aerodynamics, sec. 10.6):
  // the peak splits the trailed vorticity gamma_j = Gamma_{j-1} - Gamma_j into an outboard
  // part (the tip vortex, total Gamma_max) and an inboard part (the root vortex, -Gamma_max),
  // each released at its centroid. The peak is taken in the sense of the total lift.
  double total = 0.0;
  for (const auto& s : sections) total += s.gamma;
  const double sense = total >= 0.0 ? 1.0 : -1.0;
  int peak = 0;
  for (int i = 1; i < n; ++i) {
    if (sense * sections[i].gamma > sense * sections[peak].gamma) peak = i;
  }
  const double gmax = sections[peak].gamma;
  auto trailed = [&](int j) {
    const double inboard = j > 0 ? sections[j - 1].gamma : 0.0;
    const double outboard = j < n ? sections[j].gamma : 0.0;
    return inboard - outboard;
  };
  double tip_moment = 0.0, tip_weight = 0.0, root_moment = 0.0, root_weight = 0.0;
  for (int j = 0; j <= n; ++j) {
    const double w = std::abs(trailed(j));
    if (j > peak) {
      tip_moment += w * node_r[j];
      tip_weight += w;
    } else {
      root_moment += w * node_r[j];
      root_weight += w;
    }
  }
  const double r_tip = tip_weight > 0.0 ? tip_moment / tip_weight : node_r.back();
  const double r_root = root_weight > 0.0 ? root_moment / root_weight : node_r.front();
  double spread = 0.0;
  for (int j = 0; j <= peak; ++j) {
    spread += std::abs(trailed(j)) * (node_r[j] - r_root) * (node_r[j] - r_root);
  }
  spread = root_weight > 0.0 ? std::sqrt(spread / root_weight) : 0.0;
  rel.node_r = {r_root, r_tip};
  rel.gamma = {gmax};
  rel.r0 = {std::max(tip_core_r0, spread), tip_core_r0};
  for (const auto& s : sections) rel.bound_gamma.push_back(s.gamma);
  for (int j = 0; j <= n; ++j) rel.rolls_into.push_back(j > peak ? 1 : 0);
  rel.strip_source = {peak};
  return rel;
}

RotorWake::RotorWake(const rotor::RotorGeometry& geometry, const WakeSettings& settings,
                     double nu)
    : g_(geometry),
      settings_(settings),
      nu_(nu),
      shed_r0_(settings.core_radius_chords * geometry.spec().chord_m),
      rows_(static_cast<std::size_t>(geometry.blades())) {}

void RotorWake::set_release(std::vector<BladeRelease> per_blade) { release_ = std::move(per_blade); }

Vec3 RotorWake::blade_node(int blade, int node, double tau) const {
  return g_.point(blade, release_[blade].node_r[node], tau);
}

void RotorWake::emit(double t) {
  for (int b = 0; b < g_.blades(); ++b) {
    Row row;
    const BladeRelease& rel = release_[b];
    for (std::size_t j = 0; j < rel.node_r.size(); ++j) row.nodes.push_back(blade_node(b, int(j), t));
    row.gamma = rel.gamma;
    row.r0 = rel.r0;
    row.birth = t;
    rows_[b].push_front(std::move(row));
  }
}

void RotorWake::drop_older_than(double t, double max_age_s) {
  for (auto& rows : rows_) {
    while (!rows.empty() && t - rows.back().birth > max_age_s) rows.pop_back();
  }
}

std::size_t RotorWake::free_markers() const {
  std::size_t n = 0;
  for (const auto& rows : rows_)
    for (const auto& row : rows) n += row.nodes.size();
  return n;
}

void RotorWake::gather(double* y) const {
  for (const auto& rows : rows_)
    for (const auto& row : rows)
      for (const auto& p : row.nodes) {
        *y++ = p.x();
        *y++ = p.y();
        *y++ = p.z();
      }
}

void RotorWake::scatter(const double* y) {
  for (auto& rows : rows_)
    for (auto& row : rows)
      for (auto& p : row.nodes) {
        p = Vec3(y[0], y[1], y[2]);
        y += 3;
      }
}

double RotorWake::core(double r0, double birth, double tau) const {
  return core_radius(r0, tau - birth, nu_, settings_.squire_delta);
}

void RotorWake::add(field::VortexSegments& out, const Vec3& a, const Vec3& b, double gamma,
                    double rc, bool images) const {
  // Segments whose circulation is negligible (shed vorticity in steady hover) cost a full
  // Biot-Savart evaluation each and change nothing: skip them.
  if (std::abs(gamma) < 1e-9) return;
  out.add_with_image(a, b, g_.circulation_sign() * gamma, rc, images);
}

void RotorWake::append_segments(const double* y, double tau, field::VortexSegments& out,
                                bool images, bool include_ring0) const {
  if (include_ring0) append_ring0(tau, out, images);
  const double* cursor = y;
  for (std::size_t b = 0; b < rows_.size(); ++b) {
    const auto& rows = rows_[b];
    // Positions of this blade's free rows, from y if given.
    std::vector<std::vector<Vec3>> pos(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (cursor) {
        for (std::size_t j = 0; j < rows[k].nodes.size(); ++j, cursor += 3)
          pos[k].emplace_back(cursor[0], cursor[1], cursor[2]);
      } else {
        pos[k] = rows[k].nodes;
      }
    }
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const Row& row = rows[k];
      const std::size_t nj = row.gamma.size();
      // Shed segment at this row: G[k] - G[k-1]; for the newest row G[k-1] is ring 0's.
      for (std::size_t j = 0; j < nj; ++j) {
        double ahead = 0.0;
        if (k > 0) ahead = rows[k - 1].gamma[j];
        if (k + 1 == rows.size()) continue;  // open end: no closing segment
        add(out, pos[k][j], pos[k][j + 1], row.gamma[j] - ahead, core(shed_r0_, row.birth, tau),
            images);
      }
      if (k + 1 == rows.size()) break;
      // Trailed segments from this row to the next older one.
      const Row& older = rows[k + 1];
      for (std::size_t j = 0; j <= nj; ++j) {
        const double inboard = j > 0 ? row.gamma[j - 1] : 0.0;
        const double outboard = j < nj ? row.gamma[j] : 0.0;
        const double birth = 0.5 * (row.birth + older.birth);
        add(out, pos[k][j], pos[k + 1][j], inboard - outboard, core(row.r0[j], birth, tau),
            images);
      }
    }
  }
}

void RotorWake::append_ring0(double tau, field::VortexSegments& out, bool images) const {
  for (int b = 0; b < g_.blades(); ++b)
    for (int j = 0; j < g_.panels(); ++j)
      append_ring0_panel(b, j, release_[b].bound_gamma[j], tau, out, images);
}

void RotorWake::append_ring0_panel(int blade, int panel, double gamma, double tau,
                                   field::VortexSegments& out, bool images) const {
  const BladeRelease& rel = release_[blade];
  const auto& node_r = g_.node_r();
  const Vec3 inner = g_.point(blade, node_r[panel], tau);
  const Vec3 outer = g_.point(blade, node_r[panel + 1], tau);
  add(out, inner, outer, gamma, shed_r0_, images);  // bound vortex of the panel
  const auto& rows = rows_[blade];
  if (rows.empty() || rows.front().nodes.size() != rel.node_r.size()) return;
  const Row& newest = rows.front();
  // Near-wake sheet: the panel's two edge filaments run back to the release nodes they roll
  // into (a horseshoe whose legs end on the first free row).
  add(out, inner, newest.nodes[rel.rolls_into[panel]], -gamma,
      core(rel.r0[rel.rolls_into[panel]], newest.birth, tau), images);
  add(out, outer, newest.nodes[rel.rolls_into[panel + 1]], gamma,
      core(rel.r0[rel.rolls_into[panel + 1]], newest.birth, tau), images);
  if (rows.size() == 1) return;  // open end: no row behind to close against
  // Trailing edge of ring 0 at the first free row, on the strips this panel feeds.
  for (std::size_t s = 0; s < rel.strip_source.size(); ++s) {
    if (rel.strip_source[s] != panel) continue;
    add(out, newest.nodes[s], newest.nodes[s + 1], -gamma, shed_r0_, images);
  }
}

std::vector<WakeFilament> RotorWake::filaments(double t) const {
  std::vector<WakeFilament> out;
  for (std::size_t b = 0; b < rows_.size(); ++b) {
    const auto& rows = rows_[b];
    if (rows.empty()) continue;
    const std::size_t lines = rows.front().nodes.size();
    for (std::size_t j = 0; j < lines; ++j) {
      WakeFilament f;
      for (const auto& row : rows) {
        if (row.nodes.size() != lines) break;
        f.points.push_back(row.nodes[j]);
      }
      for (std::size_t k = 0; k + 1 < f.points.size(); ++k) {
        const auto& row = rows[k];
        const double inboard = j > 0 ? row.gamma[j - 1] : 0.0;
        const double outboard = j < row.gamma.size() ? row.gamma[j] : 0.0;
        f.gamma.push_back(g_.circulation_sign() * (inboard - outboard));
        f.core_radius.push_back(core(row.r0[j], 0.5 * (row.birth + rows[k + 1].birth), t));
      }
      out.push_back(std::move(f));
    }
  }
  return out;
}

}  // namespace dustwake::wake

// What a DustCloud reports: per-class statistics, the population by origin, the mass ledger,
// the bed's change map, and the event kinds' names and counts.
#include <algorithm>
#include <array>
#include <cmath>

#include "dust/dust_cloud_impl.hpp"
#include "dust/id_order.hpp"

namespace dustwake {

using dust::CompensatedSum;

const char* event_kind_name(EventKind k) {
  switch (k) {
    case EventKind::entrainment: return "entrainment";
    case EventKind::impact: return "impact";
    case EventKind::rebound: return "rebound";
    case EventKind::ejection: return "ejection";
    case EventKind::deposition: return "deposition";
    case EventKind::merge: return "merge";
    case EventKind::exit: return "exit";
  }
  return "unknown";
}

long DustCounters::count(EventKind k) const {
  switch (k) {
    case EventKind::entrainment: return entrainments;
    case EventKind::impact: return impacts;
    case EventKind::rebound: return rebounds;
    case EventKind::ejection: return ejections;
    case EventKind::deposition: return depositions;
    case EventKind::merge: return merges;
    case EventKind::exit: return exits;
  }
  return 0;
}

double MassLedger::relative_imbalance() const {
  if (initial_kg <= 0.0) return 0.0;
  return std::abs(resting_kg + mobilised_kg + exited_kg - initial_kg) / initial_kg;
}

std::vector<ClassStatistics> DustCloud::statistics() const {
  const Impl& m = *impl_;
  const ClusterStore& s = m.cloud.store;
  std::vector<ClassStatistics> out(m.cloud.classes.size());
  std::vector<double> ever(out.size(), 0.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    // Bed grains that never lifted keep the origin bed; a placed cluster counts once it moves.
    const bool moved = s.origin[i] != ClusterOrigin::bed &&
                       (s.origin[i] != ClusterOrigin::placed || s.state[i] != ClusterState::bed);
    if (moved) ever[std::size_t(s.size_class[i])] += s.weight[i];
    if (!is_mobilised(s.state[i])) continue;
    ClassStatistics& k = out[std::size_t(s.size_class[i])];
    const double speed = std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    k.mobilised_weight += s.weight[i];
    k.mean_height_m += s.weight[i] * s.z[i];
    k.mean_speed_mps += s.weight[i] * speed;
    k.max_speed_mps = std::max(k.max_speed_mps, speed);
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    ClassStatistics& st = out[k];
    if (st.mobilised_weight > 0.0) {
      st.mean_height_m /= st.mobilised_weight;
      st.mean_speed_mps /= st.mobilised_weight;
    }
    const double initial = m.cloud.classes[k].initial_weight;
    st.mobilised_fraction = initial > 0.0 ? st.mobilised_weight / initial : 0.0;
    st.ever_mobilised_fraction = initial > 0.0 ? (ever[k] + m.exited_weight[k]) / initial : 0.0;
    st.first_mobilised_s = m.first_mobilised[k];
    st.closest_lift_off_m = m.closest_lift_off[k];
  }
  return out;
}

PopulationStatistics DustCloud::population() const {
  const ClusterStore& s = impl_->cloud.store;
  PopulationStatistics p;
  std::array<CompensatedSum, 6> grains;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!is_mobilised(s.state[i])) continue;
    const std::size_t o = std::size_t(s.origin[i]);
    if (o >= grains.size()) continue;
    grains[o].add(s.weight[i]);
    ++p.clusters[o];
    ++p.mobilised_clusters;
  }
  for (std::size_t o = 0; o < grains.size(); ++o) {
    p.grains[o] = grains[o].value();
    p.represented_grains += p.grains[o];
  }
  return p;
}

MassLedger DustCloud::ledger() const {
  const Impl& m = *impl_;
  const ClusterStore& s = m.cloud.store;
  MassLedger l;
  l.initial_kg = m.initial_kg;
  l.exited_kg = m.exited_kg.value();
  CompensatedSum mobilised, bed, deposited, resting;
  bed.add(m.reservoir.total_kg());
  resting.add(m.reservoir.total_kg());
  dust::for_each_by_id(s, [&](std::size_t i) {  // id order: the same for any slot order
    const double kg = s.mass(i);
    if (is_mobilised(s.state[i])) {
      mobilised.add(kg);
      return;
    }
    (s.state[i] == ClusterState::bed ? bed : deposited).add(kg);
    resting.add(kg);
  });
  l.mobilised_kg = mobilised.value();
  l.bed_kg = bed.value();
  l.deposited_kg = deposited.value();
  l.resting_kg = resting.value();
  return l;
}

BedChangeMap DustCloud::bed_change() const {
  const Impl& m = *impl_;
  BedChangeMap b;
  b.cells_per_side = m.reservoir.cells_per_side();
  if (b.cells_per_side == 0) return b;
  b.x0_m = m.reservoir.x0_m();
  b.y0_m = m.reservoir.y0_m();
  b.cell_m = m.reservoir.cell_m();
  b.bulk_density_kg_m3 = m.c.dust->density_kg_m3 * m.c.dust->bed->packing;
  b.initial_kg = m.initial_cell_kg;
  b.now_kg = m.cell_masses();
  return b;
}

}  // namespace dustwake

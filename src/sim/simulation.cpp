// Simulation: composes the rotor, wake and field modules into the time step (see the header).
#include "dustwake/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/LU>

#include "dustwake/velocity_field.hpp"
#include "field/tree_crossover.hpp"
#include "field/vortex_segments.hpp"
#include "core/state_archive.hpp"
#include "rotor/lifting_line.hpp"
#include "sim/trim_controller.hpp"
#include "wake/marker_integrator.hpp"
#include "wake/rotor_wake.hpp"

namespace dustwake {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
using Vec3 = Eigen::Vector3d;
using Sections = std::vector<std::vector<rotor::Section>>;  // [blade][panel]

// Lifting-line Newton iteration: convergence relative to the peak circulation.
constexpr double kCirculationTolerance = 1e-7;
constexpr int kMaxIterations = 30;

}  // namespace

struct Simulation::Impl {
  Case c;
  std::vector<std::unique_ptr<rotor::RotorGeometry>> geometry;
  std::vector<std::unique_ptr<wake::RotorWake>> wakes;
  std::vector<double> collective;  // rad
  std::vector<std::array<double, 2>> cyclic;  // theta_1c, theta_1s, rad
  std::vector<Sections> sections;
  std::vector<rotor::RotorLoads> loads;
  std::vector<sim::TrimController> trim;
  wake::MarkerIntegrator integrator;
  double t = 0.0, step_dt = 0.0, period = 0.0;
  double loads_t = 0.0;  // the start of the last step, where `loads` were solved
  long step_count = 0;
  int steps_per_revolution = 1, steps_in_revolution = 0;
  std::vector<rotor::RotorLoads> revolution_sum, revolution_mean;
  Vec3 wind;

  explicit Impl(const Case& cs)
      : c(cs), integrator(cs.wake.rtol, cs.wake.atol_m),
        wind(cs.air.wind_mps[0], cs.air.wind_mps[1], cs.air.wind_mps[2]) {
    for (const RotorSpec& spec : c.rotors) {
      geometry.push_back(std::make_unique<rotor::RotorGeometry>(spec));
      const rotor::RotorGeometry& g = *geometry.back();
      wakes.push_back(
          std::make_unique<wake::RotorWake>(g, c.wake, c.air.kinematic_viscosity(), wind));
      sim::TrimController tc;
      double theta = 0.0;
      if (spec.collective_deg) {
        theta = *spec.collective_deg * kDeg;
      } else {
        tc.target = TrimTarget::thrust;
        tc.value = *spec.trim_thrust_N;
        theta = 0.0;  // set below, once the rotor's sections exist
      }
      tc.analytic_slope = rotor::blade_element_thrust_slope(g, spec.trim_thrust_N.value_or(1e4), c.air.density_kg_m3);
      trim.push_back(tc);
      collective.push_back(theta);
      cyclic.push_back({spec.cyclic_1c_deg * kDeg, spec.cyclic_1s_deg * kDeg});
      sections.emplace_back(spec.blades, std::vector<rotor::Section>(g.panels()));
    }
    for (std::size_t r = 0; r < c.rotors.size(); ++r)
      if (trim[r].target == TrimTarget::thrust) collective[r] = initial_collective(r, trim[r].value);
    integrator.set_max_steps(c.wake.max_substeps);
    update_timing();
    loads.resize(c.rotors.size());
    revolution_sum.resize(c.rotors.size());
    revolution_mean.resize(c.rotors.size());
    if (c.wake.start == WakeStart::prescribed) seed_prescribed_wakes();
  }

  rotor::PitchControls controls(std::size_t r) const {
    return {collective[r], cyclic[r][0], cyclic[r][1]};
  }

  // The emission step is the azimuth step of the fastest rotor, so that no rotor's wake is
  // emitted more coarsely than wake.azimuth_step_deg; the revolution is rotor 0's.
  void update_timing() {
    if (geometry.empty()) {
      step_dt = 0.01;
      period = step_dt;
      return;
    }
    double smallest = 1e300;
    for (const auto& g : geometry)
      smallest = std::min(smallest, c.wake.azimuth_step_deg * kDeg / std::abs(g->omega()));
    step_dt = smallest;
    period = 2.0 * kPi / std::abs(geometry.front()->omega());
    steps_per_revolution = std::max(1, int(std::lround(period / step_dt)));
  }

  // Sections in uniform momentum inflow v = sqrt(T/(2 rho A)) (fixed point on T), then a
  // prescribed developed wake carrying their circulation: a start close to the periodic
  // hover state, instead of an impulsive start whose starting vortex lingers for many turns.
  void seed_prescribed_wakes() {
    for (std::size_t r = 0; r < geometry.size(); ++r) {
      const rotor::RotorLoads l = uniform_inflow_loads(r, collective[r]);
      set_releases();
      const auto& g = *geometry[r];
      const double min_height = images() ? 0.02 * g.spec().radius_m : -1e300;
      wakes[r]->seed_prescribed(std::max(l.CT, 1e-4), step_dt, min_height);
    }
  }

  // Thrust of rotor r at collective theta in uniform momentum inflow v = sqrt(T/(2 rho A))
  // (fixed point on T): the blade-element estimate used to start a trim and the wake.
  rotor::RotorLoads uniform_inflow_loads(std::size_t r, double theta) {
    const auto& g = *geometry[r];
    const double rho = c.air.density_kg_m3;
    double inflow = 0.0;
    rotor::RotorLoads l;
    for (int it = 0; it < 50; ++it) {
      for (int b = 0; b < g.blades(); ++b)
        for (int j = 0; j < g.panels(); ++j)
          sections[r][b][j] = rotor::solve_section(g, b, j, 0.0, wind - Vec3(0, 0, inflow),
                                                   rotor::PitchControls{theta, 0.0, 0.0});
      l = rotor::rotor_loads(g, sections[r], rho, theta, 0.0);
      inflow = 0.5 * inflow + 0.5 * rotor::hover_induced_velocity(l.thrust_N, rho, g.spec().radius_m);
    }
    return l;
  }

  // The collective for a thrust in uniform inflow, by secant steps from 8 deg, kept within
  // the range of rotor.N.collective_deg: for a thrust the rotor cannot give (too slow, or
  // stalled) the secant ran off to thousands of degrees, and the trim's first step to a
  // failed wake integration instead of a trim that does not converge.
  double initial_collective(std::size_t r, double thrust) {
    double a = 8.0 * kDeg, b = 9.0 * kDeg;
    double fa = uniform_inflow_loads(r, a).thrust_N - thrust;
    for (int it = 0; it < 30 && std::abs(fa) > 1e-6 * thrust; ++it) {
      const double fb = uniform_inflow_loads(r, b).thrust_N - thrust;
      if (fb == fa) break;
      const double next = b - fb * (b - a) / (fb - fa);
      a = b;
      fa = fb;
      b = std::clamp(next, -20.0 * kDeg, 40.0 * kDeg);
    }
    return a;
  }

  bool images() const { return c.ground.images; }

  void collect_segments(const double* y, double tau, field::VortexSegments& segs,
                        bool include_ring0) const {
    segs.clear();
    const double* cursor = y;
    for (const auto& w : wakes) {
      w->append_segments(cursor, tau, segs, images(), include_ring0);
      if (cursor) cursor += 3 * w->free_markers();
    }
  }

  void evaluate(const field::VortexSegments& segs, const std::vector<double>& pts,
                std::vector<double>& vel) const {
    vel.assign(pts.size(), 0.0);
    if (segs.size() == 0 || pts.empty()) return;
    const std::size_t n = pts.size() / 3;
    std::unique_ptr<VelocityField> sum;
    const int threads = c.run.threads;  // per parallel region (num_threads)
    if (c.wake.velocity == VelocitySum::tree)
      sum = make_tree_field(segs, c.wake.tree_theta, threads);
    else if (c.wake.velocity == VelocitySum::automatic &&
             field::tree_may_be_faster(segs.size(), n))
      sum = make_auto_field(segs, c.wake.tree_theta, threads);
    else
      sum = make_direct_sum_field(segs, threads);
    sum->induced_velocity(pts.data(), n, vel.data());
  }

  void set_releases() {
    for (std::size_t r = 0; r < geometry.size(); ++r) {
      std::vector<wake::BladeRelease> rel;
      const double r0 = c.wake.core_radius_chords * geometry[r]->spec().chord_m;
      for (const auto& blade : sections[r])
        rel.push_back(wake::release_from_sections(*geometry[r], blade, r0));
      wakes[r]->set_release(std::move(rel));
    }
  }

  // Velocity of the free wake (rows >= 1) at the collocation points of each rotor, with every
  // core at least half that rotor's chord. A lifting line stands for the whole chord at one
  // point: a vortex passing closer than about half a chord induces an upwash that varies
  // along the chord and that the section feels only as its chordwise mean, which is bounded
  // by about Gamma/(pi c); the thin-core peak (Gamma/(2 pi r_c sqrt 2), over 70 m/s for the
  // Bo105 tip vortex) at the quarter-chord point would stall the section on a vortex it
  // mostly does not feel. The blade's own near wake keeps its true cores (solved exactly).
  std::vector<double> chord_averaged_velocity(const field::VortexSegments& segs,
                                              const std::vector<double>& pts) const {
    std::vector<double> out, part;
    std::size_t offset = 0;
    field::VortexSegments floored = segs;
    for (const auto& g : geometry) {
      const double half_chord4 = std::pow(0.5 * g->spec().chord_m, 4);
      for (std::size_t k = 0; k < segs.size(); ++k) floored.rc4[k] = std::max(segs.rc4[k], half_chord4);
      const std::size_t n = 3 * std::size_t(g->blades() * g->panels());
      const std::vector<double> mine(pts.begin() + long(offset), pts.begin() + long(offset + n));
      evaluate(floored, mine, part);
      out.insert(out.end(), part.begin(), part.end());
      offset += n;
    }
    return out;
  }

  // Step 1: bound circulation of every blade against the wake, all rotors together.
  // Newton's method on F(Gamma) = Gamma_section(v(Gamma)) - Gamma, where the induced
  // velocity at the collocation points is v = v_frozen + sum_q Gamma_q V_q: the frozen wake
  // plus the near wake of each panel q at unit circulation (linear for a fixed roll-up
  // mapping). The Jacobian is dGamma_section/dv (by central differences of the section) times
  // V_q. A plain fixed point diverges here: the small tip panels couple strongly through the
  // near wake. The Betz mapping depends on where the peak is, so it is re-derived and the
  // solve repeated until it no longer changes.
  struct Panel { std::size_t rotor; int blade, panel; };

  // Every blade panel of every rotor, and its collocation point at t (3 doubles each).
  void lifting_line_panels(std::vector<Panel>& index, std::vector<double>& pts) const {
    for (std::size_t r = 0; r < geometry.size(); ++r) {
      const auto& g = *geometry[r];
      for (int b = 0; b < g.blades(); ++b)
        for (int j = 0; j < g.panels(); ++j) {
          const Vec3 p = g.point(b, g.panel_r()[j], t);
          pts.insert(pts.end(), {p.x(), p.y(), p.z()});
          index.push_back({r, b, j});
        }
    }
  }

  // The velocity V_q each panel's near wake induces at unit circulation at the points.
  std::vector<std::vector<double>> unit_near_wakes(const std::vector<Panel>& index,
                                                   const std::vector<double>& pts) {
    std::vector<std::vector<double>> unit(index.size());
    field::VortexSegments segs;
    for (std::size_t q = 0; q < index.size(); ++q) {
      segs.clear();
      wakes[index[q].rotor]->append_ring0_panel(index[q].blade, index[q].panel, 1.0, t, segs,
                                                images());
      evaluate(segs, pts, unit[q]);
    }
    return unit;
  }

  // Newton's method on the circulations for one roll-up mapping (see solve_lifting_lines);
  // leaves the solved sections in `sections`.
  void newton_circulation(const std::vector<Panel>& index, const std::vector<double>& frozen,
                          const std::vector<std::vector<double>>& unit, Eigen::VectorXd& gamma) {
    const std::size_t q_count = index.size();
    auto air_at = [&](std::size_t i) {
      Vec3 v = wind + Vec3(frozen[3 * i], frozen[3 * i + 1], frozen[3 * i + 2]);
      for (std::size_t q = 0; q < q_count; ++q)
        v += gamma[q] * Vec3(unit[q][3 * i], unit[q][3 * i + 1], unit[q][3 * i + 2]);
      return v;
    };
    auto section_at = [&](std::size_t i, const Vec3& air) {
      const Panel& p = index[i];
      return rotor::solve_section(*geometry[p.rotor], p.blade, p.panel, t, air, controls(p.rotor));
    };
    for (int it = 0; it < kMaxIterations; ++it) {
      Eigen::VectorXd residual(q_count);
      Eigen::MatrixXd jacobian = Eigen::MatrixXd::Identity(q_count, q_count);
      double peak = 1e-3;
      for (std::size_t i = 0; i < q_count; ++i) {
        const Vec3 air = air_at(i);
        const rotor::Section s = section_at(i, air);
        residual[i] = s.gamma - gamma[i];
        peak = std::max(peak, std::abs(s.gamma));
        Vec3 grad;
        constexpr double h = 1e-4;  // m/s
        for (int k = 0; k < 3; ++k) {
          Vec3 dv = Vec3::Zero();
          dv[k] = h;
          grad[k] = (section_at(i, air + dv).gamma - section_at(i, air - dv).gamma) / (2 * h);
        }
        for (std::size_t q = 0; q < q_count; ++q)
          jacobian(i, q) -= grad.dot(Vec3(unit[q][3 * i], unit[q][3 * i + 1], unit[q][3 * i + 2]));
      }
      if (residual.cwiseAbs().maxCoeff() < kCirculationTolerance * peak) break;
      gamma += jacobian.partialPivLu().solve(residual);
    }
    for (std::size_t i = 0; i < q_count; ++i) {
      rotor::Section s = section_at(i, air_at(i));
      s.gamma = gamma[i];
      sections[index[i].rotor][index[i].blade][index[i].panel] = s;
    }
  }

  // Whether the sections' roll-up mapping (where each blade's peak is) is the one the wakes use.
  bool same_roll_up() const {
    bool same = true;
    for (std::size_t r = 0; r < geometry.size(); ++r) {
      const auto before = wakes[r]->release();
      for (std::size_t b = 0; b < before.size(); ++b) {
        const auto now = wake::release_from_sections(*geometry[r], sections[r][b], 1.0);
        same = same && now.peak == before[b].peak;
      }
    }
    return same;
  }

  void solve_lifting_lines() {
    std::vector<Panel> index;
    std::vector<double> pts;
    lifting_line_panels(index, pts);
    field::VortexSegments segs;
    collect_segments(nullptr, t, segs, false);
    const std::vector<double> frozen = chord_averaged_velocity(segs, pts);
    Eigen::VectorXd gamma(index.size());
    for (std::size_t q = 0; q < index.size(); ++q)
      gamma[q] = sections[index[q].rotor][index[q].blade][index[q].panel].gamma;
    for (int outer = 0; outer < 4; ++outer) {
      set_releases();
      newton_circulation(index, frozen, unit_near_wakes(index, pts), gamma);
      if (same_roll_up()) break;
    }
    set_releases();
    for (std::size_t r = 0; r < geometry.size(); ++r)
      loads[r] = rotor::rotor_loads(*geometry[r], sections[r], c.air.density_kg_m3, collective[r], t);
  }

  // Step 3: all free markers from t to t + dt.
  void move_markers() {
    std::size_t n = 0;
    for (const auto& w : wakes) n += w->free_markers();
    std::vector<double> y(3 * n);
    double* cursor = y.data();
    for (const auto& w : wakes) {
      w->gather(cursor);
      cursor += 3 * w->free_markers();
    }
    field::VortexSegments segs;
    std::vector<double> pts;
    // The blades, bound vortices and the attached near wake are held where they are at t
    // over the step: the markers they shed then see a flow that changes with the markers
    // alone, not with blades sweeping past at the tip speed, which would force ARKODE into
    // steps far shorter than the emission step for no gain in the wake geometry.
    const wake::MarkerIntegrator::Rhs rhs = [&](double, const double* yv, double* ydot,
                                                std::size_t len) {
      collect_segments(yv, t, segs, true);
      pts.assign(yv, yv + len);
      std::vector<double> v;
      evaluate(segs, pts, v);
      for (std::size_t i = 0; i < len; i += 3) {
        ydot[i] = v[i] + wind.x();
        ydot[i + 1] = v[i + 1] + wind.y();
        ydot[i + 2] = v[i + 2] + wind.z();
      }
    };
    integrator.advance(y, t, t + step_dt, rhs);
    if (images()) wake::mirror_markers_above_ground(y);
    cursor = y.data();
    for (auto& w : wakes) {
      w->scatter(cursor);
      cursor += 3 * w->free_markers();
    }
  }

  void accumulate_revolution() {
    for (std::size_t r = 0; r < loads.size(); ++r) {
      auto& s = revolution_sum[r];
      const auto& l = loads[r];
      s.thrust_N += l.thrust_N;
      s.torque_Nm += l.torque_Nm;
      s.power_W += l.power_W;
      s.induced_power_W += l.induced_power_W;
      s.profile_power_W += l.profile_power_W;
      s.CT += l.CT;
      s.CP += l.CP;
      s.collective_deg += l.collective_deg;
      s.force_N += l.force_N;
      s.moment_Nm += l.moment_Nm;
      s.hub_force_N += l.hub_force_N;
      s.hub_moment_Nm += l.hub_moment_Nm;
    }
    if (++steps_in_revolution < steps_per_revolution) return;
    for (std::size_t r = 0; r < loads.size(); ++r) {
      auto m = revolution_sum[r];
      const double n = steps_in_revolution;
      for (double* v : {&m.thrust_N, &m.torque_Nm, &m.power_W, &m.induced_power_W,
                        &m.profile_power_W, &m.CT, &m.CP, &m.collective_deg})
        *v /= n;
      for (Vec3* v : {&m.force_N, &m.moment_Nm, &m.hub_force_N, &m.hub_moment_Nm}) *v /= n;
      revolution_mean[r] = m;
      collective[r] = trim[r].update(collective[r], m.thrust_N, m.induced_power_W);
      revolution_sum[r] = {};
    }
    steps_in_revolution = 0;
  }

  void step() {
    loads_t = t;
    if (!geometry.empty()) {
      solve_lifting_lines();
      for (auto& w : wakes) w->emit(t);
      move_markers();
      for (std::size_t r = 0; r < wakes.size(); ++r)
        wakes[r]->age(t + step_dt, c.wake.turns * 2.0 * kPi / std::abs(geometry[r]->omega()));
      accumulate_revolution();
    }
    t += step_dt;
    ++step_count;
  }

  // Everything a step changes (dustwake/state.hpp). The sizes come from the case; a state
  // of another case is refused at its first differing size.
  template <class Archive>
  void transfer_state(Archive& a) {
    std::uint64_t rotors = geometry.size();
    a.tag("SIM1");
    a(rotors);
    if (rotors != geometry.size())
      throw StateError("simulation state: it has " + std::to_string(rotors) +
                       " rotors, this case " + std::to_string(geometry.size()));
    for (std::size_t r = 0; r < geometry.size(); ++r) {
      a.tag("ROTR");
      a(*geometry[r], *wakes[r]);
    }
    a.tag("LOAD");
    a(collective, cyclic, sections, loads, trim, revolution_sum, revolution_mean);
    for (std::size_t n : {collective.size(), cyclic.size(), sections.size(), loads.size(), trim.size(),
                          revolution_sum.size(), revolution_mean.size()})
      if (n != geometry.size())
        throw StateError("simulation state: its per-rotor lists do not match the case's rotors");
    for (std::size_t r = 0; r < sections.size(); ++r) {
      bool fits = sections[r].size() == std::size_t(geometry[r]->blades());
      for (const auto& blade : sections[r]) fits = fits && blade.size() == std::size_t(geometry[r]->panels());
      if (!fits) throw StateError("simulation state: rotor " + std::to_string(r) + "'s sections do not fit its blades");
    }
    a.tag("TIME");
    a(integrator, t, step_dt, period, step_count, steps_per_revolution, steps_in_revolution,
      loads_t);
    if (!std::isfinite(t) || !std::isfinite(loads_t) || !(step_dt > 0.0) || !std::isfinite(step_dt) || !(period > 0.0) ||
        steps_per_revolution < 1 || steps_in_revolution < 0 || step_count < 0)
      throw StateError("simulation state: its clock is damaged");
    // The wind (set_wind()), held here and by each wake for its far wake.
    a.tag("WIND");
    a(wind);
    if constexpr (!Archive::saving) {
      if (!wind.allFinite()) throw StateError("simulation state: its wind is damaged");
      for (auto& w : wakes) w->set_wind(wind);
    }
  }

  RotorResult result(std::size_t r, const rotor::RotorLoads& l) const {
    RotorResult out;
    out.thrust_N = l.thrust_N;
    out.torque_Nm = l.torque_Nm;
    out.power_W = l.power_W;
    out.induced_power_W = l.induced_power_W;
    out.profile_power_W = l.profile_power_W;
    out.CT = l.CT;
    out.CP = l.CP;
    out.collective_deg = l.collective_deg;
    const auto array = [](const Vec3& v) { return Vec3Array{v.x(), v.y(), v.z()}; };
    out.force_N = array(l.force_N);
    out.moment_Nm = array(l.moment_Nm);
    out.hub_force_N = array(l.hub_force_N);
    out.hub_moment_Nm = array(l.hub_moment_Nm);
    const double vh = rotor::hover_induced_velocity(l.thrust_N, c.air.density_kg_m3,
                                                    geometry[r]->spec().radius_m);
    out.induced_power_factor = l.thrust_N > 0.0 ? l.induced_power_W / (l.thrust_N * vh) : 0.0;
    return out;
  }
};

// Every parallel region takes run.threads as its num_threads clause (field/omp_threads.hpp):
// the host's OpenMP setting is never changed.
Simulation::Simulation(const Case& c) : impl_(std::make_unique<Impl>(c)) {}
Simulation::~Simulation() = default;

void Simulation::step() { impl_->step(); }
double Simulation::time() const { return impl_->t; }
double Simulation::dt() const { return impl_->step_dt; }
long Simulation::steps() const { return impl_->step_count; }
double Simulation::revolution_period() const { return impl_->period; }
double Simulation::loads_time() const { return impl_->loads_t; }

std::string Simulation::save_state(StateSave) const {
  core::StateWriter w;
  impl_->transfer_state(w);
  return w.take();
}

void Simulation::load_state(const std::string& bytes) {
  // The state before, to put back if `bytes` turn out damaged.
  core::load_all_or_nothing(*impl_, bytes, save_state(), "simulation state");
}
std::size_t Simulation::rotor_count() const { return impl_->geometry.size(); }

std::vector<RotorResult> Simulation::rotor_results() const {
  std::vector<RotorResult> out;
  for (std::size_t r = 0; r < impl_->loads.size(); ++r) out.push_back(impl_->result(r, impl_->loads[r]));
  return out;
}

std::vector<RotorResult> Simulation::revolution_mean() const {
  std::vector<RotorResult> out;
  for (std::size_t r = 0; r < impl_->loads.size(); ++r)
    out.push_back(impl_->result(r, impl_->revolution_mean[r]));
  return out;
}

void Simulation::set_collective_deg(std::size_t rotor, double collective_deg) {
  impl_->collective.at(rotor) = collective_deg * kDeg;
}

double Simulation::collective_deg(std::size_t rotor) const {
  return impl_->collective.at(rotor) / kDeg;
}

void Simulation::set_cyclic_deg(std::size_t rotor, double cyclic_1c_deg, double cyclic_1s_deg) {
  impl_->cyclic.at(rotor) = {cyclic_1c_deg * kDeg, cyclic_1s_deg * kDeg};
}

std::array<double, 2> Simulation::cyclic_deg(std::size_t rotor) const {
  const auto& c = impl_->cyclic.at(rotor);
  return {c[0] / kDeg, c[1] / kDeg};
}

void Simulation::set_hub_motion(std::size_t rotor, double at_time_s, const Vec3Array& position_m,
                                const Vec3Array& velocity_mps) {
  impl_->geometry.at(rotor)->set_hub_motion(at_time_s,
                                            Vec3(position_m[0], position_m[1], position_m[2]),
                                            Vec3(velocity_mps[0], velocity_mps[1], velocity_mps[2]));
}

Vec3Array Simulation::hub_position(std::size_t rotor, double time_s) const {
  const Vec3 p = impl_->geometry.at(rotor)->hub(time_s);
  return {p.x(), p.y(), p.z()};
}

Vec3Array Simulation::hub_velocity(std::size_t rotor) const {
  const Vec3 v = impl_->geometry.at(rotor)->hub_velocity();
  return {v.x(), v.y(), v.z()};
}

void Simulation::set_hub_attitude(std::size_t rotor, double at_time_s,
                                  const Vec3Array& roll_pitch_yaw_deg,
                                  const Vec3Array& angular_velocity_rad_s) {
  const double roll = roll_pitch_yaw_deg[0] * kDeg, pitch = roll_pitch_yaw_deg[1] * kDeg,
               yaw = roll_pitch_yaw_deg[2] * kDeg;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) *
                             Eigen::AngleAxisd(-pitch, Vec3::UnitY()) *
                             Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  impl_->geometry.at(rotor)->set_attitude(
      at_time_s, r, Vec3(angular_velocity_rad_s[0], angular_velocity_rad_s[1], angular_velocity_rad_s[2]));
}

// The angles of R = Rz(yaw) Ry(-pitch) Rx(roll): R(2,0) = sin(pitch),
// R(2,1) = cos(pitch) sin(roll), R(2,2) = cos(pitch) cos(roll), R(1,0) = sin(yaw) cos(pitch).
Vec3Array Simulation::hub_attitude_deg(std::size_t rotor, double time_s) const {
  const Eigen::Matrix3d r = impl_->geometry.at(rotor)->attitude(time_s);
  const double pitch = std::asin(std::clamp(r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2)), yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll / kDeg, pitch / kDeg, yaw / kDeg};
}

Vec3Array Simulation::hub_angular_velocity(std::size_t rotor) const {
  const Vec3 w = impl_->geometry.at(rotor)->attitude_rate();
  return {w.x(), w.y(), w.z()};
}

Vec3Array Simulation::shaft_axis(std::size_t rotor, double time_s) const {
  const Vec3 a = impl_->geometry.at(rotor)->shaft_axis(time_s);
  return {a.x(), a.y(), a.z()};
}

void Simulation::set_rpm(std::size_t rotor, double rpm) {
  Impl& m = *impl_;
  m.geometry.at(rotor)->set_rpm(m.t, rpm);
  m.update_timing();
  // A mean over a revolution flown at two speeds would be neither's: start a new one.
  m.steps_in_revolution = 0;
  for (auto& s : m.revolution_sum) s = {};
}

double Simulation::rpm(std::size_t rotor) const { return impl_->geometry.at(rotor)->spec().rpm; }

void Simulation::set_trim_target(std::size_t rotor, TrimTarget target, double value) {
  auto& tc = impl_->trim.at(rotor);
  const double slope = tc.analytic_slope;
  tc = sim::TrimController{};
  tc.target = target;
  tc.value = value;
  tc.analytic_slope = slope;
}

bool Simulation::trim_converged(std::size_t rotor, double tolerance) const {
  const auto& tc = impl_->trim.at(rotor);
  return tc.target == TrimTarget::none || (tc.updates() > 0 && tc.last_error() < tolerance);
}

void Simulation::set_wind(const Vec3Array& wind_mps) {
  impl_->wind = Vec3(wind_mps[0], wind_mps[1], wind_mps[2]);
  for (auto& w : impl_->wakes) w->set_wind(impl_->wind);
}

Vec3Array Simulation::wind() const { return {impl_->wind.x(), impl_->wind.y(), impl_->wind.z()}; }

void Simulation::velocity(const double* points, std::size_t n, double* velocity) const {
  field::VortexSegments segs;
  impl_->collect_segments(nullptr, impl_->t, segs, true);
  std::vector<double> pts(points, points + 3 * n), vel;
  impl_->evaluate(segs, pts, vel);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) velocity[3 * i + k] = vel[3 * i + k] + impl_->wind[k];
}

std::size_t Simulation::markers() const {
  std::size_t n = 0;
  for (const auto& w : impl_->wakes) n += w->free_markers();
  return n;
}

long Simulation::rhs_evaluations() const { return impl_->integrator.rhs_evaluations(); }

std::vector<FilamentSnapshot> Simulation::wake_snapshot() const {
  std::vector<FilamentSnapshot> out;
  for (std::size_t r = 0; r < impl_->wakes.size(); ++r) {
    for (auto& f : impl_->wakes[r]->filaments(impl_->t)) {
      FilamentSnapshot s;
      for (const auto& p : f.points) s.points.push_back({p.x(), p.y(), p.z()});
      s.gamma = std::move(f.gamma);
      s.core_radius = std::move(f.core_radius);
      s.rotor = int(r);
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace dustwake

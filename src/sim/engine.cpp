// Engine: the coupled step (see the header) and the held case it steps.
#include "dustwake/engine.hpp"

#include <optional>

#include "sim/dust_air.hpp"

namespace dustwake {
namespace {

// The events of one step: the counters after it less those before.
DustCounters since(const DustCounters& before, const DustCounters& after) {
  DustCounters d;
  d.entrainments = after.entrainments - before.entrainments;
  d.depositions = after.depositions - before.depositions;
  d.exits = after.exits - before.exits;
  d.impacts = after.impacts - before.impacts;
  d.rebounds = after.rebounds - before.rebounds;
  d.ejections = after.ejections - before.ejections;
  d.returned_to_bed = after.returned_to_bed - before.returned_to_bed;
  d.merges = after.merges - before.merges;
  d.merged_away = after.merged_away - before.merged_away;
  return d;
}

}  // namespace

Case held_case(const Case& c, const std::vector<double>& collective_deg) {
  Case h = c;
  for (std::size_t r = 0; r < h.rotors.size(); ++r) {
    h.rotors[r].collective_deg = collective_deg.at(r);
    h.rotors[r].trim_thrust_N.reset();
  }
  h.ground_effect.reset();
  return h;
}

Case trim_and_hold(const Case& c, const std::function<bool()>& should_stop) {
  return held_case(c, trim_collectives_out_of_ground_effect(c, 45.0, should_stop));
}

std::vector<double> held_collectives(const Case& held) {
  std::vector<double> out;
  for (const RotorSpec& r : held.rotors) out.push_back(r.collective_deg.value_or(0.0));
  return out;
}

struct Engine::Impl {
  Case held;
  Simulation wake;
  std::optional<DustCloud> dust;
  sim::DustAir air;  // the dust's air velocity: direct, or the velocity grid

  explicit Impl(const Case& c) : held(c), wake(c), air(c) {
    if (c.dust) dust.emplace(c);
  }
};

Engine::Engine(const Case& held) : impl_(std::make_unique<Impl>(held)) {}
Engine::~Engine() = default;

DustCounters Engine::step() {
  Impl& m = *impl_;
  const DustCounters before = m.dust ? m.dust->counters() : DustCounters{};
  if (m.dust) m.air.step(*m.dust, m.wake);  // dust in the flow at t
  m.wake.step();  // solve the blades, emit, move the wake, age, account
  return m.dust ? since(before, m.dust->counters()) : DustCounters{};  // events
}

void Engine::set_wind(const Vec3Array& wind_mps) {
  if (wind_mps == impl_->wake.wind()) return;
  impl_->wake.set_wind(wind_mps);
  impl_->air.resample();
}

const Case& Engine::held() const { return impl_->held; }
Simulation& Engine::simulation() { return impl_->wake; }
const Simulation& Engine::simulation() const { return impl_->wake; }
DustCloud* Engine::dust() { return impl_->dust ? &*impl_->dust : nullptr; }
const DustCloud* Engine::dust() const { return impl_->dust ? &*impl_->dust : nullptr; }

bool Engine::has_velocity_grid() const { return impl_->air.has_grid(); }
std::size_t Engine::velocity_grid_nodes() const {
  return impl_->air.grid() ? impl_->air.grid()->node_count() : 0;
}
long Engine::velocity_grid_refreshes() const { return impl_->air.refreshes(); }
std::string Engine::save_velocity_grid_state() const { return impl_->air.save_state(); }
void Engine::load_velocity_grid_state(const std::string& bytes) { impl_->air.load_state(bytes); }

}  // namespace dustwake

// The C API's frame-loop entry points (dustwake.h: Wind, Frames with a time budget, Queries
// for a host): what a flight simulator's frame needs beside the step, each one call through
// guard() (capi_internal.hpp), its arguments checked before anything changes.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "capi_internal.hpp"
#include "dustwake/cluster_store.hpp"

namespace dustwake::capi {
namespace {

// requested - simulated, never below 0: a step may end up to kTimeSlack_s past the target.
double behind(const dw_sim& s) { return std::max(0.0, s.requested_s - s.sim().time()); }

// The slots of the moving clusters (boundary layer and airborne), in slot order.
std::vector<std::size_t> moving_slots(const dw_sim& s) {
  std::vector<std::size_t> slots;
  if (!s.dust()) return slots;
  const dustwake::ClusterStore& c = s.dust()->clusters();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (dustwake::is_mobilised(c.state[i])) slots.push_back(i);
  return slots;
}

}  // namespace
}  // namespace dustwake::capi

using namespace dustwake::capi;

extern "C" {

dw_status dw_sim_set_wind(dw_sim* sim, const double wind_mps[3]) {
  return guard(sim, "dw_sim_set_wind", Access::write, [&] {
    require_vector3_in_key_range(wind_mps, "wind_mps", "air.wind_mps");
    sim->engine->set_wind({wind_mps[0], wind_mps[1], wind_mps[2]});
  });
}

dw_status dw_sim_wind(const dw_sim* sim, double wind_mps[3]) {
  return guard(sim, "dw_sim_wind", Access::read, [&] {
    require_pointer(wind_mps, "wind_mps");
    const dustwake::Vec3Array w = sim->sim().wind();
    std::copy(w.begin(), w.end(), wind_mps);
  });
}

dw_status dw_sim_step_budget(dw_sim* sim, double dt_s, double max_wall_s, double* behind_s) {
  return guard(sim, "dw_sim_step_budget", Access::write, [&] {
    require_finite(dt_s, "dt_s");
    if (!(dt_s > 0.0)) fail(DW_ERR_ARGUMENT, "dt_s = " + number(dt_s) + " s must be > 0");
    require_finite(max_wall_s, "max_wall_s");
    if (max_wall_s < 0.0)
      fail(DW_ERR_ARGUMENT, "max_wall_s = " + number(max_wall_s) + " s must be >= 0");
    advance_to(*sim, sim->requested_s + dt_s, max_wall_s);
    if (behind_s) *behind_s = behind(*sim);
  });
}

dw_status dw_sim_behind(const dw_sim* sim, double* behind_s) {
  return guard(sim, "dw_sim_behind", Access::read, [&] {
    require_pointer(behind_s, "behind_s");
    *behind_s = behind(*sim);
  });
}

dw_status dw_sim_rotor_geometry(const dw_sim* sim, size_t rotor, double* radius_m, int* blades,
                                double* chord_m, double hub_m[3], double* rpm,
                                double* collective_deg) {
  return guard(sim, "dw_sim_rotor_geometry", Access::read, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    const dustwake::RotorSpec& spec = sim->held().rotors[r];
    if (radius_m) *radius_m = spec.radius_m;
    if (blades) *blades = spec.blades;
    if (chord_m) *chord_m = spec.chord_m;
    if (hub_m) {
      const dustwake::Vec3Array hub = sim->sim().hub_position(r, sim->requested_s);
      std::copy(hub.begin(), hub.end(), hub_m);
    }
    if (rpm) *rpm = sim->sim().rpm(r);
    if (collective_deg) *collective_deg = sim->sim().collective_deg(r);
  });
}

dw_status dw_sim_moving_cluster_count(const dw_sim* sim, size_t* count) {
  return guard(sim, "dw_sim_moving_cluster_count", Access::read, [&] {
    require_pointer(count, "count");
    std::size_t n = 0;
    if (sim->dust())
      for (ClusterState state : sim->dust()->clusters().state)
        n += dustwake::is_mobilised(state) ? 1 : 0;
    *count = n;
  });
}

dw_status dw_sim_export_moving_clusters(const dw_sim* sim, size_t capacity, double* x, double* y,
                                        double* z, double* u, double* v, double* w,
                                        double* diameter, double* weight, int* state) {
  return guard(sim, "dw_sim_export_moving_clusters", Access::read, [&] {
    const std::vector<std::size_t> slots = moving_slots(*sim);
    if (capacity < slots.size())
      fail(DW_ERR_ARGUMENT, "capacity = " + std::to_string(capacity) + " is smaller than the " +
                                std::to_string(slots.size()) +
                                " moving clusters (dw_sim_moving_cluster_count); nothing written");
    if (slots.empty()) return;
    export_clusters(sim->dust()->clusters(), slots, {x, y, z, u, v, w, diameter, weight, state});
  });
}

dw_status dw_sim_loads_time(const dw_sim* sim, double* t_s) {
  return guard(sim, "dw_sim_loads_time", Access::read, [&] {
    require_pointer(t_s, "t_s");
    if (sim->sim().steps() == 0)
      fail(DW_ERR_STATE, "no loads before the first internal step (advance by at least " +
                             number(sim->sim().dt()) + " s first)");
    *t_s = sim->sim().loads_time();
  });
}

}  // extern "C"

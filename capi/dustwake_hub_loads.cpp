// The C API's cyclic pitch and full hub loads (dustwake.h, Rotors).
#include <cmath>

#include "capi_internal.hpp"

using namespace dustwake::capi;

namespace {

void copy_out(const dustwake::Vec3Array& from, double* to) {
  for (int k = 0; k < 3; ++k) to[k] = from[k];
}

}  // namespace

extern "C" {

dw_status dw_sim_set_cyclic(dw_sim* sim, size_t rotor, double cyclic_1c_deg,
                            double cyclic_1s_deg) {
  return guard(sim, "dw_sim_set_cyclic", Access::write, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_in_key_range(cyclic_1c_deg, "cyclic_1c_deg", "rotor.N.cyclic_1c_deg");
    require_in_key_range(cyclic_1s_deg, "cyclic_1s_deg", "rotor.N.cyclic_1s_deg");
    sim->sim().set_cyclic_deg(r, cyclic_1c_deg, cyclic_1s_deg);
  });
}

dw_status dw_sim_cyclic(const dw_sim* sim, size_t rotor, double* cyclic_1c_deg,
                        double* cyclic_1s_deg) {
  return guard(sim, "dw_sim_cyclic", Access::read, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_pointer(cyclic_1c_deg, "cyclic_1c_deg");
    require_pointer(cyclic_1s_deg, "cyclic_1s_deg");
    const auto cyclic = sim->sim().cyclic_deg(r);
    *cyclic_1c_deg = cyclic[0];
    *cyclic_1s_deg = cyclic[1];
  });
}

dw_status dw_sim_rotor_hub_loads(const dw_sim* sim, size_t rotor, int frame, int average,
                                 double force_N[3], double moment_Nm[3]) {
  return guard(sim, "dw_sim_rotor_hub_loads", Access::read, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    if (frame != DW_FRAME_WORLD && frame != DW_FRAME_HUB)
      fail(DW_ERR_ARGUMENT, "frame = " + std::to_string(frame) +
                                " is not DW_FRAME_WORLD (0) or DW_FRAME_HUB (1)");
    if (average != DW_LOADS_INSTANT && average != DW_LOADS_REVOLUTION_MEAN)
      fail(DW_ERR_ARGUMENT, "average = " + std::to_string(average) +
                                " is not DW_LOADS_INSTANT (0) or DW_LOADS_REVOLUTION_MEAN (1)");
    require_pointer(force_N, "force_N");
    require_pointer(moment_Nm, "moment_Nm");
    const dustwake::Simulation& s = sim->sim();
    if (s.steps() == 0)
      fail(DW_ERR_STATE, "no loads before the first internal step (advance by at least " +
                             number(s.dt()) + " s first)");
    const long per_revolution = std::lround(s.revolution_period() / s.dt());
    if (average == DW_LOADS_REVOLUTION_MEAN && s.steps() < per_revolution)
      fail(DW_ERR_STATE, "no revolution mean before the first completed revolution (" +
                             std::to_string(per_revolution) + " internal steps; " +
                             std::to_string(s.steps()) + " taken)");
    const dustwake::RotorResult l =
        average == DW_LOADS_INSTANT ? s.rotor_results()[r] : s.revolution_mean()[r];
    copy_out(frame == DW_FRAME_WORLD ? l.force_N : l.hub_force_N, force_N);
    copy_out(frame == DW_FRAME_WORLD ? l.moment_Nm : l.hub_moment_Nm, moment_Nm);
  });
}

}  // extern "C"

// What the C API's tests share: a handle that owns a dw_sim and fails the test case when the
// handle cannot be made, and the two small cases most of them run.
#pragma once

#include <doctest/doctest.h>

#include <string>

#include "dustwake.h"

namespace dustwake::testing {

struct Handle {
  dw_sim* sim = nullptr;
  explicit Handle(dw_sim* s) : sim(s) {}
  explicit Handle(const std::string& toml) {
    const dw_status s = dw_sim_create_from_string(toml.c_str(), &sim);
    INFO(std::string(dw_last_error(nullptr)));
    REQUIRE(s == DW_OK);
    REQUIRE(sim != nullptr);
  }
  ~Handle() { dw_sim_destroy(sim); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator dw_sim*() const { return sim; }
};

// The Bo105 rotor at z/R = 1 with a one-turn wake: 12 steps per revolution of 11.8 ms.
inline std::string rotor_case(const std::string& extra = "", const std::string& threads = "1") {
  return "[run]\nthreads = " + threads + "\n"
         "[[rotor]]\nblades = 4\nradius_m = 4.912\nchord_m = 0.27\nroot_cutout = 0.22\n"
         "twist_deg = -6.2\nrpm = 424.0\nhub_m = [0.0, 0.0, 4.912]\ncollective_deg = 7.0\n"
         "stations = 10\n"
         "[wake]\nazimuth_step_deg = 30.0\nturns = 1.0\n"
         "[ground]\nimages = true\n" + extra;
}

// No rotor, a 20 m/s wind over a small bed of 100 um grains: lift-offs in the first step,
// exits soon after (the domain is 2 m wide); a placed 1 mm grain falls and is deposited.
inline std::string wind_dust_case() {
  return "[air]\nwind_mps = [20.0, 0.0, 0.0]\n"
         "[dust]\ndiameter_um = 100\ndomain_half_width_m = 1.0\n"
         "[dust.bed]\nsize_m = 1.0\nparticles = 50\n"
         "[[dust.cluster]]\nposition_m = [0.0, 0.0, 0.3]\nvelocity_mps = [0.0, 0.0, -5.0]\n"
         "diameter_um = 1000\n";
}

}  // namespace dustwake::testing

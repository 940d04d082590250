// The C API's full hub loads and cyclic pitch (dw_sim_rotor_hub_loads, dw_sim_set_cyclic):
// arguments, frames, the revolution mean, and the cyclic in the state. The physics of the
// loads is checked in tests/test_hub_loads.cpp.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "capi_handle.hpp"
#include "dustwake.h"

namespace {

using dustwake::testing::Handle;

constexpr double kPi = 3.14159265358979323846;

// The Bo105 rotor at z/R = 1 with a one-turn wake at 30 deg steps: 12 steps per revolution.
std::string small_rotor_case(const std::string& rotor_extra = "") {
  return "[run]\nthreads = 1\n"
         "[[rotor]]\nhub_m = [0.0, 0.0, 4.912]\ncollective_deg = 7.0\nstations = 10\n" +
         rotor_extra +
         "[wake]\nazimuth_step_deg = 30.0\nturns = 1.0\n[ground]\nimages = true\n";
}

struct Loads {
  double force[3], moment[3];
};

Loads hub_loads(dw_sim* sim, int frame, int average) {
  Loads l{};
  const dw_status s = dw_sim_rotor_hub_loads(sim, 0, frame, average, l.force, l.moment);
  INFO(dw_last_error(sim));
  REQUIRE(s == DW_OK);
  return l;
}

}  // namespace

TEST_CASE("capi hub loads: arguments, and no loads before a step or a mean before a turn") {
  Handle sim(small_rotor_case());
  double f[3], m[3];
  CHECK(dw_sim_rotor_hub_loads(nullptr, 0, DW_FRAME_HUB, DW_LOADS_INSTANT, f, m) == DW_ERR_NULL);
  CHECK(dw_sim_rotor_hub_loads(sim, 0, DW_FRAME_HUB, DW_LOADS_INSTANT, f, m) == DW_ERR_STATE);
  REQUIRE(dw_sim_step(sim, 0.02) == DW_OK);
  CHECK(dw_sim_rotor_hub_loads(sim, 0, DW_FRAME_HUB, DW_LOADS_INSTANT, f, m) == DW_OK);
  CHECK(dw_sim_rotor_hub_loads(sim, 0, DW_FRAME_HUB, DW_LOADS_REVOLUTION_MEAN, f, m) == DW_ERR_STATE);
  CHECK(std::string(dw_last_error(sim)).find("revolution") != std::string::npos);
  CHECK(dw_sim_rotor_hub_loads(sim, 1, DW_FRAME_HUB, DW_LOADS_INSTANT, f, m) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_rotor_hub_loads(sim, 0, 2, DW_LOADS_INSTANT, f, m) == DW_ERR_ARGUMENT);
  CHECK(std::string(dw_last_error(sim)).find("frame = 2") != std::string::npos);
  CHECK(dw_sim_rotor_hub_loads(sim, 0, DW_FRAME_HUB, -1, f, m) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_rotor_hub_loads(sim, 0, DW_FRAME_HUB, DW_LOADS_INSTANT, nullptr, m) == DW_ERR_NULL);
  CHECK(dw_sim_rotor_hub_loads(sim, 0, DW_FRAME_HUB, DW_LOADS_INSTANT, f, nullptr) == DW_ERR_NULL);
  REQUIRE(dw_sim_step(sim, 1.0 / 7.07) == DW_OK);  // one revolution is 0.1415 s
  CHECK(dw_sim_rotor_hub_loads(sim, 0, DW_FRAME_HUB, DW_LOADS_REVOLUTION_MEAN, f, m) == DW_OK);
}

TEST_CASE("capi hub loads: the hub frame is the world frame turned by the hub's attitude") {
  Handle sim(small_rotor_case());
  const double attitude[3] = {5.0, 10.0, 30.0}, rate[3] = {0.0, 0.0, 0.0};
  REQUIRE(dw_sim_set_hub_attitude(sim, 0, attitude, rate) == DW_OK);
  REQUIRE(dw_sim_step(sim, 0.05) == DW_OK);
  const Loads world = hub_loads(sim, DW_FRAME_WORLD, DW_LOADS_INSTANT);
  const Loads hub = hub_loads(sim, DW_FRAME_HUB, DW_LOADS_INSTANT);
  // R = Rz(yaw) Ry(-pitch) Rx(roll) takes hub-frame vectors into the world (dustwake.h).
  const double deg = kPi / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(30.0 * deg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-10.0 * deg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(5.0 * deg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d f = r * Eigen::Vector3d(hub.force), m = r * Eigen::Vector3d(hub.moment);
  const double scale_f = Eigen::Vector3d(world.force).norm();
  const double scale_m = Eigen::Vector3d(world.moment).norm();
  for (int k = 0; k < 3; ++k) {
    CHECK(std::abs(f[k] - world.force[k]) < 1e-12 * scale_f);
    CHECK(std::abs(m[k] - world.moment[k]) < 1e-12 * scale_m);
  }
  // The hub-frame z force is the thrust of dw_sim_rotor_loads.
  double thrust = 0, torque = 0, power = 0, ct = 0;
  REQUIRE(dw_sim_rotor_loads(sim, 0, &thrust, &torque, &power, &ct) == DW_OK);
  CHECK(hub.force[2] == doctest::Approx(thrust).epsilon(1e-12));
  CHECK(hub.moment[2] == doctest::Approx(-torque).epsilon(1e-12));
}

TEST_CASE("capi cyclic: the case's cyclic is read back, set, refused out of range, and saved") {
  Handle sim(small_rotor_case("cyclic_1c_deg = 1.5\ncyclic_1s_deg = -0.5\n"));
  double c1 = 0, s1 = 0;
  REQUIRE(dw_sim_cyclic(sim, 0, &c1, &s1) == DW_OK);
  CHECK(c1 == doctest::Approx(1.5).epsilon(1e-15));
  CHECK(s1 == doctest::Approx(-0.5).epsilon(1e-15));
  CHECK(dw_sim_set_cyclic(sim, 0, 20.5, 0.0) == DW_ERR_ARGUMENT);
  CHECK(std::string(dw_last_error(sim)).find("cyclic_1c_deg = 20.5 is out of range: rotor.N.cyclic_1c_deg must be in [-20, 20]") !=
        std::string::npos);
  CHECK(dw_sim_set_cyclic(sim, 0, 0.0, std::numeric_limits<double>::quiet_NaN()) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_cyclic(sim, 1, 0.0, 0.0) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_cyclic(sim, 0, nullptr, &s1) == DW_ERR_NULL);
  REQUIRE(dw_sim_cyclic(sim, 0, &c1, &s1) == DW_OK);
  CHECK(c1 == doctest::Approx(1.5).epsilon(1e-15));  // the refused calls changed nothing

  // A cyclic set between frames is part of the state: a restored copy goes on alike.
  REQUIRE(dw_sim_step(sim, 0.03) == DW_OK);
  REQUIRE(dw_sim_set_cyclic(sim, 0, 3.0, 2.0) == DW_OK);
  std::size_t size = 0;
  REQUIRE(dw_sim_state_size(sim, &size) == DW_OK);
  std::vector<unsigned char> state(size);
  REQUIRE(dw_sim_get_state(sim, state.data(), size, &size) == DW_OK);
  Handle copy(small_rotor_case("cyclic_1c_deg = 1.5\ncyclic_1s_deg = -0.5\n"));
  REQUIRE(dw_sim_set_state(copy, state.data(), size) == DW_OK);
  REQUIRE(dw_sim_cyclic(copy, 0, &c1, &s1) == DW_OK);
  CHECK(c1 == 3.0);
  CHECK(s1 == 2.0);
  REQUIRE(dw_sim_step(sim, 0.03) == DW_OK);
  REQUIRE(dw_sim_step(copy, 0.03) == DW_OK);
  const Loads a = hub_loads(sim, DW_FRAME_HUB, DW_LOADS_INSTANT);
  const Loads b = hub_loads(copy, DW_FRAME_HUB, DW_LOADS_INSTANT);
  for (int k = 0; k < 3; ++k) {
    CHECK(a.force[k] == b.force[k]);
    CHECK(a.moment[k] == b.moment[k]);
  }
}

TEST_CASE("capi cyclic: a cyclic set through the API equals the same cyclic in the case") {
  Handle from_case(small_rotor_case("cyclic_1c_deg = 2.0\ncyclic_1s_deg = 1.0\n"));
  Handle from_api(small_rotor_case());
  REQUIRE(dw_sim_set_cyclic(from_api, 0, 2.0, 1.0) == DW_OK);
  REQUIRE(dw_sim_step(from_case, 0.1) == DW_OK);
  REQUIRE(dw_sim_step(from_api, 0.1) == DW_OK);
  const Loads a = hub_loads(from_case, DW_FRAME_WORLD, DW_LOADS_INSTANT);
  const Loads b = hub_loads(from_api, DW_FRAME_WORLD, DW_LOADS_INSTANT);
  for (int k = 0; k < 3; ++k) {
    CHECK(a.force[k] == b.force[k]);
    CHECK(a.moment[k] == b.moment[k]);
  }
  // And it tilts the moment: theta_1c > 0 pitches nose down (+y) on rigid blades.
  Handle level(small_rotor_case());
  REQUIRE(dw_sim_step(level, 0.1) == DW_OK);
  CHECK(a.moment[1] > hub_loads(level, DW_FRAME_WORLD, DW_LOADS_INSTANT).moment[1]);
}

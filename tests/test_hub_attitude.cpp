// Hub attitude (Simulation::set_hub_attitude, dw_sim_set_hub_attitude): checked against
// symmetries of the free wake, which hold exactly in exact arithmetic.
//  - Without the ground and without wind the physics has no preferred direction: a rotor tilted
//    by any rotation R gives the same thrust (now along R e_z), and its velocity field is the
//    level rotor's turned, v_tilted(hub + R d) = R v_level(hub + d).
//  - A hub frame that turns about the shaft axis at w moves every blade section as a rotor
//    spinning at Omega + w would (w x r adds to Omega x r), so before the wake has any say
//    (the first step of an impulsive start) the thrust is that rotor's.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "dustwake.h"
#include "dustwake/case.hpp"
#include "dustwake/simulation.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

// The Bo105 rotor, one-turn wake at 30 deg steps, in free air (no images), impulsive start so
// that no prescribed (level) wake is laid down at t = 0. The symmetry holds for the ODE, not
// for ARKODE's step control, whose error norm weighs each coordinate by its own size (rtol
// |x_i| + atol) and so is not rotation invariant: tight tolerances (1e-6) keep the two runs
// within 1e-5 of each other (measured 1.4e-5 on the thrust after 8 steps; at the default
// 1e-3 they drift apart by 4% in 14 steps of this coarse wake).
std::string free_air_case(double rpm = 424.0, double hub_z = 20.0, const std::string& tol =
                                                                       "rtol = 1e-6\natol_m = 1e-6\n") {
  return "[run]\nthreads = 1\n"
         "[[rotor]]\nblades = 4\nradius_m = 4.912\nchord_m = 0.27\nroot_cutout = 0.22\n"
         "twist_deg = -6.2\nrpm = " + std::to_string(rpm) +
         "\nhub_m = [1.0, -2.0, " + std::to_string(hub_z) + "]\ncollective_deg = 7.0\n"
         "stations = 10\n"
         "[wake]\nazimuth_step_deg = 30.0\nturns = 1.0\nstart = \"impulsive\"\n" + tol +
         "[ground]\nimages = false\n";
}

Eigen::Matrix3d hub_frame(double roll_deg, double pitch_deg, double yaw_deg) {
  const double d = kPi / 180.0;
  return (Eigen::AngleAxisd(yaw_deg * d, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-pitch_deg * d, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * d, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

TEST_CASE("hub attitude: a tilted rotor in free air is the level one turned") {
  const dustwake::Case c = dustwake::parse_case(free_air_case());
  dustwake::Simulation level(c), tilted(c);
  const double roll = 10.0, pitch = 20.0, yaw = 30.0;
  tilted.set_hub_attitude(0, 0.0, {roll, pitch, yaw}, {0.0, 0.0, 0.0});
  const Eigen::Matrix3d r = hub_frame(roll, pitch, yaw);

  // The shaft axis and the angles read back.
  const auto axis = tilted.shaft_axis(0, 0.0);
  for (int k = 0; k < 3; ++k) CHECK(axis[k] == doctest::Approx(r(k, 2)).epsilon(1e-14));
  const auto angles = tilted.hub_attitude_deg(0, 0.0);
  CHECK(angles[0] == doctest::Approx(roll).epsilon(1e-12));
  CHECK(angles[1] == doctest::Approx(pitch).epsilon(1e-12));
  CHECK(angles[2] == doctest::Approx(yaw).epsilon(1e-12));

  for (int k = 0; k < 8; ++k) {  // two thirds of a turn
    level.step();
    tilted.step();
  }
  const double t_level = level.rotor_results()[0].thrust_N,
               t_tilted = tilted.rotor_results()[0].thrust_N;
  MESSAGE("thrust level " << t_level << " N, tilted " << t_tilted << " N");
  CHECK(t_tilted == doctest::Approx(t_level).epsilon(1e-4));
  CHECK(level.rotor_results()[0].torque_Nm ==
        doctest::Approx(tilted.rotor_results()[0].torque_Nm).epsilon(1e-4));

  // Points around and below the disk, in the hub frame (d) and turned (R d).
  const Eigen::Vector3d hub(1.0, -2.0, 20.0);
  std::vector<double> p_level, p_tilted;
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.0, 0.0, -2.0), Eigen::Vector3d(3.0, 1.0, -1.0),
                                  Eigen::Vector3d(-4.0, 2.0, -6.0), Eigen::Vector3d(6.0, -3.0, 1.0)}) {
    const Eigen::Vector3d a = hub + d, b = hub + r * d;
    p_level.insert(p_level.end(), {a.x(), a.y(), a.z()});
    p_tilted.insert(p_tilted.end(), {b.x(), b.y(), b.z()});
  }
  std::vector<double> v_level(p_level.size()), v_tilted(p_tilted.size());
  level.velocity(p_level.data(), p_level.size() / 3, v_level.data());
  tilted.velocity(p_tilted.data(), p_tilted.size() / 3, v_tilted.data());
  // Measured against the largest speed sampled (7.3 m/s): the points near the axis see the
  // small differences of the two wakes' markers more than the loads do.
  double scale = 0.0;
  for (std::size_t i = 0; i < v_level.size(); i += 3)
    scale = std::max(scale, Eigen::Vector3d(v_level[i], v_level[i + 1], v_level[i + 2]).norm());
  for (std::size_t i = 0; i < v_level.size(); i += 3) {
    const Eigen::Vector3d turned = r * Eigen::Vector3d(v_level[i], v_level[i + 1], v_level[i + 2]);
    const Eigen::Vector3d got(v_tilted[i], v_tilted[i + 1], v_tilted[i + 2]);
    CAPTURE(i / 3);
    CAPTURE(turned.transpose());
    CAPTURE(got.transpose());
    CHECK((got - turned).norm() <= 1e-3 * scale);
  }
}

TEST_CASE("hub attitude: a hub frame turning about the shaft adds its rate to the rotor's") {
  const double rpm = 424.0, extra_rpm = 20.0;
  dustwake::Simulation turning(dustwake::parse_case(free_air_case(rpm)));
  dustwake::Simulation faster(dustwake::parse_case(free_air_case(rpm + extra_rpm)));
  turning.set_hub_attitude(0, 0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, extra_rpm * 2.0 * kPi / 60.0});
  turning.step();
  faster.step();
  const double a = turning.rotor_results()[0].thrust_N, b = faster.rotor_results()[0].thrust_N;
  MESSAGE("first-step thrust: turning frame " << a << " N, rotor at " << rpm + extra_rpm
                                               << " rpm " << b << " N");
  CHECK(a == doctest::Approx(b).epsilon(1e-9));
  // Without the frame's rate the thrust is clearly lower: the check above can fail.
  dustwake::Simulation plain(dustwake::parse_case(free_air_case(rpm)));
  plain.step();
  CHECK(plain.rotor_results()[0].thrust_N < 0.95 * b);
}

TEST_CASE("hub attitude: the C API sets and reads it, refuses bad values and keeps it in a state") {
  dw_sim* sim = nullptr;
  REQUIRE(dw_sim_create_from_string(free_air_case().c_str(), &sim) == DW_OK);
  const double angles[3] = {-5.0, 8.0, 120.0}, rate[3] = {0.0, 0.1, 0.0};
  REQUIRE(dw_sim_set_hub_attitude(sim, 0, angles, rate) == DW_OK);
  double got[3] = {0, 0, 0}, got_rate[3] = {0, 0, 0}, axis[3] = {0, 0, 0};
  REQUIRE(dw_sim_hub_attitude(sim, 0, got, got_rate, axis) == DW_OK);
  for (int k = 0; k < 3; ++k) {
    CHECK(got[k] == doctest::Approx(angles[k]).epsilon(1e-12));
    CHECK(got_rate[k] == rate[k]);
  }
  const Eigen::Matrix3d r = hub_frame(angles[0], angles[1], angles[2]);
  for (int k = 0; k < 3; ++k) CHECK(axis[k] == doctest::Approx(r(k, 2)).epsilon(1e-14));
  // After 0.1 s of turning at 0.1 rad/s about y the pitch has moved by -0.573 deg (a turn
  // about +y tilts the shaft toward +x: nose down).
  REQUIRE(dw_sim_advance_to(sim, 0.1) == DW_OK);
  REQUIRE(dw_sim_hub_attitude(sim, 0, got, nullptr, nullptr) == DW_OK);
  const Eigen::Matrix3d later = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix() * r;
  CHECK(std::asin(later(2, 0)) * 180.0 / kPi == doctest::Approx(got[1]).epsilon(1e-9));

  const double bad[3] = {0.0, NAN, 0.0}, far[3] = {0.0, 400.0, 0.0}, fast[3] = {0.0, 0.0, 150.0};
  CHECK(dw_sim_set_hub_attitude(sim, 0, bad, rate) == DW_ERR_ARGUMENT);
  CHECK(std::string(dw_last_error(sim)).find("roll_pitch_yaw_deg[1]") != std::string::npos);
  CHECK(dw_sim_set_hub_attitude(sim, 0, far, rate) == DW_ERR_ARGUMENT);
  CHECK(std::string(dw_last_error(sim)).find("[-360, 360]") != std::string::npos);
  CHECK(dw_sim_set_hub_attitude(sim, 0, angles, fast) == DW_ERR_ARGUMENT);
  CHECK(std::string(dw_last_error(sim)).find("angular_velocity_rad_s[2]") != std::string::npos);
  CHECK(dw_sim_set_hub_attitude(sim, 1, angles, rate) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_hub_attitude(sim, 0, nullptr, rate) == DW_ERR_NULL);
  CHECK(dw_sim_set_hub_attitude(nullptr, 0, angles, rate) == DW_ERR_NULL);
  CHECK(dw_sim_hub_attitude(nullptr, 0, got, got_rate, axis) == DW_ERR_NULL);

  // The attitude is part of the state: a handle rolled back to it turns on from there.
  size_t size = 0;
  REQUIRE(dw_sim_state_size(sim, &size) == DW_OK);
  std::vector<unsigned char> saved(size);
  REQUIRE(dw_sim_get_state(sim, saved.data(), saved.size(), &size) == DW_OK);
  const double level[3] = {0, 0, 0}, still[3] = {0, 0, 0};
  REQUIRE(dw_sim_set_hub_attitude(sim, 0, level, still) == DW_OK);
  REQUIRE(dw_sim_set_state(sim, saved.data(), saved.size()) == DW_OK);
  double again[3] = {0, 0, 0};
  REQUIRE(dw_sim_hub_attitude(sim, 0, again, nullptr, nullptr) == DW_OK);
  for (int k = 0; k < 3; ++k) CHECK(again[k] == got[k]);
  dw_sim_destroy(sim);
}

// The full hub loads (rotor::rotor_loads' force and moment vectors) and cyclic pitch: symmetry
// in hover, consistency with the scalar loads, and the moment of a cyclic on rigid blades
// against blade-element theory's closed form.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "dustwake/case.hpp"
#include "dustwake/simulation.hpp"

namespace {

using dustwake::Case;
using dustwake::RotorResult;
using dustwake::Simulation;

constexpr double kPi = 3.14159265358979323846;

// The revolution-mean loads after `revolutions` turns of the case.
RotorResult mean_after(const Case& c, int revolutions) {
  Simulation sim(c);
  const long steps = std::lround(revolutions * sim.revolution_period() / sim.dt());
  for (long k = 0; k < steps; ++k) sim.step();
  return sim.revolution_mean()[0];
}

// The Bo105 in hover at z/R = 1 over the ground, coarse wake (15 deg, 4 turns).
Case hover_case() {
  return dustwake::parse_case(R"(
[run]
threads = 1
[[rotor]]
collective_deg = 8.0
hub_m = [0.0, 0.0, 4.912]
[wake]
turns = 4.0
[ground]
images = true
)", {}, "hub loads hover");
}

// A lightly loaded rotor (solidity 0.0013, no twist) climbing at 10 m/s out of ground effect
// (the air comes down through the disk): its inflow is the climb, almost unchanged by the
// blades, so a cyclic's first-harmonic inflow is small and blade-element theory with uniform
// inflow holds.
Case climb_case(double cyclic_1c_deg, double cyclic_1s_deg) {
  return dustwake::parse_case(R"(
[run]
threads = 1
[air]
wind_mps = [0.0, 0.0, -10.0]
[[rotor]]
chord_m = 0.0064
twist_deg = 0.0
collective_deg = 8.0
hub_m = [0.0, 0.0, 50.0]
cyclic_1c_deg = )" + std::to_string(cyclic_1c_deg) + R"(
cyclic_1s_deg = )" + std::to_string(cyclic_1s_deg) + R"(
[wake]
turns = 4.0
start = "impulsive"
[ground]
images = false
)", {}, "hub loads climb");
}

// Blade-element theory, rigid blades, uniform inflow U_P: a cyclic amplitude theta_1 (rad)
// adds the section lift 1/2 rho c a theta_1 W U_T along the shaft (U_T = Omega r, W the
// section speed), whose first harmonic gives the hub moment (N_b / 2) integral of that r dr:
// M = (N_b / 4) rho c a theta_1 Omega integral_{r0}^{R} r^2 sqrt((Omega r)^2 + U_P^2) dr.
double cyclic_moment(const dustwake::RotorSpec& s, double rho, double up, double theta_1) {
  const double omega = s.rpm * 2.0 * kPi / 60.0, r0 = s.root_cutout * s.radius_m;
  const int n = 2000;  // midpoint rule
  double integral = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = r0 + (i + 0.5) * (s.radius_m - r0) / n;
    integral += r * r * std::hypot(omega * r, up) * (s.radius_m - r0) / n;
  }
  return 0.25 * s.blades * rho * s.chord_m * s.airfoil.lift_slope_per_rad * theta_1 * omega *
         integral;
}

}  // namespace

TEST_CASE("hub loads: in hover the in-plane forces and the tilting moments average to zero") {
  const Case c = hover_case();
  const RotorResult m = mean_after(c, 3);
  const double thrust = m.thrust_N, radius = c.rotors[0].radius_m;
  REQUIRE(thrust > 1e4);
  CHECK(std::abs(m.force_N[0]) < 1e-3 * thrust);
  CHECK(std::abs(m.force_N[1]) < 1e-3 * thrust);
  CHECK(std::abs(m.moment_Nm[0]) < 1e-3 * thrust * radius);
  CHECK(std::abs(m.moment_Nm[1]) < 1e-3 * thrust * radius);
  // The vectors hold the scalar loads: thrust along the shaft, the yaw moment -Q for "ccw".
  CHECK(m.force_N[2] == doctest::Approx(thrust).epsilon(1e-12));
  CHECK(m.moment_Nm[2] == doctest::Approx(-m.torque_Nm).epsilon(1e-12));
  // A level hub: the hub frame is the case frame.
  for (int k = 0; k < 3; ++k) {
    CHECK(m.hub_force_N[k] == m.force_N[k]);
    CHECK(m.hub_moment_Nm[k] == m.moment_Nm[k]);
  }
}

TEST_CASE("hub loads: a cyclic on rigid blades gives blade-element theory's moment in phase") {
  const double theta_1_deg = 2.0, theta_1 = theta_1_deg * kPi / 180.0;
  const Case base = climb_case(0.0, 0.0);
  const RotorResult none = mean_after(base, 4);
  const RotorResult c1c = mean_after(climb_case(theta_1_deg, 0.0), 4);
  const RotorResult c1s = mean_after(climb_case(0.0, theta_1_deg), 4);
  const auto& spec = base.rotors[0];
  const double rho = base.air.density_kg_m3, area = kPi * spec.radius_m * spec.radius_m;
  // Uniform inflow: the climb plus momentum theory's induced velocity in climb.
  const double climb = 10.0;
  const double induced = -0.5 * climb + std::sqrt(0.25 * climb * climb + none.thrust_N / (2 * rho * area));
  const double expected = cyclic_moment(spec, rho, climb + induced, theta_1);
  MESSAGE("theta_1c: pitch moment " << c1c.moment_Nm[1] - none.moment_Nm[1] << " N m, roll "
                                    << c1c.moment_Nm[0] - none.moment_Nm[0]
                                    << "; theta_1s: roll " << c1s.moment_Nm[0] - none.moment_Nm[0]
                                    << ", pitch " << c1s.moment_Nm[1] - none.moment_Nm[1]
                                    << "; blade-element theory " << expected << " N m");
  // theta_1c: more lift over the tail, a nose-down (+y) moment; theta_1s ("ccw"): more lift
  // on the right, a moment rolling the left side down (-x). Rigid blades: no phase lag.
  CHECK(c1c.moment_Nm[1] - none.moment_Nm[1] == doctest::Approx(expected).epsilon(0.05));
  CHECK(-(c1s.moment_Nm[0] - none.moment_Nm[0]) == doctest::Approx(expected).epsilon(0.05));
  CHECK(std::abs(c1c.moment_Nm[0] - none.moment_Nm[0]) < 0.05 * expected);
  CHECK(std::abs(c1s.moment_Nm[1] - none.moment_Nm[1]) < 0.05 * expected);
  // The cyclic leaves the mean thrust as it was (to second order in theta_1).
  CHECK(c1c.thrust_N == doctest::Approx(none.thrust_N).epsilon(0.01));
}

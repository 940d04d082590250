// Rotation sense and several rotors: a clockwise rotor is the mirror image (in the plane
// y = 0) of the counter-clockwise one, so its loads must be the same to round-off; and the
// induced flow of the mirrored wake is the mirrored flow.
#include <doctest/doctest.h>

#include <cmath>

#include "dustwake/case.hpp"
#include "dustwake/simulation.hpp"

namespace {

dustwake::Case small_rotor(const char* rotation) {
  const std::string text = std::string(R"(
[run]
duration_s = 0.5
[[rotor]]
blades = 3
radius_m = 2.0
chord_m = 0.15
root_cutout = 0.2
twist_deg = -8.0
rpm = 900.0
rotation = ")") + rotation + R"("
hub_m = [1.0, 0.0, 2.0]
collective_deg = 9.0
stations = 10
[wake]
azimuth_step_deg = 20.0
turns = 3.0
)";
  return dustwake::parse_case(text, {}, rotation);
}

}  // namespace

TEST_CASE("a cw rotor is the mirror image of the ccw one: equal loads, mirrored flow") {
  dustwake::Simulation ccw(small_rotor("ccw")), cw(small_rotor("cw"));
  for (int k = 0; k < 40; ++k) {
    ccw.step();
    cw.step();
  }
  const auto a = ccw.rotor_results().at(0), b = cw.rotor_results().at(0);
  MESSAGE("ccw T = " << a.thrust_N << " N, cw T = " << b.thrust_N << " N");
  CHECK(a.thrust_N > 0.0);
  CHECK(b.thrust_N == doctest::Approx(a.thrust_N).epsilon(1e-9));
  CHECK(b.power_W == doctest::Approx(a.power_W).epsilon(1e-9));
  const double p[3] = {1.5, 0.7, 0.6}, q[3] = {1.5, -0.7, 0.6};  // mirror points in y = 0
  double va[3], vb[3];
  ccw.velocity(p, 1, va);
  cw.velocity(q, 1, vb);
  CHECK(vb[0] == doctest::Approx(va[0]).epsilon(1e-7));
  CHECK(vb[1] == doctest::Approx(-va[1]).epsilon(1e-7));
  CHECK(vb[2] == doctest::Approx(va[2]).epsilon(1e-7));
}

TEST_CASE("two rotors side by side: each sees the other, symmetric pair has equal thrust") {
  dustwake::Case pair = small_rotor("ccw");
  pair.rotors[0].hub_m = {-2.5, 0.0, 2.0};
  dustwake::RotorSpec right = pair.rotors[0];
  right.hub_m = {2.5, 0.0, 2.0};
  right.rotation = dustwake::Rotation::cw;  // counter-rotating: mirror pair in x = 0
  right.azimuth0_deg = 180.0;
  pair.rotors.push_back(right);
  dustwake::Simulation sim(pair);
  // 20 emission steps (1.1 revolutions). The two rotors' velocities are sums over the same
  // segments in mirrored order, so they differ by rounding; ARKODE's step-size control turns
  // that into a difference of the order of wake.rtol once one of its decisions flips.
  // Measured: 2e-14 relative up to step 20, then 3e-7 at step 25 (with the far wake) or
  // 2e-7 at step 40 (without it), 1e-5 later.
  for (int k = 0; k < 20; ++k) sim.step();
  const auto loads = sim.rotor_results();
  MESSAGE("left T = " << loads[0].thrust_N << " N, right T = " << loads[1].thrust_N << " N");
  CHECK(loads[1].thrust_N == doctest::Approx(loads[0].thrust_N).epsilon(1e-12));
  dustwake::Simulation alone(small_rotor("ccw"));
  for (int k = 0; k < 20; ++k) alone.step();
  CHECK(std::abs(loads[0].thrust_N - alone.rotor_results()[0].thrust_N) > 1e-3);  // interacts
}

TEST_CASE("the same answer for any thread count") {
  dustwake::Case one = small_rotor("ccw"), two = small_rotor("ccw");
  one.run.threads = 1;
  two.run.threads = 2;
  double thrust[2], velocity[2][3];
  const double p[3] = {0.3, -0.4, 0.9};
  for (int k = 0; k < 2; ++k) {
    dustwake::Simulation sim(k == 0 ? one : two);  // sets the thread count it runs with
    for (int s = 0; s < 30; ++s) sim.step();
    thrust[k] = sim.rotor_results()[0].thrust_N;
    sim.velocity(p, 1, velocity[k]);
  }
  CHECK(thrust[1] == thrust[0]);  // bit for bit: every point sums its segments in one order
  for (int i = 0; i < 3; ++i) CHECK(velocity[1][i] == velocity[0][i]);
}

// The Bo105 hovering out of ground effect: the free-vortex-wake rotor against blade-element
// momentum theory (tests/reference/bemt.hpp), trim to the weight, and the induced power factor.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "dustwake/case.hpp"
#include "dustwake/simulation.hpp"
#include "reference/bemt.hpp"

namespace {

constexpr double kWeight = 2300.0 * 9.81;  // N (SPEC 8.1)

// The default case, out of ground effect, with a wake long enough for hover loads.
dustwake::Case hover_case() {
  return dustwake::parse_case(dustwake::default_case_text(),
                              {"ground.images=false", "wake.turns=6",
                               // the reference sum: the test's 1% sits inside the free wake's
                               // scatter, which any change of rounding can move
                               "wake.velocity=\"direct\""},
                              "hover test");
}

}  // namespace

TEST_CASE("Bo105 hover OGE: trim to the weight, against BEMT, induced power factor") {
  const dustwake::Case base = hover_case();
  const double collective = dustwake::trim_collectives_out_of_ground_effect(base, 16.0).at(0);

  // Hold the trimmed collective in a fresh run and average revolutions 3 to 8: the free
  // wake's revolution means scatter by about 1%, the size of the tolerance.
  dustwake::Case held = base;
  held.rotors[0].trim_thrust_N.reset();
  held.rotors[0].collective_deg = collective;
  dustwake::Simulation sim(held);
  const long per_rev = std::lround(sim.revolution_period() / sim.dt());
  dustwake::RotorResult fw;
  constexpr int kFirst = 3, kLast = 8;
  for (int rev = 1; rev <= kLast; ++rev) {
    for (long k = 0; k < per_rev; ++k) sim.step();
    if (rev < kFirst) continue;
    const dustwake::RotorResult m = sim.revolution_mean().at(0);
    const double w = 1.0 / (kLast - kFirst + 1);
    fw.thrust_N += w * m.thrust_N;
    fw.power_W += w * m.power_W;
    fw.CT += w * m.CT;
    fw.induced_power_factor += w * m.induced_power_factor;
  }
  const auto bemt = dustwake::reference::bemt_hover(base.rotors[0], base.air, collective);
  MESSAGE("trimmed collective " << collective << " deg; free wake T = " << fw.thrust_N
                                << " N, P = " << fw.power_W << " W, CT = " << fw.CT
                                << ", kappa = " << fw.induced_power_factor);
  MESSAGE("BEMT at that collective: T = " << bemt.thrust_N << " N, P = " << bemt.power_W << " W");

  CHECK(fw.CT == doctest::Approx(0.0051).epsilon(0.01));
  CHECK(fw.thrust_N == doctest::Approx(bemt.thrust_N).epsilon(0.10));
  CHECK(fw.power_W == doctest::Approx(bemt.power_W).epsilon(0.10));
  CHECK(fw.induced_power_factor >= 1.0);
  CHECK(fw.induced_power_factor <= 1.3);
  CHECK(std::abs(fw.thrust_N - kWeight) < 0.01 * kWeight);
}

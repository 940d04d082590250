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

// The default case, out of ground effect, with a 6-turn wake: long enough for hover loads
// (3 turns give an induced power factor of 0.92, below momentum theory's 1: a wake that
// short misses inflow) and short enough to settle. Measured at a held collective: after the
// start-up that the trim skips (2 wake.turns revolutions), revolution means scatter by 1.5%
// with 6 turns; 10 turns stay aperiodic (revolution means 20.3 to 23.1 kN over
// revolutions 16 to 32), as free-vortex hover wakes are known to be (Bhagwat & Leishman
// 2000, J. AHS 45(3)).
dustwake::Case hover_case() {
  return dustwake::parse_case(dustwake::default_case_text(),
                              {"ground.images=false", "wake.turns=6"}, "hover test");
}

}  // namespace

TEST_CASE("Bo105 hover OGE: trim to the weight, against BEMT, induced power factor") {
  const dustwake::Case base = hover_case();
  const double collective = dustwake::trim_collectives_out_of_ground_effect(base, 16.0).at(0);

  // Hold the trimmed collective in a fresh run and average eight revolutions after the
  // start-up that the trim also skips (2 wake.turns = 12 revolutions).
  dustwake::Case held = base;
  held.rotors[0].trim_thrust_N.reset();
  held.rotors[0].collective_deg = collective;
  dustwake::Simulation sim(held);
  const long per_rev = std::lround(sim.revolution_period() / sim.dt());
  dustwake::RotorResult fw;
  constexpr int kFirst = 13, kLast = 20;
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

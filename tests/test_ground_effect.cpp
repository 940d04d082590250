// The Bo105 in ground effect (SPEC 8.1, 8.2): thrust gain against Cheeseman & Bennett at
// constant induced power (the paper's Fig. 3), and the groundwash at z/R = 1.
// One run_case() of the ground-effect sweep case serves both: its main run is the hover at
// z/R = 1 with the groundwash averaged over its last three turns. One test case, because
// CTest runs every test case in a process of its own and the sweep is the suite's longest run.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "dustwake/case.hpp"
#include "dustwake/run.hpp"

namespace {

const dustwake::RunResult& sweep_run() {
  static const dustwake::RunResult result = [] {
    const dustwake::Case c = dustwake::load_case_file(
        std::string(DUSTWAKE_SOURCE_DIR) + "/examples/ground_effect_sweep.toml",
        {"run.duration_s=1.42",  // 10 rotor turns at 424 rpm
         "wake.velocity=\"direct\"",  // the reference sum (the ratios sit inside the scatter)
         "wake.turns=8", "ground_effect.revolutions=32", "output.grid_points=31"});
    return dustwake::run_case(c);
  }();
  return result;
}

}  // namespace

static void check_ground_effect(const dustwake::GroundEffectResult& ge) {
  REQUIRE(ge.points.size() == 4);
  double previous = 1e9, previous_se = 0.0, worst = 0.0;
  for (const auto& p : ge.points) {
    const double se = p.thrust_ratio_constant_power_standard_error;
    MESSAGE("z/R = " << p.z_over_R << ": T/T_OGE constant power " << p.thrust_ratio_constant_power
                     << " +- " << se << " (interpolated: " << p.power_trim_converged
                     << "), constant collective " << p.thrust_ratio_constant_collective
                     << ", Cheeseman-Bennett " << p.cheeseman_bennett << ", difference "
                     << 100 * p.relative_difference_constant_power << "%");
    CHECK(p.power_trim_converged);  // the momentum step to P_OGE is small
    CHECK(std::abs(p.relative_difference_constant_power) < 0.10);
    if (p.z_over_R <= 1.0) CHECK(p.thrust_ratio_constant_power > 1.0);  // gain >= 6.7%
    // Above 1 and falling with height, as far as one sweep resolves it: the free wake is
    // aperiodic, so a sweep's ratio is one sample, and a ratio may fall below 1 or rise with
    // height only within two of its standard errors (batch means of its runs' revolutions).
    // The standard errors of two heights share the OGE reference's part, which cancels in
    // their difference, so adding them in quadrature is conservative. The strict statements
    // are reported. How the ratios scatter between sweeps: docs/validation.md,
    // "Ground-effect sweep".
    REQUIRE(std::isfinite(se));
    CHECK(se > 0.0);
    CHECK(p.thrust_ratio_constant_power > 1.0 - 2.0 * se);
    CHECK(p.thrust_ratio_constant_power < previous + 2.0 * std::hypot(se, previous_se));
    MESSAGE("strictly above 1: " << (p.thrust_ratio_constant_power > 1.0)
                                 << "; strictly below the height above: "
                                 << (p.thrust_ratio_constant_power < previous));
    previous = p.thrust_ratio_constant_power;
    previous_se = se;
    worst = std::max(worst, std::abs(p.relative_difference_constant_power));
  }
  MESSAGE("largest difference from Cheeseman-Bennett: " << 100 * worst << "% (goal 5%)");
  CHECK(ge.points.front().thrust_ratio_constant_power > 1.05);  // z/R = 0.75: 12.5% by Eq. 1
}

static void check_groundwash(const dustwake::GroundwashResult& g) {
  MESSAGE("averaged " << g.averaged_turns << " turns; max mean speed " << g.max_mean_speed_mps
                      << " m/s at r/R = " << g.r_of_max_over_R << "; under the hub "
                      << g.under_hub_max_mps << " m/s");
  CHECK(g.averaged_turns >= 3.0 - 1e-9);
  CHECK(g.max_mean_speed_mps > 18.0);
  CHECK(g.max_mean_speed_mps < 36.0);
  CHECK(g.r_of_max_over_R > 1.2);
  CHECK(g.r_of_max_over_R < 2.3);
  CHECK(g.under_hub_max_mps < 0.2 * g.max_mean_speed_mps);
  MESSAGE("azimuthal mean outwash: largest " << g.azimuthal_max_radial_mps << " m/s at r/R = "
                                             << g.r_of_azimuthal_max_over_R);
  // A ring mean of the radial component cannot exceed the largest speed on the grid.
  CHECK(g.azimuthal_max_radial_mps <= g.max_mean_speed_mps);
  CHECK(g.azimuthal_max_radial_mps > 0.5 * g.max_mean_speed_mps);
  for (const auto& p : g.profiles) {
    MESSAGE("r/R = " << p.r_over_R << ": largest |V_r| at z/R = " << p.z_over_R_of_max);
    if (p.r_over_R >= 1.5) CHECK(p.z_over_R_of_max < 0.25);  // outwash hugs the ground
  }
}

TEST_CASE("Bo105 in ground effect: thrust gain against Cheeseman-Bennett, groundwash at z/R = 1") {
  const dustwake::RunResult& run = sweep_run();
  REQUIRE(run.ground_effect.has_value());
  check_ground_effect(*run.ground_effect);
  check_groundwash(run.groundwash);
}

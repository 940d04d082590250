// The landing approach through the C API (issue 5, Tests): the flight of examples/c_coupling
// (the Bo105 hovering at 3R for 1 s, then straight down to 0.5R in 10 s at constant
// collective, 60 Hz frames) followed by 2 s of hover at 0.5R, without dust. The thrust's rise
// near the ground is checked against the ground-effect curve the foundation uses
// (Cheeseman & Bennett, SPEC 8.2), and the line of sight against Beer-Lambert with no dust.
//
// The curve at constant collective. Cheeseman & Bennett's image source gives, at a given
// thrust, the induced velocity in ground effect v_IGE = k v_OGE with k = 1 - (R/4z)^2; at
// constant power (T v held) that is their Eq. 1, T_IGE/T_OGE = 1/k. A simulator holds the
// collective instead, so the thrust follows blade-element theory (uniform inflow, linear
// twist, lift slope a, solidity sigma): C_T = (sigma a / 2)(theta_75 / 3 - lambda / 2), with
// the hover inflow lambda = kappa k sqrt(C_T / 2), kappa the induced-power factor. Holding
// theta_75, the gain g = C_T / C_T,OGE solves g = 1 + beta (1 - k sqrt(g)),
// beta = kappa sigma a / (4 sqrt(2 C_T,OGE)): 1.19 at z/R = 0.5 for the Bo105 where Eq. 1
// says 1.33. kappa comes from blade-element momentum theory with Prandtl's tip loss at the
// trimmed collective (tests/reference/bemt.hpp: 1.09), which raises g at 0.5R by 1%; the
// curve still leaves out how the inflow's shape changes near the ground, and the tolerances
// below say what they cover.
//
// The free wake is short (4 turns at 30 deg steps) to keep the test under a minute on one
// core. In the steady hover at 0.5R its gain is 5.5% above the curve: 80-revolution means at
// held collectives gave T(0.5R)/T_OGE = 1.265 at the trimmed 8.31 deg (T_OGE = 1.0027 x the
// weight: the trim is within its scatter) and 1.269 at 8.28 deg, against the curve's 1.200.
// The collective comes from the trim out of ground effect, where the far wake
// (wake.far_wake_turns) lowers the thrust at a given collective, while at 0.5R the free wake
// is on the ground and no far wake is built; before the far wake the hover was 1-2% from the
// curve. The test's 1.5 s of hover (11 revolutions) scatter by about 1.5% about that mean
// (20-revolution means: 1.255 to 1.283). So, as the foundation's ground-effect test does with
// Eq. 1 (issue 2: asserted within 10%, goal 5%), the hover is checked within 10% of the curve
// and the 5% goal is reported. In the descent (1.23 m/s, 0.11 of the hover induced
// velocity) the measured gains are within 2.2% of the quasi-steady curve (-0.4%, -0.7% and
// -0.5% in the bands [1, 1.5], [0.8, 1] and [0.5, 0.8] R; -1.3%, -2.2% and +0.8% with the
// earlier trim's 8.28 deg). The descent itself raises the thrust by about 7% at
// this collective (the air coming up through the disk), so gains in the descent are taken
// against the descent's own thrust high above the ground, not against the hover.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dustwake.h"
#include "dustwake/case.hpp"
#include "reference/bemt.hpp"

namespace {

constexpr double kRadius = 4.912;        // m, the Bo105 main rotor
constexpr double kWeight = 22563.0;      // N, 2300 kg x 9.81 m/s^2: the trim target
constexpr double kLiftSlope = 5.96;      // 1/rad, the case's default section lift slope
constexpr double kSolidity = 4 * 0.27 / (3.14159265358979323846 * kRadius);  // N c / (pi R)
constexpr double kFrame = 1.0 / 60.0;    // s
constexpr double kHover = 1.0, kDescent = 10.0, kHold = 2.0;  // s, the flight's three parts

// The Bo105 rotor of examples/landing_approach.toml with a 4-turn wake at 30 deg steps, trimmed
// out of ground effect to the weight at creation and then held; no [dust].
std::string approach_case() {
  return "[run]\nthreads = 1\n"
         "[[rotor]]\nblades = 4\nradius_m = 4.912\nchord_m = 0.27\nroot_cutout = 0.22\n"
         "twist_deg = -6.2\nrpm = 424.0\nhub_m = [0.0, 0.0, 14.736]\n"
         "trim_thrust_N = 22563.0\nstations = 12\n"
         "[wake]\nazimuth_step_deg = 30.0\nturns = 4.0\n"
         "[ground]\nimages = true\nbl_thickness_m = 0.2456\n";
}

// The flight plan's hub height at time t, m.
double planned_height(double t) {
  const double top = 3.0 * kRadius, bottom = 0.5 * kRadius;
  if (t <= kHover) return top;
  if (t >= kHover + kDescent) return bottom;
  return top + (bottom - top) * (t - kHover) / kDescent;
}

// Cheeseman & Bennett's induced-velocity ratio k(z) and their Eq. 1 (constant power).
double inflow_ratio(double z_over_R) { return 1.0 - 1.0 / (16.0 * z_over_R * z_over_R); }
double cheeseman_bennett(double z_over_R) { return 1.0 / inflow_ratio(z_over_R); }

// The gain at constant collective: g = 1 + beta (1 - k sqrt(g)), solved for sqrt(g).
double constant_collective_gain(double z_over_R, double ct_oge, double kappa) {
  const double beta = kappa * kSolidity * kLiftSlope / (4.0 * std::sqrt(2.0 * ct_oge));
  const double bk = beta * inflow_ratio(z_over_R);
  const double s = 0.5 * (-bk + std::sqrt(bk * bk + 4.0 * (1.0 + beta)));
  return s * s;
}

// Frames whose hub height lies in [lo, hi] R during the descent: mean thrust and mean curve.
struct Band {
  double lo, hi;
  double thrust_sum = 0.0, curve_sum = 0.0;
  int frames = 0;
  double thrust() const { return thrust_sum / frames; }
  double curve() const { return curve_sum / frames; }
};

// Destroys the handle when the test leaves early.
struct Owner {
  dw_sim* sim = nullptr;
  ~Owner() { dw_sim_destroy(sim); }
};

}  // namespace

TEST_CASE("landing approach through the C API: at constant collective the thrust rises near "
          "the ground as Cheeseman-Bennett's inflow says and without dust the transmittance is 1") {
  Owner owner;
  const std::string text = approach_case();
  {
    const dw_status s = dw_sim_create_from_string(text.c_str(), &owner.sim);
    INFO(dw_last_error(nullptr));
    REQUIRE(s == DW_OK);
  }
  dw_sim* sim = owner.sim;
  double collective = 0.0;
  REQUIRE(dw_sim_collective(sim, 0, &collective) == DW_OK);

  // C_T out of ground effect: the trim's thrust (within about 1%) over rho pi R^2 (Omega R)^2.
  const double omega_r = 424.0 * 2.0 * 3.14159265358979323846 / 60.0 * kRadius;
  const double ct_oge = kWeight / (1.225 * 3.14159265358979323846 * kRadius * kRadius *
                                   omega_r * omega_r);
  // The rotor's induced-power factor by BEMT at the trimmed collective: P_i / (T v_h).
  const dustwake::Case parsed = dustwake::parse_case(text, {}, "landing approach");
  const auto bemt = dustwake::reference::bemt_hover(parsed.rotors[0], parsed.air, collective);
  const double v_h = std::sqrt(bemt.thrust_N / (2.0 * 1.225 * 3.14159265358979323846 *
                                                kRadius * kRadius));
  const double kappa = bemt.induced_power_W / (bemt.thrust_N * v_h);
  // The descent's reference high above the ground, and the bands compared with it.
  Band high{1.5, 2.5}, bands[] = {{1.0, 1.5}, {0.8, 1.0}, {0.5, 0.8}};
  double hold_sum = 0.0, worst_transmittance = 1.0, worst_depth = 0.0;
  int hold_frames = 0;
  // Straight ahead and 30 deg down from the pilot's eye, 1.0 m forward of and below the hub.
  const double directions[6] = {1.0, 0.0, 0.0, std::sqrt(3.0) / 2.0, 0.0, -0.5};

  const long frames = std::lround((kHover + kDescent + kHold) / kFrame);
  for (long f = 0; f < frames; ++f) {
    const double t0 = double(f) * kFrame, t1 = t0 + kFrame;
    const double hub[3] = {0.0, 0.0, planned_height(t0)};
    const double velocity[3] = {0.0, 0.0, (planned_height(t1) - planned_height(t0)) / kFrame};
    double thrust = 0, torque = 0, power = 0, ct = 0;
    REQUIRE(dw_sim_set_hub_motion(sim, 0, hub, velocity) == DW_OK);
    const dw_status stepped = dw_sim_step(sim, kFrame);
    INFO(dw_last_error(sim));
    REQUIRE(stepped == DW_OK);
    REQUIRE(dw_sim_rotor_loads(sim, 0, &thrust, &torque, &power, &ct) == DW_OK);

    const double eye[3] = {1.0, 0.0, planned_height(t1) - 1.0};
    double depth[2] = {-1.0, -1.0}, transmittance[2] = {-1.0, -1.0};
    REQUIRE(dw_sim_line_of_sight(sim, eye, 2, directions, 100.0, depth, transmittance) == DW_OK);
    for (int k = 0; k < 2; ++k) {
      worst_transmittance = std::min(worst_transmittance, transmittance[k]);
      worst_depth = std::max(worst_depth, std::abs(depth[k]));
    }

    const double z_over_R = 0.5 * (planned_height(t0) + planned_height(t1)) / kRadius;
    if (t0 >= kHover - 1e-9 && t1 <= kHover + kDescent + 1e-9) {
      for (Band* b : {&high, &bands[0], &bands[1], &bands[2]})
        if (z_over_R >= b->lo && z_over_R <= b->hi) {
          b->thrust_sum += thrust;
          b->curve_sum += constant_collective_gain(z_over_R, ct_oge, kappa);
          ++b->frames;
        }
    }
    // The hold's last 1.5 s: the first half second lets the wake below settle.
    if (t0 >= kHover + kDescent + 0.5 - 1e-9) {
      hold_sum += thrust;
      ++hold_frames;
    }
  }
  REQUIRE(dw_sim_destroy(sim) == DW_OK);
  owner.sim = nullptr;

  // No [dust]: nothing extinguishes, so tau = 0 and T = exp(0) = 1 exactly (SPEC 6a).
  CHECK(worst_transmittance == 1.0);
  CHECK(worst_depth == 0.0);

  // The hover at 0.5R against the trimmed thrust out of ground effect at this collective.
  const double hold_gain = hold_sum / hold_frames / kWeight;
  const double hold_curve = constant_collective_gain(0.5, ct_oge, kappa);
  MESSAGE("collective " << collective << " deg, C_T,OGE " << ct_oge << ", kappa (BEMT) "
                        << kappa << "; hover at z/R = 0.5: "
                        << "T/T_OGE " << hold_gain << ", constant-collective curve "
                        << hold_curve << " (Eq. 1 at constant power: "
                        << cheeseman_bennett(0.5) << "), difference "
                        << 100 * (hold_gain / hold_curve - 1) << "%");
  // 10% asserted, 5% the goal (see the top: the long-run mean is 5.5% above the curve); the
  // difference is in the message above.
  CHECK(std::abs(hold_gain / hold_curve - 1.0) < 0.10);

  // The descent: each band's thrust over the high band's, against the curve's ratio.
  for (const Band& b : bands) {
    REQUIRE(b.frames > 0);
    const double gain = b.thrust() / high.thrust(), curve = b.curve() / high.curve();
    MESSAGE("descending, z/R in [" << b.lo << ", " << b.hi << "] over [1.5, 2.5]: gain " << gain
                                   << ", curve " << curve << ", difference "
                                   << 100 * (gain / curve - 1) << "%");
  }
  const Band& low = bands[2];
  const double low_gain = low.thrust() / high.thrust(), low_curve = low.curve() / high.curve();
  // The thrust rises as the hub nears the ground: below 0.8R by more than the wake's scatter
  // (about 2%), and by the curve's rise within 6% (the scatter, the curve's simplifications
  // and the descending wake's departure from the hover curve). Above 0.8R that departure is
  // as large as the curve's rise, so those bands are reported, not checked.
  CHECK(low_gain > 1.04);
  CHECK(std::abs(low_gain / low_curve - 1.0) < 0.06);
}

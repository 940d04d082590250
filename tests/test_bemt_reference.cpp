// Tests of the hover BEMT reference (tests/reference/bemt.hpp) itself, before it is used to
// check the free-vortex-wake rotor: closed form, Bo105 trim, tip loss, root-find round trip.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "reference/bemt.hpp"

namespace {

using dustwake::AirSettings;
using dustwake::RotorSpec;
using dustwake::reference::bemt_collective_for_thrust;
using dustwake::reference::bemt_hover;
using dustwake::reference::BemtResult;

constexpr double kPi = 3.14159265358979323846;

double rel_diff(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

// Uniform-blade rotor for the closed form: no twist, no root cutout, no drag.
RotorSpec plain_rotor() {
  RotorSpec r;
  r.blades = 4;
  r.radius_m = 5.0;
  r.chord_m = 0.3;
  r.root_cutout = 0.0;
  r.twist_deg = 0.0;
  r.rpm = 400.0;
  r.airfoil.cd0 = 0.0;
  r.airfoil.cd1 = 0.0;
  r.airfoil.cd2 = 0.0;
  r.airfoil.cl_max = 3.0;  // keep cl unclipped
  return r;
}

// Closed forms for constant effective pitch x = theta - alpha0, F = 1, no cutout. With
// lambda = k (sqrt(1 + b r) - 1), k = sigma a/16, b = 32 x/(sigma a), substitute s = sqrt(1 + b r),
// u = s - 1, U = sqrt(1 + b) - 1 (Leishman 2nd ed. sec. 3.3, momentum form dCT = 4 lambda^2 r dr):
//   CT   = int 4 lambda^2 r dr = (8 k^2/b^2) (U^6/6 + 3U^5/5 + U^4/2)
//   CP_i = int 4 lambda^3 r dr = (8 k^3/b^2) (U^7/7 + U^6/2 + 2U^5/5)
struct ClosedForm {
  double CT, CPi;
};
ClosedForm closed_form(double sigma, double a, double x) {
  const double k = sigma * a / 16.0, b = 32.0 * x / (sigma * a);
  const double U = std::sqrt(1.0 + b) - 1.0;
  const double c = 8.0 * k * k / (b * b);
  return {c * (std::pow(U, 6) / 6.0 + 0.6 * std::pow(U, 5) + 0.5 * std::pow(U, 4)),
          c * k * (std::pow(U, 7) / 7.0 + 0.5 * std::pow(U, 6) + 0.4 * std::pow(U, 5))};
}

// Independent composite-Simpson quadrature of the full-angle blade-element thrust and induced
// torque with the closed-form F = 1 inflow, on n (even) intervals of [0, 1].
ClosedForm simpson_full_angle(double sigma, double a, double x, int n) {
  const auto lam = [&](double r) {
    return sigma * a / 16.0 * (std::sqrt(1.0 + 32.0 * x * r / (sigma * a)) - 1.0);
  };
  const auto dct = [&](double r, bool torque) {
    if (r == 0.0) return 0.0;
    const double l = lam(r), phi = std::atan(l / r), cl = a * (x - phi);
    const double base = 0.5 * sigma * (r * r + l * l) * cl;
    return torque ? base * std::sin(phi) * r : base * std::cos(phi);
  };
  double ct = 0.0, cq = 0.0;
  const double h = 1.0 / n;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    ct += w * dct(i * h, false);
    cq += w * dct(i * h, true);
  }
  return {ct * h / 3.0, cq * h / 3.0};
}

double omega(const RotorSpec& r) { return r.rpm * 2.0 * kPi / 60.0; }
double disk_area(const RotorSpec& r) { return kPi * r.radius_m * r.radius_m; }
double ideal_power(const RotorSpec& r, const AirSettings& air, double T) {
  return T * std::sqrt(T / (2.0 * air.density_kg_m3 * disk_area(r)));  // T v_h
}

}  // namespace

TEST_CASE("bemt reference: closed form for untwisted, drag-free rotor without tip loss") {
  const RotorSpec rotor = plain_rotor();
  const AirSettings air;
  const double sigma = rotor.blades * rotor.chord_m / (kPi * rotor.radius_m);
  const double a = rotor.airfoil.lift_slope_per_rad;
  double previous_dev = 0.0;
  for (double coll : {2.0, 6.0, 10.0}) {
    CAPTURE(coll);
    const double x = (coll - rotor.airfoil.zero_lift_deg) * kPi / 180.0;
    const BemtResult res = bemt_hover(rotor, air, coll, 400, false);
    const ClosedForm cf = closed_form(sigma, a, x);
    const ClosedForm quad = simpson_full_angle(sigma, a, x, 200000);

    // Same physics, independent quadrature: only the 400-station midpoint error remains.
    CHECK(rel_diff(res.CT, quad.CT) < 1e-5);
    CHECK(rel_diff(res.CP, quad.CPi) < 1e-5);
    // Full-angle forces exceed the small-angle closed form by O(phi^2) only.
    CHECK(res.CT >= cf.CT);
    CHECK(rel_diff(res.CT, cf.CT) < 0.01);
    CHECK(rel_diff(res.CP, cf.CPi) < 0.02);
    const double dev = rel_diff(res.CT, cf.CT);
    CHECK(dev > previous_dev);  // grows with inflow angle
    previous_dev = dev;

    // No drag: all power is induced, and kappa = P_i / (T v_h) >= 1 (momentum theory bound).
    CHECK(res.profile_power_W == doctest::Approx(0.0).epsilon(1e-12));
    CHECK(res.induced_power_W == doctest::Approx(res.power_W).epsilon(1e-12));
    const double kappa = res.induced_power_W / ideal_power(rotor, air, res.thrust_N);
    CHECK(kappa >= 1.0);
    CHECK(kappa < 1.3);
  }
}

TEST_CASE("bemt reference: Bo105 hover trim") {
  RotorSpec rotor;
  rotor.blades = 4;
  rotor.radius_m = 4.912;
  rotor.chord_m = 0.27;
  rotor.twist_deg = -6.2;
  rotor.root_cutout = 0.22;
  rotor.rpm = 424.0;
  rotor.collective_ref = 0.75;
  rotor.airfoil = dustwake::AirfoilPolar{};
  AirSettings air;
  air.density_kg_m3 = 1.225;
  const double weight = 22563.0;

  const double coll = bemt_collective_for_thrust(rotor, air, weight);
  const BemtResult res = bemt_hover(rotor, air, coll);
  const double p_ideal = ideal_power(rotor, air, res.thrust_N);
  const double fm = p_ideal / res.power_W;
  const double kappa = res.induced_power_W / p_ideal;
  MESSAGE("Bo105 BEMT hover: collective " << coll << " deg (paper 8.08), T " << res.thrust_N
          << " N, CT " << res.CT << ", CP " << res.CP << ", P " << res.power_W / 1e3
          << " kW (induced " << res.induced_power_W / 1e3 << ", profile "
          << res.profile_power_W / 1e3 << "), Q " << res.torque_Nm << " N m, FM " << fm
          << ", kappa " << kappa);

  CHECK(coll > 6.0);
  CHECK(coll < 11.0);
  CHECK(res.thrust_N == doctest::Approx(weight).epsilon(1e-8));
  CHECK(rel_diff(res.CT, 0.0051) < 0.01);
  CHECK(fm > 0.6);
  CHECK(fm < 0.85);
  CHECK(kappa > 1.0);
  // Bookkeeping: P = P_i + P_0 = Omega Q.
  CHECK(res.power_W == doctest::Approx(res.induced_power_W + res.profile_power_W));
  CHECK(res.power_W == doctest::Approx(omega(rotor) * res.torque_Nm));
  // The 400-station default is converged.
  const BemtResult fine = bemt_hover(rotor, air, coll, 6400);
  CHECK(rel_diff(res.thrust_N, fine.thrust_N) < 1e-3);
  CHECK(rel_diff(res.power_W, fine.power_W) < 1e-3);
}

TEST_CASE("bemt reference: Prandtl tip loss reduces thrust at fixed collective") {
  const RotorSpec rotor;  // Bo105 defaults
  const AirSettings air;
  for (double coll : {4.0, 8.0, 12.0}) {
    CAPTURE(coll);
    const BemtResult with = bemt_hover(rotor, air, coll, 400, true);
    const BemtResult without = bemt_hover(rotor, air, coll, 400, false);
    CHECK(with.thrust_N > 0.0);
    CHECK(with.thrust_N < without.thrust_N);
    CHECK(with.thrust_N > 0.85 * without.thrust_N);  // a few percent, not a collapse
  }
}

TEST_CASE("bemt reference: collective_for_thrust round-trips") {
  const RotorSpec rotor;
  const AirSettings air;
  for (bool tip : {true, false}) {
    for (double coll : {-2.0, 3.0, 8.0, 12.5}) {
      CAPTURE(tip);
      CAPTURE(coll);
      const double T = bemt_hover(rotor, air, coll, 400, tip).thrust_N;
      CHECK(bemt_collective_for_thrust(rotor, air, T, tip) == doctest::Approx(coll).epsilon(1e-8));
    }
  }
  CHECK_THROWS_AS(bemt_collective_for_thrust(rotor, air, 1e7), std::runtime_error);
  CHECK_THROWS_AS(bemt_hover(rotor, air, 8.0, 0), std::invalid_argument);
}

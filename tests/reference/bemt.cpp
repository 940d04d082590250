// Hover BEMT reference (see bemt.hpp). Equation numbers: Leishman, Principles of Helicopter
// Aerodynamics, 2nd ed. (2006). Non-dimensional throughout: r = y/R, lambda = v/(Omega R).
#include "reference/bemt.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dustwake::reference {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

struct Inflow {
  double lambda;  // local inflow ratio
  double F;       // Prandtl tip-loss factor
};

// lambda(r; F) from eq. 3.131 without climb,
//   lambda = (sigma a/(16F)) [sqrt(1 + 32F x r/(sigma a)) - 1],  x = theta - alpha0,
// in the cancellation-free form 2 x r / (1 + sqrt(1 + 32F|x| r/(sigma a))) (finite as F -> 0).
// For x < 0 (reverse thrust) the momentum balance 4F|lambda|lambda r = dCT is used, i.e. the
// same magnitude with the sign of x.
double inflow_given_F(double x, double r, double F, double sigma_a) {
  return 2.0 * x * r / (1.0 + std::sqrt(1.0 + 32.0 * F * std::fabs(x) * r / sigma_a));
}

// Prandtl tip loss (sec. 3.4): F = (2/pi) acos(exp(-f)), f = (Nb/2)(1 - r)/(r phi),
// phi = lambda / r, so r phi = lambda.
double tip_loss(int blades, double r, double lambda) {
  const double rphi = std::fabs(lambda);
  if (rphi <= 0.0) return 1.0;
  const double f = 0.5 * blades * (1.0 - r) / rphi;
  return (2.0 / kPi) * std::acos(std::exp(-f));
}

// Solves F = F(lambda(F)) at one station (eqs. 3.126-3.131) by fixed-point iteration from
// F = 1; bisection on F - F(lambda(F)) over (0, 1] if that has not converged (it always
// brackets: the residual is < 0 as F -> 0 and >= 0 at F = 1).
Inflow solve_station(double x, double r, double sigma_a, int blades, bool tip_loss_on) {
  if (!tip_loss_on) return {inflow_given_F(x, r, 1.0, sigma_a), 1.0};
  const auto map = [&](double F) { return tip_loss(blades, r, inflow_given_F(x, r, F, sigma_a)); };
  double F = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double next = map(F);
    if (std::fabs(next - F) <= 1e-14) return {inflow_given_F(x, r, next, sigma_a), next};
    F = next;
  }
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid - map(mid) < 0.0 ? lo : hi) = mid;
  }
  F = 0.5 * (lo + hi);
  return {inflow_given_F(x, r, F, sigma_a), F};
}

}  // namespace

BemtResult bemt_hover(const RotorSpec& rotor, const AirSettings& air, double collective_deg,
                      int stations, bool prandtl_tip_loss) {
  if (stations < 1) throw std::invalid_argument("bemt_hover: stations must be >= 1");
  if (rotor.blades < 1 || !(rotor.radius_m > 0.0) || !(rotor.chord_m > 0.0) ||
      !(rotor.rpm > 0.0) || !(rotor.root_cutout >= 0.0 && rotor.root_cutout < 1.0) ||
      !(air.density_kg_m3 > 0.0))
    throw std::invalid_argument("bemt_hover: degenerate rotor or air");

  const AirfoilPolar& p = rotor.airfoil;
  const double R = rotor.radius_m;
  const double sigma = rotor.blades * rotor.chord_m / (kPi * R);  // rotor solidity
  const double sigma_a = sigma * p.lift_slope_per_rad;
  const double alpha0 = p.zero_lift_deg * kDegToRad;
  const double theta0 = collective_deg * kDegToRad;
  const double twist = rotor.twist_deg * kDegToRad;  // per unit r

  // Midpoint rule over [r0, 1]: dCT = (sigma/2) u^2 (cl cos phi - cd sin phi) dr and
  // dCQ = (sigma/2) u^2 (cl sin phi + cd cos phi) r dr with u^2 = r^2 + lambda^2 (sec. 3.3,
  // before the small-angle step; the constants follow from dividing dT = Nb (rho/2) U^2 c ... dy
  // by rho pi R^2 (Omega R)^2).
  const double r0 = rotor.root_cutout;
  const double dr = (1.0 - r0) / stations;
  double CT = 0.0, CQi = 0.0, CQ0 = 0.0;
  for (int i = 0; i < stations; ++i) {
    const double r = r0 + (i + 0.5) * dr;
    const double theta = theta0 + twist * (r - rotor.collective_ref);
    const Inflow in = solve_station(theta - alpha0, r, sigma_a, rotor.blades, prandtl_tip_loss);
    const double phi = std::atan2(in.lambda, r);
    const double alpha = theta - phi;
    const double cl = std::clamp(p.lift_slope_per_rad * (alpha - alpha0), p.cl_min, p.cl_max);
    const double cd = p.cd0 + p.cd1 * alpha + p.cd2 * alpha * alpha;
    const double q = 0.5 * sigma * (r * r + in.lambda * in.lambda) * dr;
    const double c = std::cos(phi), s = std::sin(phi);
    CT += q * (cl * c - cd * s);
    CQi += q * cl * s * r;
    CQ0 += q * cd * c * r;
  }

  const double omega = rotor.rpm * 2.0 * kPi / 60.0;
  const double tip_speed = omega * R;
  const double area = kPi * R * R;
  const double rho = air.density_kg_m3;
  const double t_ref = rho * area * tip_speed * tip_speed;  // thrust unit
  const double p_ref = t_ref * tip_speed;                   // power unit (CP = CQ)

  BemtResult out;
  out.CT = CT;
  out.CP = CQi + CQ0;
  out.thrust_N = CT * t_ref;
  out.induced_power_W = CQi * p_ref;
  out.profile_power_W = CQ0 * p_ref;
  out.power_W = out.CP * p_ref;
  out.torque_Nm = out.CP * t_ref * R;
  return out;
}

double bemt_collective_for_thrust(const RotorSpec& rotor, const AirSettings& air,
                                  double thrust_N, bool prandtl_tip_loss) {
  const auto residual = [&](double deg) {
    return bemt_hover(rotor, air, deg, 400, prandtl_tip_loss).thrust_N - thrust_N;
  };
  constexpr double kLow = -20.0, kHigh = 40.0, kStep = 0.5;
  double lo = kLow, f_lo = residual(lo);
  if (f_lo == 0.0) return lo;
  for (double hi = kLow + kStep; hi <= kHigh + 1e-9; hi += kStep) {
    const double f_hi = residual(hi);
    if (f_hi == 0.0) return hi;
    if ((f_lo < 0.0) != (f_hi < 0.0)) {
      while (hi - lo > 1e-10) {
        const double mid = 0.5 * (lo + hi);
        const double f_mid = residual(mid);
        if (f_mid == 0.0) return mid;
        if ((f_mid < 0.0) == (f_lo < 0.0)) {
          lo = mid;
          f_lo = f_mid;
        } else {
          hi = mid;
        }
      }
      return 0.5 * (lo + hi);
    }
    lo = hi;
    f_lo = f_hi;
  }
  throw std::runtime_error("bemt_collective_for_thrust: thrust " + std::to_string(thrust_N) +
                           " N is not reached for collective in [-20, 40] deg");
}

}  // namespace dustwake::reference

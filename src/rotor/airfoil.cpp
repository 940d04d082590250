#include "rotor/airfoil.hpp"

#include <algorithm>

namespace dustwake::rotor {

SectionCoefficients section_coefficients(const AirfoilPolar& p, double alpha) {
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  const double cl = std::clamp(p.lift_slope_per_rad * (alpha - p.zero_lift_deg * kDegToRad),
                               p.cl_min, p.cl_max);
  const double cd = p.cd0 + p.cd1 * alpha + p.cd2 * alpha * alpha;
  return {cl, cd};
}

}  // namespace dustwake::rotor

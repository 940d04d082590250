// dustwake::reference: hover blade-element momentum theory (BEMT), an independent check on the
// free-vortex-wake rotor model. Test-suite code only; it shares nothing with src/rotor/.
//
// Model (Leishman, Principles of Helicopter Aerodynamics, 2nd ed., sec. 3.3-3.4): axial hover,
// no climb, out of ground effect, annuli independent. Per station the inflow ratio comes from
// the combined blade-element/momentum equation with Prandtl tip loss (eqs. 3.126-3.131), solved
// by fixed-point iteration on F. Loads then use the full-angle blade-element forces
// (phi = atan(lambda / r), U^2 = (Omega r)^2 + (lambda Omega R)^2, cl and cd resolved through
// phi). Because the inflow equation is the small-angle one, the blade-element thrust and the
// annulus momentum thrust 4 F lambda^2 r dr agree only to O(phi^2) (well under 1% for a
// helicopter rotor); the exact identity dCP_i = lambda dCT holds by construction.
#pragma once

#include "dustwake/case.hpp"

namespace dustwake::reference {

struct BemtResult {
  double thrust_N = 0.0;
  double power_W = 0.0;          ///< induced_power_W + profile_power_W = Omega * torque_Nm
  double induced_power_W = 0.0;  ///< from the cl sin(phi) part of the torque
  double profile_power_W = 0.0;  ///< from the cd cos(phi) part of the torque
  double CT = 0.0;               ///< T / (rho pi R^2 (Omega R)^2)
  double CP = 0.0;               ///< P / (rho pi R^2 (Omega R)^3)
  double torque_Nm = 0.0;
};

/// Hover BEMT at collective theta_0 (deg, applied at r/R = rotor.collective_ref). Uses the
/// rotor's geometry, rpm and airfoil and air.density_kg_m3; ignores rotor.collective_deg,
/// trim_thrust_N, stations and hub motion. `stations` midpoint-rule annuli span
/// [root_cutout R, R]. Throws std::invalid_argument for stations < 1 or a degenerate rotor.
BemtResult bemt_hover(const RotorSpec& rotor, const AirSettings& air, double collective_deg,
                      int stations = 400, bool prandtl_tip_loss = true);

/// Collective (deg) at which bemt_hover() (400 stations) gives thrust_N: the lowest root on a
/// 0.5 deg scan of [-20, 40] deg (the pre-stall branch), refined by bisection to 1e-10 deg.
/// Throws std::runtime_error if the thrust is not bracketed in that range.
double bemt_collective_for_thrust(const RotorSpec& rotor, const AirSettings& air,
                                  double thrust_N, bool prandtl_tip_loss = true);

}  // namespace dustwake::reference

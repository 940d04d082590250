// Lifting-line sections and rotor loads.
//
// Each panel of each blade is a 2-D section in the local relative wind. With the air
// velocity at the panel's collocation point (wind plus everything the wake and the other
// blades induce), the section's inflow angle, angle of attack, lift and drag follow from the
// polar, and its bound circulation from Kutta-Joukowski, Gamma = L'/(rho W) = W c cl / 2.
// Loads integrate the section forces along the span (blade-element sums).
#pragma once

#include <vector>

#include "rotor/rotor_geometry.hpp"

namespace dustwake::rotor {

struct Section {
  double gamma = 0.0;  ///< bound circulation, m^2/s, positive when the lift is along +z
  double phi = 0.0;    ///< inflow angle atan(U_P/U_T), rad
  double alpha = 0.0;  ///< angle of attack, rad
  double speed = 0.0;  ///< relative speed in the blade-normal plane, sqrt(U_T^2 + U_P^2), m/s
  double cl = 0.0, cd = 0.0;
  template <class Archive>
  void transfer_state(Archive& a) {
    a(gamma, phi, alpha, speed, cl, cd);
  }
};

/// The blade pitch controls, rad: theta = theta_0 + theta_1c cos psi + theta_1s sin psi (+ the
/// twist), psi = RotorGeometry::azimuth_from_tail(). The blades are rigid: no flapping.
struct PitchControls {
  double collective_rad = 0.0;  ///< theta_0 at r/R = rotor.collective_ref
  double cyclic_1c_rad = 0.0;   ///< theta_1c: largest over the tail (psi = 0)
  double cyclic_1s_rad = 0.0;   ///< theta_1s: largest on the advancing side (psi = 90 deg)
  /// The pitch at radius r (m) of blade `blade` at time t.
  double pitch(const RotorGeometry& g, int blade, double r, double t) const;
  template <class Archive>
  void transfer_state(Archive& a) {
    a(collective_rad, cyclic_1c_rad, cyclic_1s_rad);
  }
};

/// The section of panel `panel` of blade `blade` at time t in air moving at `air_velocity`
/// (m/s, inertial frame), with the blade pitch `controls`.
Section solve_section(const RotorGeometry& g, int blade, int panel, double t,
                      const Vec3& air_velocity, const PitchControls& controls);

struct RotorLoads {
  double thrust_N = 0.0;         ///< along the shaft axis (+z for a level hub)
  double torque_Nm = 0.0;        ///< aerodynamic torque resisting the rotation
  double power_W = 0.0;          ///< Omega Q
  double induced_power_W = 0.0;  ///< from the lift tilted by the inflow, Omega sum(dL sin phi r)
  double profile_power_W = 0.0;  ///< from the section drag, Omega sum(dD cos phi r)
  double CT = 0.0;               ///< T / (rho pi R^2 (Omega R)^2)
  double CP = 0.0;               ///< P / (rho pi R^2 (Omega R)^3)
  double collective_deg = 0.0;
  /// The resultant of the section forces on the blades, N, and its moment about the hub, N m,
  /// in the case frame (world) and in the hub frame (x, y in the disk, z the shaft axis): the
  /// H and Y forces, the thrust, the roll and pitch moments and minus the torque in the sense
  /// of rotation (M_z = -Q for "ccw", +Q for "cw").
  Vec3 force_N = Vec3::Zero(), moment_Nm = Vec3::Zero();
  Vec3 hub_force_N = Vec3::Zero(), hub_moment_Nm = Vec3::Zero();
  template <class Archive>
  void transfer_state(Archive& a) {
    a(thrust_N, torque_Nm, power_W, induced_power_W, profile_power_W, CT, CP, collective_deg,
      force_N, moment_Nm, hub_force_N, hub_moment_Nm);
  }
};

/// Loads from the sections [blade][panel] solved at time t; rho is the air density, kg/m^3.
RotorLoads rotor_loads(const RotorGeometry& g, const std::vector<std::vector<Section>>& sections,
                       double rho, double collective_rad, double t);

/// dT/dtheta_0, N/rad, of blade-element theory with momentum inflow feedback at thrust_N
/// (sim/trim_controller.hpp gives the source); rho the air density, kg/m^3.
double blade_element_thrust_slope(const RotorGeometry& g, double thrust_N, double rho);

/// Ideal hover induced velocity v_h = sqrt(T / (2 rho A)), m/s (momentum theory).
double hover_induced_velocity(double thrust_N, double rho, double radius_m);

}  // namespace dustwake::rotor

#include "rotor/lifting_line.hpp"

#include <algorithm>
#include <cmath>

#include "rotor/airfoil.hpp"

namespace dustwake::rotor {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

double PitchControls::pitch(const RotorGeometry& g, int blade, double r, double t) const {
  const double theta = g.pitch(collective_rad, r);
  if (cyclic_1c_rad == 0.0 && cyclic_1s_rad == 0.0) return theta;
  const double psi = g.azimuth_from_tail(blade, t);
  return theta + cyclic_1c_rad * std::cos(psi) + cyclic_1s_rad * std::sin(psi);
}

Section solve_section(const RotorGeometry& g, int blade, int panel, double t,
                      const Vec3& air_velocity, const PitchControls& controls) {
  const double r = g.panel_r()[panel];
  // Air velocity relative to the moving blade section.
  const Vec3 w = air_velocity - g.point_velocity(blade, r, t);
  const double ut = -w.dot(g.motion_direction(blade, t));  // tangential, into the leading edge
  const double up = -w.dot(g.shaft_axis(t));              // down through the disk
  Section s;
  s.phi = std::atan2(up, ut);
  s.alpha = controls.pitch(g, blade, r, t) - s.phi;
  s.speed = std::hypot(ut, up);
  const SectionCoefficients c = section_coefficients(g.spec().airfoil, s.alpha);
  s.cl = c.cl;
  s.cd = c.cd;
  s.gamma = 0.5 * s.speed * g.spec().chord_m * s.cl;  // Kutta-Joukowski
  return s;
}

RotorLoads rotor_loads(const RotorGeometry& g, const std::vector<std::vector<Section>>& sections,
                       double rho, double collective_rad, double t) {
  RotorLoads l;
  const double chord = g.spec().chord_m, omega = std::abs(g.omega());
  const Vec3 hub = g.hub(t), shaft = g.shaft_axis(t);
  for (int b = 0; b < static_cast<int>(sections.size()); ++b) {
    const Vec3 motion = g.motion_direction(b, t);
    for (int j = 0; j < g.panels(); ++j) {
      const Section& s = sections[b][j];
      const double q = 0.5 * rho * s.speed * s.speed * chord * g.panel_dr()[j];
      const double lift = q * s.cl, drag = q * s.cd, r = g.panel_r()[j];
      // Blade-element forces in the blade-normal plane: along the shaft, and against the motion.
      const double normal = lift * std::cos(s.phi) - drag * std::sin(s.phi);
      const double in_plane = lift * std::sin(s.phi) + drag * std::cos(s.phi);
      l.thrust_N += normal;
      l.torque_Nm += in_plane * r;
      l.induced_power_W += omega * lift * std::sin(s.phi) * r;
      l.profile_power_W += omega * drag * std::cos(s.phi) * r;
      const Vec3 f = normal * shaft - in_plane * motion;
      l.force_N += f;
      l.moment_Nm += (g.point(b, r, t) - hub).cross(f);
    }
  }
  const Eigen::Matrix3d to_hub = g.attitude(t).transpose();
  l.hub_force_N = to_hub * l.force_N;
  l.hub_moment_Nm = to_hub * l.moment_Nm;
  l.power_W = omega * l.torque_Nm;
  const double radius = g.spec().radius_m, tip_speed = omega * radius;
  const double area = kPi * radius * radius;
  l.CT = l.thrust_N / (rho * area * tip_speed * tip_speed);
  l.CP = l.power_W / (rho * area * tip_speed * tip_speed * tip_speed);
  l.collective_deg = collective_rad * 180.0 / kPi;
  return l;
}

double blade_element_thrust_slope(const RotorGeometry& g, double thrust_N, double rho) {
  const RotorSpec& s = g.spec();
  const double area = kPi * s.radius_m * s.radius_m, tip = std::abs(g.omega()) * s.radius_m;
  const double sigma = s.blades * s.chord_m / (kPi * s.radius_m);
  const double a = s.airfoil.lift_slope_per_rad;
  const double ct = std::max(std::abs(thrust_N) / (rho * area * tip * tip), 1e-5);
  const double lambda = std::sqrt(ct / 2.0);
  return rho * area * tip * tip * (sigma * a / 6.0) / (1.0 + sigma * a / (16.0 * lambda));
}

double hover_induced_velocity(double thrust_N, double rho, double radius_m) {
  return std::sqrt(std::abs(thrust_N) / (2.0 * rho * kPi * radius_m * radius_m));
}

}  // namespace dustwake::rotor

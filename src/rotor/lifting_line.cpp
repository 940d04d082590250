#include "rotor/lifting_line.hpp"

#include <cmath>

#include "rotor/airfoil.hpp"

namespace dustwake::rotor {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

Section solve_section(const RotorGeometry& g, int blade, int panel, double t,
                      const Vec3& air_velocity, double collective_rad) {
  const double r = g.panel_r()[panel];
  // Air velocity relative to the moving blade section.
  const Vec3 w = air_velocity - g.point_velocity(blade, r, t);
  const double ut = -w.dot(g.motion_direction(blade, t));  // tangential, into the leading edge
  const double up = -w.dot(g.shaft_axis(t));              // down through the disk
  Section s;
  s.phi = std::atan2(up, ut);
  s.alpha = g.pitch(collective_rad, r) - s.phi;
  s.speed = std::hypot(ut, up);
  const SectionCoefficients c = section_coefficients(g.spec().airfoil, s.alpha);
  s.cl = c.cl;
  s.cd = c.cd;
  s.gamma = 0.5 * s.speed * g.spec().chord_m * s.cl;  // Kutta-Joukowski
  return s;
}

RotorLoads rotor_loads(const RotorGeometry& g, const std::vector<std::vector<Section>>& sections,
                       double rho, double collective_rad) {
  RotorLoads l;
  const double chord = g.spec().chord_m, omega = std::abs(g.omega());
  for (const auto& blade : sections) {
    for (int j = 0; j < g.panels(); ++j) {
      const Section& s = blade[j];
      const double q = 0.5 * rho * s.speed * s.speed * chord * g.panel_dr()[j];
      const double lift = q * s.cl, drag = q * s.cd, r = g.panel_r()[j];
      l.thrust_N += lift * std::cos(s.phi) - drag * std::sin(s.phi);
      l.torque_Nm += (lift * std::sin(s.phi) + drag * std::cos(s.phi)) * r;
      l.induced_power_W += omega * lift * std::sin(s.phi) * r;
      l.profile_power_W += omega * drag * std::cos(s.phi) * r;
    }
  }
  l.power_W = omega * l.torque_Nm;
  const double radius = g.spec().radius_m, tip_speed = omega * radius;
  const double area = kPi * radius * radius;
  l.CT = l.thrust_N / (rho * area * tip_speed * tip_speed);
  l.CP = l.power_W / (rho * area * tip_speed * tip_speed * tip_speed);
  l.collective_deg = collective_rad * 180.0 / kPi;
  return l;
}

double hover_induced_velocity(double thrust_N, double rho, double radius_m) {
  return std::sqrt(std::abs(thrust_N) / (2.0 * rho * kPi * radius_m * radius_m));
}

}  // namespace dustwake::rotor

#include "rotor/rotor_geometry.hpp"

#include <cmath>

namespace dustwake::rotor {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

RotorGeometry::RotorGeometry(const RotorSpec& spec)
    : spec_(spec),
      omega_((spec.rotation == Rotation::ccw ? 1.0 : -1.0) * spec.rpm * 2.0 * kPi / 60.0),
      psi_ref_(spec.azimuth0_deg * kPi / 180.0),
      hub_ref_(spec.hub_m[0], spec.hub_m[1], spec.hub_m[2]),
      hub_velocity_(spec.hub_velocity_mps[0], spec.hub_velocity_mps[1], spec.hub_velocity_mps[2]) {
  const int n = spec.stations;
  const double r0 = spec.root_cutout * spec.radius_m, span = spec.radius_m - r0;
  for (int j = 0; j <= n; ++j) node_r_.push_back(r0 + span * std::sin(0.5 * kPi * j / n));
  for (int j = 0; j < n; ++j) {
    panel_r_.push_back(0.5 * (node_r_[j] + node_r_[j + 1]));
    panel_dr_.push_back(node_r_[j + 1] - node_r_[j]);
  }
}

// With no change made, t - t_psi_ and t - t_hub_ are t exactly, so a run without changes gives
// the same numbers, bit for bit, as the fixed kinematics of the case.
double RotorGeometry::azimuth(int blade, double t) const {
  return psi_ref_ + omega_ * (t - t_psi_) + circulation_sign() * 2.0 * kPi * blade / spec_.blades;
}

Vec3 RotorGeometry::hub(double t) const { return hub_ref_ + (t - t_hub_) * hub_velocity_; }

void RotorGeometry::set_hub_motion(double t_ref, const Vec3& position, const Vec3& velocity) {
  t_hub_ = t_ref;
  hub_ref_ = position;
  hub_velocity_ = velocity;
}

void RotorGeometry::set_rpm(double t, double rpm) {
  psi_ref_ = psi_ref_ + omega_ * (t - t_psi_);
  t_psi_ = t;
  omega_ = circulation_sign() * rpm * 2.0 * kPi / 60.0;
  spec_.rpm = rpm;
}

void RotorGeometry::set_attitude(double t_ref, const Eigen::Matrix3d& attitude, const Vec3& rate) {
  t_attitude_ = t_ref;
  attitude_ref_ = attitude;
  attitude_rate_ = rate;
  level_ = is_level();
}

// A constant angular velocity turns the frame about a fixed axis: R(t) = exp([w] dt) R_ref.
Eigen::Matrix3d RotorGeometry::attitude(double t) const {
  const double angle = attitude_rate_.norm() * (t - t_attitude_);
  if (angle == 0.0) return attitude_ref_;
  return Eigen::AngleAxisd(angle, attitude_rate_.normalized()).toRotationMatrix() * attitude_ref_;
}

Vec3 RotorGeometry::point(int blade, double r, double t) const {
  const double psi = azimuth(blade, t);
  const Vec3 arm(r * std::cos(psi), r * std::sin(psi), 0.0);
  return hub(t) + (level_ ? arm : Vec3(attitude(t) * arm));
}

Vec3 RotorGeometry::motion_direction(int blade, double t) const {
  const double psi = azimuth(blade, t);
  const Vec3 along = circulation_sign() * Vec3(-std::sin(psi), std::cos(psi), 0.0);
  return level_ ? along : Vec3(attitude(t) * along);
}

// Hub velocity + Omega x r about the shaft + the hub frame's own turning, w x r.
Vec3 RotorGeometry::point_velocity(int blade, double r, double t) const {
  const Vec3 spin = std::abs(omega_) * r * motion_direction(blade, t);
  if (level_) return hub_velocity_ + spin;
  return hub_velocity_ + spin + attitude_rate_.cross(point(blade, r, t) - hub(t));
}

double RotorGeometry::pitch(double collective_rad, double r) const {
  return collective_rad +
         spec_.twist_deg * kPi / 180.0 * (r / spec_.radius_m - spec_.collective_ref);
}

}  // namespace dustwake::rotor

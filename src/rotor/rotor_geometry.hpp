// RotorGeometry: where the blades of one rotor are at time t, and their lifting-line stations.
//
// The blades are straight lifting lines (quarter chord) in the hub plane, normal to the
// shaft axis (precone zero, SPEC 8.1). The hub frame is the case frame turned by the hub's
// attitude (set_attitude(); level by default, shaft axis +z): azimuths are measured in it
// from its x axis, and it may turn at a constant angular velocity between changes. Panels between stations are
// refined toward the tip with half-cosine spacing, r_j = r_root + (R - r_root) sin(pi j/2N),
// where the tip vortex forms and the loading changes fastest.
//
// The hub moves in a straight line and the blades turn at a constant rate between changes:
// set_hub_motion() and set_rpm() start a new piece at the time given, from where the hub and
// the blades are then, so the blade path stays continuous in azimuth (a simulator flying the
// rotor changes them every frame). Without changes the kinematics are the case's:
// hub = hub_m + t hub_velocity_mps, azimuth = azimuth0 + Omega t.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dustwake/case.hpp"

namespace dustwake::rotor {

using Vec3 = Eigen::Vector3d;

class RotorGeometry {
 public:
  explicit RotorGeometry(const RotorSpec& spec);

  const RotorSpec& spec() const { return spec_; }
  int blades() const { return spec_.blades; }
  int panels() const { return static_cast<int>(panel_r_.size()); }
  const std::vector<double>& node_r() const { return node_r_; }    ///< panel edges, m
  const std::vector<double>& panel_r() const { return panel_r_; }  ///< panel midpoints, m
  const std::vector<double>& panel_dr() const { return panel_dr_; }  ///< panel widths, m

  /// Signed angular velocity about the shaft axis, rad/s (positive for "ccw" seen from above
  /// the hub).
  double omega() const { return omega_; }
  /// +1 for ccw, -1 for cw: the sign that turns a lift-positive circulation into a vortex
  /// vector along the blade from root to tip (Kutta-Joukowski, F = rho W x Gamma).
  double circulation_sign() const { return omega_ > 0.0 ? 1.0 : -1.0; }
  double azimuth(int blade, double t) const;  ///< rad, of blade `blade` at time t
  Vec3 hub(double t) const;                   ///< hub position, m
  Vec3 point(int blade, double r, double t) const;  ///< a point of the blade at radius r
  /// Unit vector of the blade's motion (Omega x r direction) at time t.
  Vec3 motion_direction(int blade, double t) const;
  /// Velocity of the blade point at radius r: hub velocity + Omega x r, m/s.
  Vec3 point_velocity(int blade, double r, double t) const;
  /// Geometric pitch at radius r for collective theta_0 (rad): theta_0 + twist (r/R - ref).
  double pitch(double collective_rad, double r) const;
  /// The helicopter azimuth of a blade, rad: from over the tail (the hub frame's -x) in the
  /// rotor's sense of rotation, so psi = 90 deg is the advancing side in forward flight.
  double azimuth_from_tail(int blade, double t) const {
    return circulation_sign() * azimuth(blade, t) - kPi_;
  }

  /// From now on the hub passes through `position` (m) at time `t_ref` (s) and moves with
  /// the constant `velocity` (m/s). Only times after the last change are meaningful.
  void set_hub_motion(double t_ref, const Vec3& position, const Vec3& velocity);
  Vec3 hub_velocity() const { return hub_velocity_; }
  /// From time t (s) on the rotor turns at `rpm` (> 0) in its sense of rotation; the blade
  /// azimuths are continuous at t.
  void set_rpm(double t, double rpm);
  /// From time t_ref (s) on the hub frame is `attitude` (hub frame -> case frame) at t_ref and
  /// turns at the constant angular velocity `rate` (rad/s, case frame) after it.
  void set_attitude(double t_ref, const Eigen::Matrix3d& attitude, const Vec3& rate);
  Eigen::Matrix3d attitude(double t) const;  ///< hub frame -> case frame at time t
  Vec3 attitude_rate() const { return attitude_rate_; }  ///< rad/s, case frame
  Vec3 shaft_axis(double t) const {  ///< unit, case frame
    return level_ ? Vec3::UnitZ() : Vec3(attitude(t).col(2));
  }

  /// The kinematics that set_rpm() and set_hub_motion() change (core/state_archive.hpp).
  template <class Archive>
  void transfer_state(Archive& a) {
    a(spec_.rpm, omega_, t_hub_, t_psi_, psi_ref_, hub_ref_, hub_velocity_, t_attitude_,
      attitude_rate_);
    for (int i = 0; i < 9; ++i) a(attitude_ref_.data()[i]);
    level_ = is_level();
  }

 private:
  static constexpr double kPi_ = 3.14159265358979323846;
  RotorSpec spec_;
  double omega_;
  // The current piece of the kinematics: hub_ref_ at t_hub_, blade 1 at psi_ref_ at t_psi_.
  double t_hub_ = 0.0, t_psi_ = 0.0, psi_ref_ = 0.0;
  Vec3 hub_ref_, hub_velocity_;
  // The hub frame: attitude_ref_ at t_attitude_, turning at attitude_rate_ after it.
  double t_attitude_ = 0.0;
  Eigen::Matrix3d attitude_ref_ = Eigen::Matrix3d::Identity();
  Vec3 attitude_rate_ = Vec3::Zero();
  // Attitude identity and no rate: the case's kinematics, bit for bit (cached: point() is hot).
  bool level_ = true;
  bool is_level() const {
    return attitude_ref_ == Eigen::Matrix3d::Identity() && attitude_rate_ == Vec3::Zero();
  }
  std::vector<double> node_r_, panel_r_, panel_dr_;
};

}  // namespace dustwake::rotor

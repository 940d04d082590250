// TrimController: adjusts one rotor's collective, once per revolution, so that the
// revolution-mean thrust (or induced power) reaches a target.
//
// The first correction uses the blade-element slope with momentum inflow feedback,
// dC_T/dtheta_0 = (sigma a / 6) / (1 + sigma a / (16 lambda)), lambda = sqrt(C_T / 2)
// (from C_T = (sigma a / 2)(theta/3 - lambda/2), Leishman, Principles of Helicopter
// Aerodynamics, eq. 3.60); induced power scales as T^(3/2), so its slope is 3/2 P_i/T times
// that. Later corrections are secant steps on the measured revolution means, halved and
// limited to 1 degree per revolution against the scatter and transients of a free wake.
#pragma once

#include "dustwake/simulation.hpp"

namespace dustwake::sim {

class TrimController {
 public:
  TrimTarget target = TrimTarget::none;
  double value = 0.0;           ///< N or W
  double analytic_slope = 0.0;  ///< dT/dtheta_0, N/rad, at the target

  /// New collective (rad) after a revolution with these mean loads at collective `theta`.
  double update(double theta, double mean_thrust, double mean_induced_power);
  double last_error() const { return last_error_; }  ///< relative, of the last revolution
  int updates() const { return updates_; }
  template <class Archive>
  void transfer_state(Archive& a) {
    a(target, value, analytic_slope, prev_theta_, prev_value_, last_error_, updates_);
  }

 private:
  double measured(double thrust, double induced_power) const;
  double prev_theta_ = 0.0, prev_value_ = 0.0, last_error_ = 1.0;
  int updates_ = 0;
};

}  // namespace dustwake::sim

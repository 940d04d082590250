#include "sim/trim_controller.hpp"

#include <algorithm>
#include <cmath>

namespace dustwake::sim {

double TrimController::measured(double thrust, double induced_power) const {
  return target == TrimTarget::thrust ? thrust : induced_power;
}

double TrimController::update(double theta, double mean_thrust, double mean_induced_power) {
  if (target == TrimTarget::none) return theta;
  const double now = measured(mean_thrust, mean_induced_power);
  last_error_ = std::abs(now - value) / std::abs(value);
  double slope = analytic_slope;
  if (target == TrimTarget::induced_power) slope *= 1.5 * mean_induced_power / mean_thrust;
  if (updates_ > 0 && std::abs(theta - prev_theta_) > 1e-7) {
    const double secant = (now - prev_value_) / (theta - prev_theta_);
    // Accept the measured slope only when it has the physical sign and a sane size.
    if (secant > 0.2 * slope && secant < 5.0 * slope) slope = secant;
  }
  prev_theta_ = theta;
  prev_value_ = now;
  ++updates_;
  constexpr double kMaxStep = 3.14159265358979323846 / 180.0;  // 1 degree per revolution
  // Half the Newton step: a free wake's revolution means scatter by a few per cent (the wake
  // is not exactly periodic), and a full step would chase that scatter.
  return theta + std::clamp(0.5 * (value - now) / slope, -kMaxStep, kMaxStep);
}

}  // namespace dustwake::sim

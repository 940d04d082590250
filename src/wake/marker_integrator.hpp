// MarkerIntegrator: moves wake markers, dx/dt = V(x, t), with SUNDIALS ARKODE.
//
// Why ARKODE's ERKStep and not CVODE: the marker ODE is non-stiff (no Jacobian is wanted),
// and the state vector changes length at every emission step as markers are born at the
// blades and dropped at the wake's age limit. A one-step Runge-Kutta method carries little
// history across that change, whereas CVODE's multistep Adams method would restart at first
// order after every resize. The embedded Heun-Euler 2(1) pair gives error control with
// relative and absolute tolerances.
//
// Each advance runs a fresh ARKODE instance, and everything that carries over from one
// advance to the next is held here, in the saved state: the step to start with (the step
// the controller proposed after the last accepted one) and the last accepted step's error,
// which the PI step controller (our own, the ERKStep default's formula) weighs against the
// first step's. So a saved state, loaded anywhere, steps on bit for bit as the saving
// integrator does, and saving disturbs nothing.
//
// Owns its SUNContext: two integrators (two simulations) never share SUNDIALS state.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "dustwake/state.hpp"

namespace dustwake::wake {

/// With ground images the plane z = 0 is a streamline of the flow, so no marker crosses it; one
/// that a finite step carried across (beside a vortex and its image, whose velocities there are
/// large and opposite) is put back at its mirror point: z -> |z|. y holds 3 numbers a marker.
inline void mirror_markers_above_ground(std::vector<double>& y) {
  for (std::size_t i = 2; i < y.size(); i += 3) y[i] = std::abs(y[i]);
}

class MarkerIntegrator {
 public:
  /// Right-hand side: ydot = f(t, y), both of length n (3 per marker).
  using Rhs = std::function<void(double t, const double* y, double* ydot, std::size_t n)>;

  /// rtol: relative tolerance; atol_m: absolute tolerance on positions, m.
  MarkerIntegrator(double rtol, double atol_m);
  ~MarkerIntegrator();
  MarkerIntegrator(const MarkerIntegrator&) = delete;
  MarkerIntegrator& operator=(const MarkerIntegrator&) = delete;

  /// Advances y from t0 to t1 (> t0). y's length may differ from the previous call.
  /// Throws std::runtime_error if ARKODE fails (message names the ARKODE flag); the carried
  /// step and error are then as before the call.
  void advance(std::vector<double>& y, double t0, double t1, const Rhs& rhs);

  long rhs_evaluations() const { return rhs_total_; }  ///< total right-hand-side calls so far
  long steps() const { return steps_total_; }          ///< total internal steps so far
  /// At most this many internal steps per advance (> 0); more throws std::runtime_error.
  void set_max_steps(long steps);

  /// What carries over between advances (the first step, the last error) and the counters.
  template <class Archive>
  void transfer_state(Archive& a);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double next_step_ = 0.0;   // first step of the next advance, s (0: the whole advance)
  double last_error_ = 1.0;  // biased error estimate of the last accepted step (1: none yet)
  long rhs_total_ = 0, steps_total_ = 0;
};

template <class Archive>
void MarkerIntegrator::transfer_state(Archive& a) {
  a(next_step_, last_error_, rhs_total_, steps_total_);
  if constexpr (!Archive::saving) {
    const bool sane = next_step_ >= 0.0 && next_step_ <= 1e30 && last_error_ >= 0.0 &&
                      std::isfinite(last_error_) && rhs_total_ >= 0 && steps_total_ >= 0;
    if (!sane)
      throw StateError("wake integrator state: its step size, error or counters are damaged");
  }
}

}  // namespace dustwake::wake

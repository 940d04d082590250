// MarkerIntegrator: moves wake markers, dx/dt = V(x, t), with SUNDIALS ARKODE.
//
// Why ARKODE's ERKStep and not CVODE: the marker ODE is non-stiff (no Jacobian is wanted),
// and the state vector changes length at every emission step as markers are born at the
// blades and dropped at the wake's age limit. A one-step Runge-Kutta method carries no
// history across that resize (ERKStepResize keeps only the step size), whereas CVODE's
// multistep Adams method would restart at first order after every resize. The embedded
// Bogacki-Shampine 3(2) pair gives error control with relative and absolute tolerances.
//
// Between advances ARKODE goes on from where it was (ERKStepResize keeps its step size and
// its error controller's memory of the last steps), which a saved state cannot hold. So a
// state holds the step size alone and both sides of a save start ARKODE afresh with it at
// the next advance: the saved integrator (when the archive asks for an exact restart) and
// the one the state is loaded into. They then step on identically; the restart itself moves
// the wake only within the integrator's tolerance.
//
// Owns its SUNContext: two integrators (two simulations) never share SUNDIALS state.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "dustwake/state.hpp"

namespace dustwake::wake {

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
  /// Throws std::runtime_error if ARKODE fails (message names the ARKODE flag).
  void advance(std::vector<double>& y, double t0, double t1, const Rhs& rhs);

  long rhs_evaluations() const;  ///< total right-hand-side calls so far
  long steps() const;            ///< total internal steps so far
  /// At most this many internal steps per advance (> 0); more throws std::runtime_error.
  void set_max_steps(long steps);

  /// The step size to go on with and the counters. Saving with a.restarts set, and every
  /// load, make the next advance start ARKODE afresh with that step size.
  template <class Archive>
  void transfer_state(Archive& a);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double next_step() const;  // s; 0 before the first advance
  void restart_from(double step, long rhs, long steps);
  double restart_step_ = 0.0;  // first step of a new ARKODE instance, s (0: the whole advance)
  long rhs_base_ = 0, steps_base_ = 0;  // counts of ARKODE instances already freed
};

template <class Archive>
void MarkerIntegrator::transfer_state(Archive& a) {
  double step = next_step();
  long rhs = rhs_evaluations(), steps_taken = steps();
  a(step, rhs, steps_taken);
  if constexpr (Archive::saving) {
    if (a.restarts) restart_from(step, rhs, steps_taken);
  } else {
    if (!(step >= 0.0) || step > 1e30 || rhs < 0 || steps_taken < 0)
      throw StateError("wake integrator state: its step size or counters are damaged");
    restart_from(step, rhs, steps_taken);
  }
}

}  // namespace dustwake::wake

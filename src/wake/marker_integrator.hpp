// MarkerIntegrator: moves wake markers, dx/dt = V(x, t), with SUNDIALS ARKODE.
//
// Why ARKODE's ERKStep and not CVODE: the marker ODE is non-stiff (no Jacobian is wanted),
// and the state vector changes length at every emission step as markers are born at the
// blades and dropped at the wake's age limit. A one-step Runge-Kutta method carries no
// history across that resize (ERKStepResize keeps only the step size), whereas CVODE's
// multistep Adams method would restart at first order after every resize. The embedded
// Bogacki-Shampine 3(2) pair gives error control with relative and absolute tolerances.
//
// Owns its SUNContext: two integrators (two simulations) never share SUNDIALS state.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dustwake::wake

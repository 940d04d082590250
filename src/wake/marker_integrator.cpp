#include "wake/marker_integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dustwake::wake {

struct MarkerIntegrator::Impl {
  double rtol, atol;
  long max_steps = 100000;
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  const Rhs* rhs = nullptr;
  std::string last_error;

  static int f(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      (*self->rhs)(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot),
                   static_cast<std::size_t>(N_VGetLength(y)));
      return 0;
    } catch (const std::exception& e) {
      self->last_error = e.what();
      return -1;  // unrecoverable: ARKODE stops and reports ARK_RHSFUNC_FAIL
    }
  }

  // The library never prints: ARKODE's messages are kept for the exception text.
  static void on_error(int, const char*, const char* function, char* msg, void* user) {
    static_cast<Impl*>(user)->last_error = std::string(function) + ": " + msg;
  }

  void check(int flag, const char* what) {
    if (flag < 0) {
      // ERKStepGetReturnFlagName returns a string it allocated with malloc: ours to free.
      char* name = ERKStepGetReturnFlagName(flag);
      const std::string flag_name = name ? name : "unknown flag";
      std::free(name);
      throw std::runtime_error(std::string("wake marker integration: ") + what + " failed (" +
                               flag_name + ")" + (last_error.empty() ? "" : ": " + last_error));
    }
  }

  void load(const std::vector<double>& values) {
    const auto n = static_cast<sunindextype>(values.size());
    if (y && N_VGetLength(y) != n) {
      N_VDestroy(y);
      y = nullptr;
    }
    if (!y) y = N_VNew_Serial(n, ctx);
    std::copy(values.begin(), values.end(), N_VGetArrayPointer(y));
  }
};

MarkerIntegrator::MarkerIntegrator(double rtol, double atol_m) : impl_(std::make_unique<Impl>()) {
  impl_->rtol = rtol;
  impl_->atol = atol_m;
  if (SUNContext_Create(nullptr, &impl_->ctx) != 0) {
    throw std::runtime_error("wake marker integration: SUNContext_Create failed");
  }
}

MarkerIntegrator::~MarkerIntegrator() {
  if (impl_->mem) ERKStepFree(&impl_->mem);
  if (impl_->y) N_VDestroy(impl_->y);
  if (impl_->ctx) SUNContext_Free(&impl_->ctx);
}

void MarkerIntegrator::advance(std::vector<double>& y, double t0, double t1, const Rhs& rhs) {
  Impl& m = *impl_;
  if (y.empty()) return;  // no free markers yet: nothing moves
  m.rhs = &rhs;
  m.last_error.clear();
  m.load(y);
  if (!m.mem) {  // the first advance, or the first after a save or load (restart_from)
    m.mem = ERKStepCreate(&Impl::f, t0, m.y, m.ctx);
    if (!m.mem) throw std::runtime_error("wake marker integration: ERKStepCreate failed");
    m.check(ERKStepSetErrHandlerFn(m.mem, &Impl::on_error, &m), "ERKStepSetErrHandlerFn");
    m.check(ERKStepSetUserData(m.mem, &m), "ERKStepSetUserData");
    m.check(ERKStepSStolerances(m.mem, m.rtol, m.atol), "ERKStepSStolerances");
    m.check(ERKStepSetTableNum(m.mem, ARKODE_HEUN_EULER_2_1_2), "ERKStepSetTableNum");
    m.check(ERKStepSetMaxNumSteps(m.mem, m.max_steps), "ERKStepSetMaxNumSteps");
    m.check(ERKStepSetInitStep(m.mem, restart_step_ > 0.0 ? restart_step_ : t1 - t0),
            "ERKStepSetInitStep");
  } else {
    // New length and new values (markers born and dropped): keep the last step size.
    m.check(ERKStepResize(m.mem, m.y, 1.0, t0, nullptr, nullptr), "ERKStepResize");
  }
  m.check(ERKStepSetStopTime(m.mem, t1), "ERKStepSetStopTime");
  realtype tret = t0;
  m.check(ERKStepEvolve(m.mem, t1, m.y, &tret, ARK_NORMAL), "ERKStepEvolve");
  const double* out = N_VGetArrayPointer(m.y);
  std::copy(out, out + y.size(), y.begin());
  m.rhs = nullptr;
}

long MarkerIntegrator::rhs_evaluations() const {
  long n = 0;
  if (impl_->mem) ERKStepGetNumRhsEvals(impl_->mem, &n);
  return rhs_base_ + n;
}

long MarkerIntegrator::steps() const {
  long n = 0;
  if (impl_->mem) ERKStepGetNumSteps(impl_->mem, &n);
  return steps_base_ + n;
}

double MarkerIntegrator::next_step() const {
  if (!impl_->mem) return restart_step_;
  realtype h = 0.0;
  ERKStepGetCurrentStep(impl_->mem, &h);
  return h;
}

// The counters go on from `rhs` and `steps`, and the next advance starts a new ARKODE
// instance with the first step `step` (0: the whole advance).
void MarkerIntegrator::restart_from(double step, long rhs, long steps) {
  rhs_base_ = rhs;
  steps_base_ = steps;
  if (impl_->mem) ERKStepFree(&impl_->mem);
  impl_->mem = nullptr;
  restart_step_ = step;
}

void MarkerIntegrator::set_max_steps(long steps) {
  if (steps <= 0) throw std::invalid_argument("wake marker integration: max steps must be > 0");
  impl_->max_steps = steps;
}

}  // namespace dustwake::wake

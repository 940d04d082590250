// Internal to the C API (dustwake.h): the handle, argument checks and the one guard that
// turns exceptions into statuses. Shared by the files that implement the entry points.
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "dustwake.h"
#include "dustwake/case.hpp"
#include "dustwake/dust_cloud.hpp"
#include "dustwake/dust_events.hpp"
#include "dustwake/engine.hpp"
#include "dustwake/simulation.hpp"
#include "dustwake/state.hpp"

#include "case/case_keys.hpp"

struct dw_sim {
  std::string case_text;             // what the handle was created from (for checkpoints)
  std::string case_name;             // its file name, or "<string>", for messages
  std::unique_ptr<dustwake::Engine> engine;  // the held case (collectives held after the trim)
  double requested_s = 0.0;          // the caller's clock (dustwake.h, Time)
  bool failed = false;               // a step threw inside the engine: the state is half-stepped
  bool in_callback = false;
  unsigned event_mask = 0;
  dw_event_fn event_fn = nullptr;
  void* event_user_data = nullptr;
  // Event records (dustwake.h; capi/dustwake_event_records.cpp): the kinds switched on, the
  // cloud's callback that makes them (registered at the first switch on), and the records of
  // the last internal step.
  unsigned record_mask = 0;
  std::optional<std::size_t> records_callback;
  std::vector<dw_event_record> records;
  mutable std::string last_error;

  const dustwake::Case& held() const { return engine->held(); }
  dustwake::Simulation& sim() { return engine->simulation(); }
  const dustwake::Simulation& sim() const { return std::as_const(*engine).simulation(); }
  dustwake::DustCloud* dust() { return engine->dust(); }
  const dustwake::DustCloud* dust() const { return std::as_const(*engine).dust(); }
};

namespace dustwake::capi {

using dustwake::Case;
using dustwake::ClusterState;
using dustwake::DustCloud;
using dustwake::Simulation;

constexpr double kPi = 3.14159265358979323846;
// An internal step is taken when it ends at or before the target plus this (dustwake.h).
constexpr double kTimeSlack_s = 1e-9;

// A failure the API itself diagnoses: a status with its message.
struct Failure {
  dw_status status;
  std::string message;
};

[[noreturn]] inline void fail(dw_status status, std::string message) {
  throw Failure{status, std::move(message)};
}

// Values in messages: in full by default, so that the caller sees exactly what it passed.
inline std::string number(double v, int digits = 17) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

inline void require_pointer(const void* p, const char* name) {
  if (!p) fail(DW_ERR_NULL, std::string(name) + " is NULL");
}

inline void require_finite(double v, const char* name) {
  if (!std::isfinite(v)) fail(DW_ERR_ARGUMENT, std::string(name) + " = " + number(v) + " is not finite");
}

// A 3-vector argument: each component finite and, with a limit, |v[k]| <= limit (in `unit`).
// Messages name the component, "name[k]".
inline void require_vector3(const double* v, const char* name, double limit = INFINITY,
                     const char* unit = "") {
  require_pointer(v, name);
  for (int k = 0; k < 3; ++k) {
    const std::string component = std::string(name) + "[" + std::to_string(k) + "]";
    require_finite(v[k], component.c_str());
    if (std::abs(v[k]) > limit)
      fail(DW_ERR_ARGUMENT, component + " = " + number(v[k]) + " " + unit +
                                " is out of range [-" + number(limit) + ", " + number(limit) + "]");
  }
}

// A setter's value against its case key's fixed range (src/case/case_keys.cpp, as a case
// file is checked): the message names the argument, the key and the range.
inline void require_in_key_range(double v, const char* name, const char* key) {
  require_finite(v, name);
  const dustwake::key_range::Range& r = dustwake::case_key(key).range;
  if (!r.contains(v))
    fail(DW_ERR_ARGUMENT, std::string(name) + " = " + number(v) + " is out of range: " + key +
                              " must be " + r.describe());
}

// A 3-vector against its case key's fixed ranges: each component's, and the third's own (z);
// messages name the component, "name[k]".
inline void require_vector3_in_key_range(const double* v, const char* name, const char* key) {
  require_pointer(v, name);
  const dustwake::CaseKey& r = dustwake::case_key(key);
  for (int k = 0; k < 3; ++k) {
    const std::string component = std::string(name) + "[" + std::to_string(k) + "]";
    require_finite(v[k], component.c_str());
    const auto out = [&](const dustwake::key_range::Range& range, const char* which) {
      fail(DW_ERR_ARGUMENT, component + " = " + number(v[k]) + " is out of range: " + key +
                                which + " must be " + range.describe());
    };
    if (!r.range.contains(v[k])) out(r.range, k == 2 ? " (each component)" : "");
    if (k == 2 && !r.z.contains(v[k])) out(r.z, " (z)");
  }
}

// n points of 3 doubles: n x 3 must not overflow, and arrays are needed only when n > 0.
inline void require_points(std::size_t n, const void* in, const char* in_name, const void* out,
                    const char* out_name) {
  if (n > std::numeric_limits<std::size_t>::max() / (3 * sizeof(double)))
    fail(DW_ERR_ARGUMENT, "n = " + std::to_string(n) + " points is too many to address");
  if (n == 0) return;
  require_pointer(in, in_name);
  require_pointer(out, out_name);
}

extern thread_local std::string thread_error;  // dw_last_error(NULL)

// What a call may do: read the handle, or change it (refused from inside a callback).
enum class Access { read, write };

inline void record(std::string& slot, const char* function, const std::string& message) noexcept {
  try {
    slot = std::string(function) + ": " + message;
  } catch (...) {
    slot.clear();  // no memory for the message; the status still says what happened
  }
}

inline dw_status failure(const dw_sim* sim, const char* function, dw_status status,
                  const std::string& message) noexcept {
  record(sim ? sim->last_error : thread_error, function, message);
  return status;
}

// The one guard: every entry point with a handle is a call of this.
template <class Body>
dw_status guard(const dw_sim* sim, const char* function, Access access, Body&& body) noexcept {
  try {
    if (!sim) return failure(nullptr, function, DW_ERR_NULL, "sim is NULL");
    if (sim->failed)
      return failure(sim, function, DW_ERR_STATE,
                     "an earlier step failed inside the engine; only dw_sim_destroy() is allowed");
    if (access == Access::write && sim->in_callback)
      return failure(sim, function, DW_ERR_STATE,
                     "called from inside this handle's event callback, which may only query it");
    body();
    return DW_OK;
  } catch (const Failure& f) {
    return failure(sim, function, f.status, f.message);
  } catch (const dustwake::CaseError& e) {
    return failure(sim, function, DW_ERR_CASE, e.what());
  } catch (const std::bad_alloc&) {
    return failure(sim, function, DW_ERR_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return failure(sim, function, DW_ERR_INTERNAL, e.what());
  } catch (...) {
    return failure(sim, function, DW_ERR_INTERNAL, "unknown exception");
  }
}

inline std::size_t checked_rotor(const dw_sim& s, std::size_t rotor) {
  if (rotor >= s.sim().rotor_count())
    fail(DW_ERR_ARGUMENT, "rotor = " + std::to_string(rotor) + " is out of range: the case has " +
                              std::to_string(s.sim().rotor_count()) + " rotor(s), numbered from 0");
  return rotor;
}

// dw_event_kind's bits against the engine's kinds (whose values are other bit positions).
constexpr std::pair<dw_event_kind, dustwake::EventKind> kApiEventKinds[] = {
    {DW_EVENT_ENTRAINMENT, dustwake::EventKind::entrainment},
    {DW_EVENT_DEPOSITION, dustwake::EventKind::deposition},
    {DW_EVENT_EXIT, dustwake::EventKind::exit},
    {DW_EVENT_IMPACT, dustwake::EventKind::impact},
    {DW_EVENT_REBOUND, dustwake::EventKind::rebound},
    {DW_EVENT_EJECTION, dustwake::EventKind::ejection},
    {DW_EVENT_MERGE, dustwake::EventKind::merge}};

// The caller's cluster arrays of dw_sim_export_clusters(); any may be NULL.
struct ClusterArrays {
  double *x, *y, *z, *u, *v, *w, *diameter, *weight;
  int* state;
};
// Copies the clusters in `slots` (slot numbers of the store, in that order) into `out`.
void export_clusters(const dustwake::ClusterStore& c, const std::vector<std::size_t>& slots,
                     const ClusterArrays& out);

// The handle's state, sealed (dustwake.h, State); loading it is all or nothing.
std::string state_bytes(const dw_sim& s);
void load_state_bytes(dw_sim& s, const std::string& bytes);
// Sets the requested time to `target` and takes the internal steps up to it (dustwake.h, Time).
// With max_wall_s it starts a step only while the wall time since the call began (a steady
// clock) is below it, but always the first one due: the simulated time may then stay behind
// the requested time (dw_sim_step_budget()).
void advance_to(dw_sim& s, double target, double max_wall_s = INFINITY);

}  // namespace dustwake::capi

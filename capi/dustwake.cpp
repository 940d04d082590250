// The C API (dustwake.h) over the C++ engine.
//
// Every extern "C" function is one call through guard(): it checks the handle, runs the body
// and turns anything thrown into a status and a message (per handle, or per thread when there
// is no handle), so no exception reaches the host. Bodies validate every argument before they
// change anything: a failed call leaves the handle as it was. A step that throws inside the
// engine is undone from the state saved at the start of the call (DW_DISCARD); only if that
// too fails is the handle marked failed, refusing all further work.
#include "capi_internal.hpp"


#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/dust_cloud.hpp"
#include "dustwake/engine.hpp"
#include "dustwake/pilot_view.hpp"
#include "dustwake/simulation.hpp"
#include "dustwake/state.hpp"
#include "io/atomic_file.hpp"
#include "core/state_archive.hpp"

namespace dustwake::capi {

thread_local std::string thread_error;


// Trim out of ground effect, then hold (dustwake::trim_and_hold, as dustwake run does). A handle
// restored from a checkpoint holds the collectives it held instead of a new trim.
std::unique_ptr<dw_sim> make_sim(std::string text, std::string name,
                                 const std::vector<double>* held_collectives = nullptr) {
  const Case c = dustwake::parse_case(text, {}, name);
  if (c.rotors.empty() && !c.dust)
    throw dustwake::CaseError(name + ": the case has no [[rotor]] and no [dust]: nothing to simulate");
  auto s = std::make_unique<dw_sim>();
  s->case_text = std::move(text);
  s->case_name = std::move(name);
  bool trims = false;
  for (const auto& r : c.rotors) trims = trims || r.trim_thrust_N.has_value();
  if (trims && held_collectives && held_collectives->size() != c.rotors.size())
    throw dustwake::StateError("the checkpoint holds " + std::to_string(held_collectives->size()) +
                               " collectives for a case of " + std::to_string(c.rotors.size()) + " rotors");
  const Case held = trims && held_collectives ? dustwake::held_case(c, *held_collectives)
                                              : dustwake::trim_and_hold(c);
  s->engine = std::make_unique<dustwake::Engine>(held);
  return s;
}

// Creation has no handle yet: its failures go to the thread's message.
template <class Make>
dw_status create(const char* function, dw_sim** out, Make&& make) noexcept {
  try {
    if (!out) return failure(nullptr, function, DW_ERR_NULL, "sim (the out-parameter) is NULL");
    *out = nullptr;
    *out = make().release();
    return DW_OK;
  } catch (const Failure& f) {
    return failure(nullptr, function, f.status, f.message);
  } catch (const dustwake::CaseError& e) {
    return failure(nullptr, function, DW_ERR_CASE, e.what());
  } catch (const std::bad_alloc&) {
    return failure(nullptr, function, DW_ERR_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return failure(nullptr, function, DW_ERR_INTERNAL, e.what());
  } catch (...) {
    return failure(nullptr, function, DW_ERR_INTERNAL, "unknown exception");
  }
}

// The whole file at `path`; `what` ("case file", "checkpoint") names it in messages.
std::string read_file(const char* path, const char* what) {
  const std::string named = std::string(what) + " '" + path + "'";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    fail(DW_ERR_IO, "cannot read " + named + ": it is a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    fail(DW_ERR_IO, "cannot read " + named +
                        (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(DW_ERR_IO, "error reading " + named);
  return text.str();
}

// A checkpoint goes into an existing directory: a mistyped path is an error, not a new tree.
void require_parent_directory(const char* path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    fail(DW_ERR_IO, std::string("cannot write checkpoint '") + path + "': the directory '" +
                        parent.string() + "' does not exist (no directories are created)");
}

// The number of internal steps an advance to `target` takes: the engine's own time sum
// (t += dt), mirrored, so that the count is exactly the steps the loop below will take.
// One call may take at most this many internal steps (days of computing): a larger target is
// almost surely a unit mistake, and a far target would also stall the time sum (t + dt == t).
constexpr double kMaxStepsPerCall = 1e8;

long steps_until(const Simulation& sim, double target) {
  const double estimate = (target - sim.time()) / sim.dt();
  if (estimate > kMaxStepsPerCall)
    fail(DW_ERR_ARGUMENT, "t_s = " + number(target) + " s is " + number(estimate, 3) +
                              " internal steps of " + number(sim.dt(), 6) +
                              " s away; one call takes at most 1e8");
  long k = 0;
  for (double t = sim.time(); t + sim.dt() <= target + kTimeSlack_s; t += sim.dt()) ++k;
  return k;
}

// The first of `steps` internal steps to start with rotor r's hub at or below the ground,
// given that one does. z is linear in time, so once below it stays below: a bisection.
long first_step_below(const Simulation& sim, std::size_t r, long steps) {
  const auto below = [&](long k) {
    return !(sim.hub_position(r, sim.time() + double(k) * sim.dt())[2] > 0.0);
  };
  if (below(0)) return 0;
  long lo = 0, hi = steps - 1;  // below(hi) holds
  while (lo < hi) {
    const long mid = lo + (hi - lo) / 2;
    if (below(mid)) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

// With ground images a hub at or below z = 0 has no meaning (its image would be above it).
void check_hubs_above_ground(const dw_sim& s, long steps) {
  if (!s.held().ground.images || steps == 0) return;
  const Simulation& sim = s.sim();
  // The hubs move in straight lines, so the first and the last step start bound the rest.
  const double last_start = sim.time() + double(steps - 1) * sim.dt();
  for (std::size_t r = 0; r < sim.rotor_count(); ++r) {
    if (sim.hub_position(r, sim.time())[2] > 0.0 && sim.hub_position(r, last_start)[2] > 0.0)
      continue;
    const double t = sim.time() + double(first_step_below(sim, r, steps)) * sim.dt();
    fail(DW_ERR_ARGUMENT,
         "rotor " + std::to_string(r) + "'s hub would be at z = " +
             number(sim.hub_position(r, t)[2]) + " m (at or below the ground) at t = " +
             number(t) + " s, the start of the first internal step there; the case has " +
             "ground images, so it must stay above z = 0");
  }
}

// The handle's state (dustwake.h, State), sealed (core::seal(): tag, format, CRC-32C): a header
// that says which build and case it belongs to, the held collectives and the requested time,
// then the engine's own states. Format 2 adds the dust's velocity grid (dust.velocity_grid)
// after the dust; format 3 the wake integrator's step control (its last accepted error);
// format 4 the seal, for states and checkpoint files alike; format 5 the rotors' cyclic pitch
// and their hub force and moment vectors, the wind (dw_sim_set_wind()) and the loads' time
// (dw_sim_loads_time()) in the simulation's state; format 6 drops the dust's random engines
// (its draws are keyed by seed, ids and step).
constexpr std::uint32_t kStateFormat = 6;
constexpr std::uint32_t kByteOrderMark = 0x01020304u;

std::uint64_t fingerprint(const std::string& text) {  // FNV-1a, 64 bit
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ull;
  return h;
}

std::vector<double> held_collectives(const dw_sim& s) { return dustwake::held_collectives(s.held()); }

// Saving changes nothing in the handle, so the same bytes serve a state the caller keeps and
// the undo copy of advance_to().
std::string state_bytes(const dw_sim& s) {
  dustwake::core::StateWriter w;
  w(kByteOrderMark, std::uint8_t(sizeof(double)), std::uint8_t(sizeof(long)),
    // Inside a callback the requested time is still the last call's: the state is at least
    // at the simulated time.
    fingerprint(s.case_text), held_collectives(s), std::max(s.requested_s, s.sim().time()),
    s.sim().save_state(), bool(s.dust()));
  if (s.dust()) w(s.dust()->save_state());
  const bool has_grid = s.engine->has_velocity_grid();
  w(has_grid);
  if (has_grid) w(s.engine->save_velocity_grid_state());
  return dustwake::core::seal("DWH1", kStateFormat, w.bytes());
}

// The header's checks, shared by dw_sim_set_state() and checkpoints; returns the collectives.
struct StateParts {
  std::vector<double> collectives;
  double requested_s = 0.0;
  std::string sim, dust, grid;
  bool has_dust = false, has_grid = false;
};

StateParts read_state_parts(const char* data, std::size_t size, const std::string& what,
                            const std::uint64_t* case_fingerprint) {
  const std::string payload = dustwake::core::unseal(data, size, "DWH1", kStateFormat, what);
  dustwake::core::StateReader r(payload.data(), payload.size(), what);
  std::uint32_t order = 0;
  std::uint8_t double_size = 0, long_size = 0;
  std::uint64_t print = 0;
  r(order, double_size, long_size);
  if (order != kByteOrderMark || double_size != sizeof(double) || long_size != sizeof(long))
    throw dustwake::StateError(what + ": written by a build of another byte order or sizes");
  r(print);
  if (case_fingerprint && print != *case_fingerprint)
    throw dustwake::StateError(what + ": it is the state of another case (the case text differs)");
  StateParts p;
  r(p.collectives, p.requested_s, p.sim, p.has_dust);
  if (p.has_dust) r(p.dust);
  r(p.has_grid);
  if (p.has_grid) r(p.grid);
  r.finish();
  return p;
}

// Loads a state (already checked by read_state_parts) into the handle: all or nothing.
void load_parts(dw_sim& s, const StateParts& p, const std::string& what) {
  if (p.collectives != held_collectives(s))
    throw dustwake::StateError(what + ": its held collectives differ from this handle's");
  if (p.has_dust != bool(s.dust()))
    throw dustwake::StateError(what + ": " + (p.has_dust ? "it has dust, this case none"
                                                         : "it has no dust, this case has"));
  const bool has_grid = s.engine->has_velocity_grid();
  if (p.has_grid != has_grid)
    throw dustwake::StateError(what + ": " + (p.has_grid ? "it has a dust velocity grid, this case none"
                                                         : "it has no dust velocity grid, this case has"));
  const std::string sim_before = s.sim().save_state();
  s.sim().load_state(p.sim);
  std::string dust_before;
  try {
    if (s.dust()) {
      dust_before = s.dust()->save_state();
      s.dust()->load_state(p.dust);
    }
    if (has_grid) s.engine->load_velocity_grid_state(p.grid);
  } catch (...) {
    if (!dust_before.empty()) s.dust()->load_state(dust_before);
    s.sim().load_state(sim_before);
    throw;
  }
  s.requested_s = p.requested_s;
  s.records.clear();  // they were the last step's of another state
}

void load_state_bytes(dw_sim& s, const std::string& bytes) {
  const std::uint64_t print = fingerprint(s.case_text);
  load_parts(s, read_state_parts(bytes.data(), bytes.size(), "state", &print), "state");
}

// One internal step (dustwake::Engine::step), then the callback for each kind of event it made.
// Returns false when a callback asked to stop.
bool internal_step(dw_sim& s) {
  s.records.clear();  // the engine's callback adds this step's (dustwake_event_records.cpp)
  const dustwake::DustCounters happened = s.engine->step();
  if (!s.dust() || !s.event_fn || s.event_mask == 0) return true;
  const std::pair<dw_event_kind, long> kinds[] = {
      {DW_EVENT_ENTRAINMENT, happened.entrainments}, {DW_EVENT_DEPOSITION, happened.depositions},
      {DW_EVENT_EXIT, happened.exits},               {DW_EVENT_IMPACT, happened.impacts},
      {DW_EVENT_REBOUND, happened.rebounds},         {DW_EVENT_EJECTION, happened.ejections},
      {DW_EVENT_MERGE, happened.merges}};
  for (const auto& [kind, count] : kinds) {
    if (count <= 0 || !(s.event_mask & unsigned(kind))) continue;
    s.in_callback = true;
    int answer = 0;
    try {
      answer = s.event_fn(int(kind), std::int64_t(count), s.sim().time(), s.event_user_data);
    } catch (...) {
      s.in_callback = false;  // a C callback cannot throw; a C++ one that does is a host bug
      throw;
    }
    s.in_callback = false;
    if (answer != 0) return false;
  }
  return true;
}

void advance_to(dw_sim& s, double target, double max_wall_s) {
  const auto began = std::chrono::steady_clock::now();
  require_finite(target, "t_s");
  // A target a rounding error behind (a host's k/60 against its sum of 1/60s) is "now".
  if (target < s.requested_s - kTimeSlack_s)
    fail(DW_ERR_ARGUMENT, "t_s = " + number(target) + " s is before the requested time " +
                              number(s.requested_s) + " s: time only goes forward");
  target = std::max(target, s.requested_s);
  const long steps = steps_until(s.sim(), target);
  check_hubs_above_ground(s, steps);
  s.records.clear();  // those of this call's last internal step, none if it takes none
  if (steps == 0) {
    s.requested_s = target;
    return;
  }
  // To undo the call if a step fails (saving disturbs nothing: the frame loop steps on alike).
  const std::string before = state_bytes(s);
  const double step_start = s.sim().time();
  // Puts the state of the call's start back; returns the time of the step that failed.
  const auto undo = [&] {
    const double failed_at = s.sim().time();
    try {
      load_state_bytes(s, before);
    } catch (...) {
      s.failed = true;
      fail(DW_ERR_NUMERICAL, "an internal step from t = " + number(failed_at) +
                                 " s failed and could not be undone");
    }
    return failed_at;
  };
  // Out of time: a budget spent before a step (never before the first) leaves the rest owed.
  const auto out_of_time = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count() >=
           max_wall_s;
  };
  bool stopped = false;
  try {
    for (long k = 0; k < steps && !stopped; ++k) {
      if (k > 0 && out_of_time()) break;
      stopped = !internal_step(s);
    }
  } catch (const std::bad_alloc&) {
    const double failed_at = undo();
    fail(DW_ERR_MEMORY, "out of memory in the internal step from t = " + number(failed_at) +
                            " s; the call was undone (t = " + number(step_start) + " s)");
  } catch (const std::exception& e) {
    const double failed_at = undo();
    fail(DW_DISCARD, "the internal step from t = " + number(failed_at) + " s failed (" +
                         e.what() + "); the call was undone (t = " + number(step_start) +
                         " s): retry with a smaller dt_s or changed controls");
  } catch (...) {
    undo();
    throw;
  }
  if (stopped) {
    s.requested_s = s.sim().time();
    fail(DW_ERR_STOPPED_BY_CALLBACK, "an event callback returned non-zero at t = " +
                                         number(s.sim().time()) + " s");
  }
  s.requested_s = target;
}

void copy3(const double* from, double* to) {
  for (int k = 0; k < 3; ++k) to[k] = from[k];
}

// Volume of the part of a sphere of radius r centred at height h >= 0 above the plane z = 0.
double volume_above_ground(double r, double h) {
  const double whole = 4.0 / 3.0 * kPi * r * r * r;
  if (h >= r) return whole;
  const double cap = r - h;  // height of the cap below the ground
  return whole - kPi * cap * cap * (3.0 * r - cap) / 3.0;
}

int cluster_state(ClusterState state) {
  switch (state) {
    case ClusterState::bed: return DW_CLUSTER_BED;
    case ClusterState::boundary_layer: return DW_CLUSTER_BOUNDARY_LAYER;
    case ClusterState::airborne: return DW_CLUSTER_AIRBORNE;
    case ClusterState::deposited: return DW_CLUSTER_DEPOSITED;
  }
  return DW_CLUSTER_BED;
}

void export_clusters(const dustwake::ClusterStore& c, const std::vector<std::size_t>& slots,
                     const ClusterArrays& out) {
  auto put = [&slots](double* to, const std::vector<double>& from) {
    if (!to) return;
    for (std::size_t k = 0; k < slots.size(); ++k) to[k] = from[slots[k]];
  };
  put(out.x, c.x);
  put(out.y, c.y);
  put(out.z, c.z);
  put(out.u, c.vx);
  put(out.v, c.vy);
  put(out.w, c.vz);
  put(out.diameter, c.diameter);
  put(out.weight, c.weight);
  if (out.state)
    for (std::size_t k = 0; k < slots.size(); ++k) out.state[k] = cluster_state(c.state[slots[k]]);
}

}  // namespace dustwake::capi

using namespace dustwake::capi;
using dustwake::Case;
using dustwake::ClusterState;
using dustwake::DustCloud;
using dustwake::Simulation;

extern "C" {

int dw_version_number(void) { return DW_VERSION_NUMBER; }

const char* dw_version_string(void) { return DW_VERSION_STRING; }

const char* dw_status_string(dw_status status) {
  switch (status) {
#define DW_STATUS_CASE_(name, value, message) \
  case name:                                  \
    return message;
    DW_STATUS_LIST(DW_STATUS_CASE_)
#undef DW_STATUS_CASE_
  }
  return "unknown dw_status";
}

const char* dw_last_error(const dw_sim* sim) {
  return sim ? sim->last_error.c_str() : thread_error.c_str();
}

dw_status dw_sim_create_from_string(const char* toml, dw_sim** sim) {
  return create("dw_sim_create_from_string", sim, [&] {
    require_pointer(toml, "toml");
    return make_sim(toml, "<string>");
  });
}

dw_status dw_sim_create_from_file(const char* path, dw_sim** sim) {
  return create("dw_sim_create_from_file", sim, [&] {
    require_pointer(path, "path");
    return make_sim(read_file(path, "case file"), path);
  });
}

dw_status dw_sim_destroy(dw_sim* sim) {
  if (!sim) return DW_OK;
  if (sim->in_callback)
    return failure(sim, "dw_sim_destroy", DW_ERR_STATE,
                   "called from inside this handle's event callback; nothing was freed");
  delete sim;  // the engine's destructors do not throw
  return DW_OK;
}

dw_status dw_sim_step(dw_sim* sim, double dt_s) {
  return guard(sim, "dw_sim_step", Access::write, [&] {
    require_finite(dt_s, "dt_s");
    if (!(dt_s > 0.0)) fail(DW_ERR_ARGUMENT, "dt_s = " + number(dt_s) + " s must be > 0");
    advance_to(*sim, sim->requested_s + dt_s);
  });
}

dw_status dw_sim_advance_to(dw_sim* sim, double t_s) {
  return guard(sim, "dw_sim_advance_to", Access::write, [&] { advance_to(*sim, t_s); });
}

dw_status dw_sim_time(const dw_sim* sim, double* t_s) {
  return guard(sim, "dw_sim_time", Access::read, [&] {
    require_pointer(t_s, "t_s");
    *t_s = sim->sim().time();
  });
}

dw_status dw_sim_requested_time(const dw_sim* sim, double* t_s) {
  return guard(sim, "dw_sim_requested_time", Access::read, [&] {
    require_pointer(t_s, "t_s");
    *t_s = sim->requested_s;
  });
}

dw_status dw_sim_internal_step(const dw_sim* sim, double* dt_s) {
  return guard(sim, "dw_sim_internal_step", Access::read, [&] {
    require_pointer(dt_s, "dt_s");
    *dt_s = sim->sim().dt();
  });
}

dw_status dw_sim_rotor_count(const dw_sim* sim, size_t* count) {
  return guard(sim, "dw_sim_rotor_count", Access::read, [&] {
    require_pointer(count, "count");
    *count = sim->sim().rotor_count();
  });
}

dw_status dw_sim_rotor_loads(const dw_sim* sim, size_t rotor, double* thrust_N, double* torque_Nm,
                             double* power_W, double* CT) {
  return guard(sim, "dw_sim_rotor_loads", Access::read, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_pointer(thrust_N, "thrust_N");
    require_pointer(torque_Nm, "torque_Nm");
    require_pointer(power_W, "power_W");
    require_pointer(CT, "CT");
    if (sim->sim().steps() == 0)
      fail(DW_ERR_STATE, "no loads before the first internal step (advance by at least " +
                             number(sim->sim().dt()) + " s first)");
    const dustwake::RotorResult l = sim->sim().rotor_results()[r];
    *thrust_N = l.thrust_N;
    *torque_Nm = l.torque_Nm;
    *power_W = l.power_W;
    *CT = l.CT;
  });
}

dw_status dw_sim_set_collective(dw_sim* sim, size_t rotor, double collective_deg) {
  return guard(sim, "dw_sim_set_collective", Access::write, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_in_key_range(collective_deg, "collective_deg", "rotor.N.collective_deg");
    sim->sim().set_collective_deg(r, collective_deg);
  });
}

dw_status dw_sim_collective(const dw_sim* sim, size_t rotor, double* collective_deg) {
  return guard(sim, "dw_sim_collective", Access::read, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_pointer(collective_deg, "collective_deg");
    *collective_deg = sim->sim().collective_deg(r);
  });
}

dw_status dw_sim_set_hub_motion(dw_sim* sim, size_t rotor, const double position_m[3],
                                const double velocity_mps[3]) {
  return guard(sim, "dw_sim_set_hub_motion", Access::write, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_vector3(position_m, "position_m");
    require_vector3_in_key_range(velocity_mps, "velocity_mps", "rotor.N.hub_velocity_mps");
    if (sim->held().ground.images && !(position_m[2] > 0.0))
      fail(DW_ERR_ARGUMENT, "position_m[2] = " + number(position_m[2]) +
                                " m: with ground images the hub must be above the ground, z > 0");
    sim->sim().set_hub_motion(r, sim->requested_s, {position_m[0], position_m[1], position_m[2]},
                             {velocity_mps[0], velocity_mps[1], velocity_mps[2]});
  });
}

dw_status dw_sim_hub_motion(const dw_sim* sim, size_t rotor, double position_m[3],
                            double velocity_mps[3]) {
  return guard(sim, "dw_sim_hub_motion", Access::read, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_pointer(position_m, "position_m");
    require_pointer(velocity_mps, "velocity_mps");
    copy3(sim->sim().hub_position(r, sim->requested_s).data(), position_m);
    copy3(sim->sim().hub_velocity(r).data(), velocity_mps);
  });
}

dw_status dw_sim_set_hub_attitude(dw_sim* sim, size_t rotor, const double roll_pitch_yaw_deg[3],
                                  const double angular_velocity_rad_s[3]) {
  return guard(sim, "dw_sim_set_hub_attitude", Access::write, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_vector3(roll_pitch_yaw_deg, "roll_pitch_yaw_deg", 360.0, "deg");
    require_vector3(angular_velocity_rad_s, "angular_velocity_rad_s", 100.0, "rad/s");
    sim->sim().set_hub_attitude(
        r, sim->requested_s, {roll_pitch_yaw_deg[0], roll_pitch_yaw_deg[1], roll_pitch_yaw_deg[2]},
        {angular_velocity_rad_s[0], angular_velocity_rad_s[1], angular_velocity_rad_s[2]});
  });
}

dw_status dw_sim_hub_attitude(const dw_sim* sim, size_t rotor, double roll_pitch_yaw_deg[3],
                              double angular_velocity_rad_s[3], double shaft_axis[3]) {
  return guard(sim, "dw_sim_hub_attitude", Access::read, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    if (roll_pitch_yaw_deg) copy3(sim->sim().hub_attitude_deg(r, sim->requested_s).data(), roll_pitch_yaw_deg);
    if (angular_velocity_rad_s) copy3(sim->sim().hub_angular_velocity(r).data(), angular_velocity_rad_s);
    if (shaft_axis) copy3(sim->sim().shaft_axis(r, sim->requested_s).data(), shaft_axis);
  });
}

dw_status dw_sim_set_rpm(dw_sim* sim, size_t rotor, double rpm) {
  return guard(sim, "dw_sim_set_rpm", Access::write, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_in_key_range(rpm, "rpm", "rotor.N.rpm");
    sim->sim().set_rpm(r, rpm);
  });
}

dw_status dw_sim_rpm(const dw_sim* sim, size_t rotor, double* rpm) {
  return guard(sim, "dw_sim_rpm", Access::read, [&] {
    const std::size_t r = checked_rotor(*sim, rotor);
    require_pointer(rpm, "rpm");
    *rpm = sim->sim().rpm(r);
  });
}

dw_status dw_sim_velocity(const dw_sim* sim, size_t n, const double* xyz, double* uvw) {
  return guard(sim, "dw_sim_velocity", Access::read, [&] {
    require_points(n, xyz, "xyz", uvw, "uvw");
    for (std::size_t i = 0; i < 3 * n; ++i)
      if (!std::isfinite(xyz[i]))
        fail(DW_ERR_ARGUMENT, "xyz[" + std::to_string(i) + "] = " + number(xyz[i]) + " is not finite");
    if (n == 0) return;
    sim->sim().velocity(xyz, n, uvw);
  });
}

dw_status dw_sim_cluster_count(const dw_sim* sim, size_t* count) {
  return guard(sim, "dw_sim_cluster_count", Access::read, [&] {
    require_pointer(count, "count");
    *count = sim->dust() ? sim->dust()->clusters().size() : 0;
  });
}

dw_status dw_sim_export_clusters(const dw_sim* sim, size_t capacity, double* x, double* y,
                                 double* z, double* u, double* v, double* w, double* diameter,
                                 double* weight, int* state) {
  return guard(sim, "dw_sim_export_clusters", Access::read, [&] {
    if (!sim->dust()) return;
    const dustwake::ClusterStore& c = sim->dust()->clusters();
    const std::size_t n = c.size();
    if (capacity < n)
      fail(DW_ERR_ARGUMENT, "capacity = " + std::to_string(capacity) + " is smaller than the " +
                                std::to_string(n) + " clusters (dw_sim_cluster_count); nothing written");
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    export_clusters(c, all, {x, y, z, u, v, w, diameter, weight, state});
  });
}

dw_status dw_sim_ledger(const dw_sim* sim, double* initial_kg, double* resting_kg,
                        double* mobilised_kg, double* exited_kg) {
  return guard(sim, "dw_sim_ledger", Access::read, [&] {
    require_pointer(initial_kg, "initial_kg");
    require_pointer(resting_kg, "resting_kg");
    require_pointer(mobilised_kg, "mobilised_kg");
    require_pointer(exited_kg, "exited_kg");
    const dustwake::MassLedger l = sim->dust() ? sim->dust()->ledger() : dustwake::MassLedger{};
    *initial_kg = l.initial_kg;
    *resting_kg = l.resting_kg;
    *mobilised_kg = l.mobilised_kg;
    *exited_kg = l.exited_kg;
  });
}

dw_status dw_sim_event_count(const dw_sim* sim, int kind, int64_t* count) {
  return guard(sim, "dw_sim_event_count", Access::read, [&] {
    require_pointer(count, "count");
    for (const auto& [bit, k] : kApiEventKinds)
      if (kind == int(bit)) {
        *count = sim->dust() ? sim->dust()->counters().count(k) : 0;
        return;
      }
    fail(DW_ERR_ARGUMENT, "kind = " + std::to_string(kind) +
                              " is not one event kind (1, 2, 4, 8, 16, 32 or 64)");
  });
}

dw_status dw_sim_event_counts(const dw_sim* sim, int64_t* entrainments, int64_t* depositions,
                              int64_t* exits) {
  return guard(sim, "dw_sim_event_counts", Access::read, [&] {
    require_pointer(entrainments, "entrainments");
    require_pointer(depositions, "depositions");
    require_pointer(exits, "exits");
    const dustwake::DustCounters c = sim->dust() ? sim->dust()->counters() : dustwake::DustCounters{};
    *entrainments = c.entrainments;
    *depositions = c.depositions;
    *exits = c.exits;
  });
}

dw_status dw_sim_dust_concentration(const dw_sim* sim, double radius_m, size_t n,
                                    const double* xyz, double* concentration_kg_m3) {
  return guard(sim, "dw_sim_dust_concentration", Access::read, [&] {
    require_finite(radius_m, "radius_m");
    if (!(radius_m > 0.0) || radius_m > 1e4)
      fail(DW_ERR_ARGUMENT, "radius_m = " + number(radius_m) + " is out of range (0, 1e4] m");
    require_points(n, xyz, "xyz", concentration_kg_m3, "concentration_kg_m3");
    for (std::size_t i = 0; i < 3 * n; ++i) {
      if (!std::isfinite(xyz[i]))
        fail(DW_ERR_ARGUMENT, "xyz[" + std::to_string(i) + "] = " + number(xyz[i]) + " is not finite");
      if (i % 3 == 2 && xyz[i] < 0.0)
        fail(DW_ERR_ARGUMENT, "xyz[" + std::to_string(i) + "] = " + number(xyz[i]) +
                                  " m: a sampling point must not be below the ground");
    }
    const double r2 = radius_m * radius_m;
    for (std::size_t p = 0; p < n; ++p) {
      double mass = 0.0;
      if (sim->dust()) {
        const dustwake::ClusterStore& c = sim->dust()->clusters();
        for (std::size_t i = 0; i < c.size(); ++i) {
          if (!dustwake::is_mobilised(c.state[i])) continue;
          const double dx = c.x[i] - xyz[3 * p], dy = c.y[i] - xyz[3 * p + 1],
                       dz = c.z[i] - xyz[3 * p + 2];
          if (dx * dx + dy * dy + dz * dz <= r2) mass += c.mass(i);
        }
      }
      concentration_kg_m3[p] = mass / volume_above_ground(radius_m, xyz[3 * p + 2]);
    }
  });
}

dw_status dw_sim_line_of_sight(const dw_sim* sim, const double* eye_m, size_t n,
                               const double* directions, double range_m, double* optical_depth,
                               double* transmittance) {
  return guard(sim, "dw_sim_line_of_sight", Access::read, [&] {
    require_vector3(eye_m, "eye_m");
    if (eye_m[2] < 0.0)
      fail(DW_ERR_ARGUMENT, "eye_m[2] = " + number(eye_m[2]) + " m: the eye must not be below the ground");
    require_finite(range_m, "range_m");
    if (!(range_m > 0.0) || range_m > 1e5)
      fail(DW_ERR_ARGUMENT, "range_m = " + number(range_m) + " is out of range (0, 1e5] m");
    if (n > std::numeric_limits<std::size_t>::max() / (3 * sizeof(double)))
      fail(DW_ERR_ARGUMENT, "n = " + std::to_string(n) + " directions is too many to address");
    if (n > 0) require_pointer(directions, "directions");
    for (std::size_t p = 0; p < n; ++p) {
      const double* d = directions + 3 * p;
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(d[k]))
          fail(DW_ERR_ARGUMENT, "directions[" + std::to_string(3 * p + std::size_t(k)) + "] = " +
                                    number(d[k]) + " is not finite");
      if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0)
        fail(DW_ERR_ARGUMENT, "direction " + std::to_string(p) + " is zero");
    }
    const dustwake::VisibilitySettings& v = sim->held().visibility;
    std::optional<dustwake::ExtinctionGrid> grid;
    if (sim->dust()) grid.emplace(sim->dust()->clusters(), v.cell_m, v.extinction_efficiency);
    const std::array<double, 3> eye{eye_m[0], eye_m[1], eye_m[2]};
    for (std::size_t p = 0; p < n; ++p) {
      const double* d = directions + 3 * p;
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const std::array<double, 3> u{d[0] / len, d[1] / len, d[2] / len};
      double s_max = range_m;  // SPEC 0: the ground z = 0 ends a ray going down
      if (u[2] < 0.0) s_max = std::min(s_max, eye[2] / -u[2]);
      const double tau = grid && !grid->empty() ? grid->optical_depth(eye, u, s_max) : 0.0;
      if (optical_depth) optical_depth[p] = tau;
      if (transmittance) transmittance[p] = std::exp(-tau);
    }
  });
}

dw_status dw_sim_set_event_callback(dw_sim* sim, unsigned mask, dw_event_fn fn, void* user_data) {
  return guard(sim, "dw_sim_set_event_callback", Access::write, [&] {
    if (mask & ~unsigned(DW_EVENT_ALL))
      fail(DW_ERR_ARGUMENT, "mask = " + std::to_string(mask) +
                                " has bits outside DW_EVENT_ALL (" + std::to_string(DW_EVENT_ALL) + ")");
    sim->event_fn = fn;
    sim->event_mask = fn ? mask : 0;
    sim->event_user_data = fn ? user_data : nullptr;
  });
}

dw_status dw_sim_state_size(const dw_sim* sim, size_t* size) {
  return guard(sim, "dw_sim_state_size", Access::read, [&] {
    require_pointer(size, "size");
    *size = state_bytes(*sim).size();
  });
}

dw_status dw_sim_get_state(const dw_sim* sim, void* buffer, size_t capacity, size_t* size) {
  return guard(sim, "dw_sim_get_state", Access::read, [&] {
    require_pointer(size, "size");
    const std::string bytes = state_bytes(*sim);
    if (capacity < bytes.size()) {
      *size = bytes.size();
      fail(DW_ERR_ARGUMENT, "capacity = " + std::to_string(capacity) + " bytes is less than the " +
                                std::to_string(bytes.size()) + " bytes of the state (now in *size)");
    }
    require_pointer(buffer, "buffer");
    std::memcpy(buffer, bytes.data(), bytes.size());
    *size = bytes.size();
  });
}

dw_status dw_sim_set_state(dw_sim* sim, const void* buffer, size_t size) {
  return guard(sim, "dw_sim_set_state", Access::write, [&] {
    require_pointer(buffer, "buffer");
    try {
      load_state_bytes(*sim, std::string(static_cast<const char*>(buffer), size));
    } catch (const dustwake::StateError& e) {
      fail(DW_ERR_ARGUMENT, e.what());
    }
  });
}

dw_status dw_sim_save_checkpoint(const dw_sim* sim, const char* path) {
  return guard(sim, "dw_sim_save_checkpoint", Access::read, [&] {
    require_pointer(path, "path");
    require_parent_directory(path);
    dustwake::core::StateWriter w;
    w(sim->case_name, sim->case_text, state_bytes(*sim));
    try {
      dustwake::io::write_file_atomically(path, dustwake::core::seal("DWCK", kStateFormat, w.bytes()));
    } catch (const std::runtime_error& e) {
      fail(DW_ERR_IO, e.what());
    }
  });
}

dw_status dw_sim_create_from_checkpoint(const char* path, dw_sim** sim) {
  return create("dw_sim_create_from_checkpoint", sim, [&] {
    require_pointer(path, "path");
    const std::string file = read_file(path, "checkpoint");
    std::string name, text, state;
    StateParts parts;
    try {
      const std::string what = std::string("checkpoint '") + path + "'";
      const std::string payload =
          dustwake::core::unseal(file.data(), file.size(), "DWCK", kStateFormat, what);
      dustwake::core::StateReader r(payload.data(), payload.size(), what);
      r(name, text, state);
      r.finish();
      const std::uint64_t print = fingerprint(text);
      parts = read_state_parts(state.data(), state.size(), std::string("checkpoint '") + path + "'", &print);
    } catch (const dustwake::StateError& e) {
      fail(DW_ERR_IO, e.what());
    }
    auto s = make_sim(text, name, &parts.collectives);
    try {
      load_parts(*s, parts, std::string("checkpoint '") + path + "'");
    } catch (const dustwake::StateError& e) {
      fail(DW_ERR_IO, e.what());
    }
    return s;
  });
}

}  // extern "C"

// The C API (capi/dustwake.h): every entry point's error paths (status, message, nothing
// changed), the mapping of a caller's dt to internal steps, agreement with the C++ engine,
// independence of handles on two threads, hub and rpm driving, dust queries and events.
//
// The cases are tiny (one wake turn at 30 deg steps, 10 stations) so that each test case runs
// in a few seconds: the numbers are not converged rotor physics, only the API's behaviour.
#include <doctest/doctest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "capi_handle.hpp"
#include "dustwake.h"
#include "dustwake/case.hpp"
#include "dustwake/dust_cloud.hpp"
#include "dustwake/simulation.hpp"
#include "dustwake/version.hpp"
#include "scratch_dir.hpp"

namespace {

using dustwake::testing::Handle;
using dustwake::testing::rotor_case;
using dustwake::testing::wind_dust_case;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// A handle that is destroyed at the end of the scope.

bool contains(const char* text, const std::string& part) {
  return std::string(text).find(part) != std::string::npos;
}

double sim_time(const dw_sim* sim) {
  double t = -1.0;
  REQUIRE(dw_sim_time(sim, &t) == DW_OK);
  return t;
}

double requested_time(const dw_sim* sim) {
  double t = -1.0;
  REQUIRE(dw_sim_requested_time(sim, &t) == DW_OK);
  return t;
}

double internal_step(const dw_sim* sim) {
  double dt = -1.0;
  REQUIRE(dw_sim_internal_step(sim, &dt) == DW_OK);
  return dt;
}

double thrust(const dw_sim* sim, std::size_t rotor = 0) {
  double t = 0, q = 0, p = 0, ct = 0;
  const dw_status s = dw_sim_rotor_loads(sim, rotor, &t, &q, &p, &ct);
  INFO(dw_last_error(sim));
  REQUIRE(s == DW_OK);
  return t;
}

// What a handle produces: thrust after each of `frames` 60 Hz frames, then the velocity at
// a few points, all as exact doubles. No doctest macros (it runs on other threads too): a
// failed call ends the list with a NaN, which no comparison accepts.
std::vector<double> fingerprint(dw_sim* sim, int frames) {
  std::vector<double> out;
  for (int f = 0; f < frames; ++f) {
    double t = 0, q = 0, p = 0, ct = 0;
    if (dw_sim_step(sim, 1.0 / 60.0) != DW_OK || dw_sim_rotor_loads(sim, 0, &t, &q, &p, &ct) != DW_OK) {
      out.push_back(kNaN);
      return out;
    }
    out.push_back(t);
  }
  const double pts[] = {0.0, 0.0, 2.0, 3.0, 1.0, 0.5, -4.0, 2.0, 7.0};
  double vel[9];
  if (dw_sim_velocity(sim, 3, pts, vel) != DW_OK) vel[0] = kNaN;
  out.insert(out.end(), vel, vel + 9);
  return out;
}

}  // namespace

TEST_CASE("capi: every status has its own message and unknown values are named") {
  std::set<std::string> seen;
  int count = 0;
#define DW_TEST_STATUS_(name, value, message)                 \
  CHECK(std::string(dw_status_string(name)) == (message));   \
  CHECK(!std::string(dw_status_string(name)).empty());       \
  seen.insert(dw_status_string(name));                       \
  ++count;
  DW_STATUS_LIST(DW_TEST_STATUS_)
#undef DW_TEST_STATUS_
  CHECK(count == 11);
  CHECK(seen.size() == std::size_t(count));
  CHECK(DW_OK == 0);
  CHECK(DW_ERR_INTERNAL < 0);
  // Values inside the enum's range that name no status.
  CHECK(std::string(dw_status_string(static_cast<dw_status>(5))) == "unknown dw_status");
  CHECK(std::string(dw_status_string(static_cast<dw_status>(-15))) == "unknown dw_status");
}

TEST_CASE("capi: version macros and dw_version_number agree with the C++ library") {
  CHECK(dw_version_number() == DW_VERSION_NUMBER);
  CHECK(DW_VERSION_MAJOR == DUSTWAKE_VERSION_MAJOR);
  CHECK(DW_VERSION_MINOR == DUSTWAKE_VERSION_MINOR);
  CHECK(DW_VERSION_PATCH == DUSTWAKE_VERSION_PATCH);
  CHECK(std::string(dw_version_string()) == DUSTWAKE_VERSION_STRING);
  CHECK(DW_VERSION_NUMBER ==
        DW_VERSION_MAJOR * 10000 + DW_VERSION_MINOR * 100 + DW_VERSION_PATCH);
}

TEST_CASE("capi: create failures return a status and the thread's message names the key") {
  dw_sim* sim = reinterpret_cast<dw_sim*>(0x1);  // must be set to NULL on failure
  CHECK(dw_sim_create_from_string(nullptr, &sim) == DW_ERR_NULL);
  CHECK(sim == nullptr);
  CHECK(contains(dw_last_error(nullptr), "dw_sim_create_from_string"));
  CHECK(contains(dw_last_error(nullptr), "toml"));
  CHECK(dw_sim_create_from_string(rotor_case().c_str(), nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_create_from_file(nullptr, &sim) == DW_ERR_NULL);

  SUBCASE("a value out of range names the key, the value and the range") {
    sim = reinterpret_cast<dw_sim*>(0x1);
    std::string bad = rotor_case();
    bad.replace(bad.find("rpm = 424.0"), 11, "rpm = -5.0");
    CHECK(dw_sim_create_from_string(bad.c_str(), &sim) == DW_ERR_CASE);
    CHECK(sim == nullptr);
    const std::string msg = dw_last_error(nullptr);
    CHECK(contains(msg.c_str(), "rotor"));
    CHECK(contains(msg.c_str(), "rpm"));
    CHECK(contains(msg.c_str(), "-5"));
  }
  SUBCASE("a misspelt key is named with the nearest valid one") {
    CHECK(dw_sim_create_from_string("[wake]\nturnz = 2\n", &sim) == DW_ERR_CASE);
    CHECK(contains(dw_last_error(nullptr), "turnz"));
    CHECK(contains(dw_last_error(nullptr), "turns"));
  }
  SUBCASE("a case with nothing to simulate: no rotor and no dust") {
    for (const char* text : {"", "  \n# only a comment\n", "[run]\nseed = 3\n"}) {
      CAPTURE(text);
      CHECK(dw_sim_create_from_string(text, &sim) == DW_ERR_CASE);
      CHECK(sim == nullptr);
      CHECK(contains(dw_last_error(nullptr), "nothing to simulate"));
    }
  }
  SUBCASE("TOML syntax error") {
    CHECK(dw_sim_create_from_string("[wake\nturns = ", &sim) == DW_ERR_CASE);
    CHECK(contains(dw_last_error(nullptr), "<string>"));
  }
  SUBCASE("NaN in a case") {
    CHECK(dw_sim_create_from_string("[wake]\nturns = nan\n", &sim) == DW_ERR_CASE);
    CHECK(contains(dw_last_error(nullptr), "wake.turns"));
  }
  SUBCASE("files: missing, a directory, a bad case") {
    dustwake::testing::ScratchDir dir("dustwake_capi_");
    const std::string missing = (dir.path / "missing.toml").string();
    CHECK(dw_sim_create_from_file(missing.c_str(), &sim) == DW_ERR_IO);
    CHECK(contains(dw_last_error(nullptr), "missing.toml"));
    CHECK(dw_sim_create_from_file(dir.path.string().c_str(), &sim) == DW_ERR_IO);
    CHECK(contains(dw_last_error(nullptr), "directory"));
    const std::string bad = (dir.path / "bad.toml").string();
    std::ofstream(bad) << "[air]\ndensity_kg_m3 = 0.0\n";
    CHECK(dw_sim_create_from_file(bad.c_str(), &sim) == DW_ERR_CASE);
    CHECK(contains(dw_last_error(nullptr), "air.density_kg_m3"));
    CHECK(contains(dw_last_error(nullptr), "bad.toml"));
    CHECK(sim == nullptr);
  }
  // A failure on one thread does not show on another.
  std::string other = "unset";
  std::thread([&other] { other = dw_last_error(nullptr); }).join();
  CHECK(other.empty());
}

TEST_CASE("capi: a file and the same text make the same simulation") {
  dustwake::testing::ScratchDir dir("dustwake_capi_");
  const std::string path = (dir.path / "case.toml").string();
  std::ofstream(path) << rotor_case();
  dw_sim* from_file = nullptr;
  REQUIRE(dw_sim_create_from_file(path.c_str(), &from_file) == DW_OK);
  Handle from_text(rotor_case());
  CHECK(fingerprint(from_file, 2) == fingerprint(from_text, 2));
  CHECK(dw_sim_destroy(from_file) == DW_OK);
}

TEST_CASE("capi: a NULL handle is an error for every entry point and destroy(NULL) is a no-op") {
  double d = 0, d3[3] = {0, 0, 1};
  size_t n = 0;
  int64_t i64 = 0;
  int state = 0;
  CHECK(dw_sim_destroy(nullptr) == DW_OK);
  CHECK(dw_sim_step(nullptr, 0.01) == DW_ERR_NULL);
  CHECK(contains(dw_last_error(nullptr), "dw_sim_step: sim is NULL"));
  CHECK(dw_sim_advance_to(nullptr, 0.01) == DW_ERR_NULL);
  CHECK(dw_sim_time(nullptr, &d) == DW_ERR_NULL);
  CHECK(dw_sim_requested_time(nullptr, &d) == DW_ERR_NULL);
  CHECK(dw_sim_internal_step(nullptr, &d) == DW_ERR_NULL);
  CHECK(dw_sim_rotor_count(nullptr, &n) == DW_ERR_NULL);
  CHECK(dw_sim_rotor_loads(nullptr, 0, &d, &d, &d, &d) == DW_ERR_NULL);
  CHECK(dw_sim_set_collective(nullptr, 0, 5.0) == DW_ERR_NULL);
  CHECK(dw_sim_collective(nullptr, 0, &d) == DW_ERR_NULL);
  CHECK(dw_sim_set_hub_motion(nullptr, 0, d3, d3) == DW_ERR_NULL);
  CHECK(dw_sim_hub_motion(nullptr, 0, d3, d3) == DW_ERR_NULL);
  CHECK(dw_sim_set_rpm(nullptr, 0, 400.0) == DW_ERR_NULL);
  CHECK(dw_sim_rpm(nullptr, 0, &d) == DW_ERR_NULL);
  CHECK(dw_sim_set_cyclic(nullptr, 0, 0.0, 0.0) == DW_ERR_NULL);
  CHECK(dw_sim_cyclic(nullptr, 0, &d, &d) == DW_ERR_NULL);
  CHECK(dw_sim_velocity(nullptr, 1, d3, d3) == DW_ERR_NULL);
  CHECK(dw_sim_cluster_count(nullptr, &n) == DW_ERR_NULL);
  CHECK(dw_sim_export_clusters(nullptr, 1, &d, &d, &d, &d, &d, &d, &d, &d, &state) == DW_ERR_NULL);
  CHECK(dw_sim_ledger(nullptr, &d, &d, &d, &d) == DW_ERR_NULL);
  CHECK(dw_sim_event_counts(nullptr, &i64, &i64, &i64) == DW_ERR_NULL);
  CHECK(dw_sim_dust_concentration(nullptr, 1.0, 1, d3, &d) == DW_ERR_NULL);
  CHECK(dw_sim_event_count(nullptr, DW_EVENT_IMPACT, &i64) == DW_ERR_NULL);
  CHECK(dw_sim_line_of_sight(nullptr, d3, 1, d3, 10.0, &d, &d) == DW_ERR_NULL);
  CHECK(contains(dw_last_error(nullptr), "dw_sim_line_of_sight: sim is NULL"));
  CHECK(dw_sim_set_event_callback(nullptr, DW_EVENT_ALL, nullptr, nullptr) == DW_ERR_NULL);
  CHECK(contains(dw_last_error(nullptr), "dw_sim_set_event_callback"));
}

TEST_CASE("capi: bad arguments return an error with a message and change nothing") {
  Handle clean(rotor_case());
  Handle abused(rotor_case());
  dw_sim* s = abused;
  double d = 0, pos[3] = {0, 0, 4.912}, vel[3] = {0, 0, 0};
  size_t n = 0;
  int64_t i64 = 0;
  const double pt[3] = {1.0, 0.0, 2.0};
  double out[3] = {7, 7, 7};

  // Before the first step there are no loads: a call out of order.
  CHECK(dw_sim_rotor_loads(s, 0, &d, &d, &d, &d) == DW_ERR_STATE);
  CHECK(contains(dw_last_error(s), "first internal step"));

  CHECK(dw_sim_step(s, kNaN) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "dt_s"));
  CHECK(dw_sim_step(s, kInf) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_step(s, 0.0) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "must be > 0"));
  CHECK(dw_sim_step(s, -0.01) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_advance_to(s, -1.0) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_advance_to(s, kNaN) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_advance_to(s, 1e30) == DW_ERR_ARGUMENT);  // 1e31 steps: a unit mistake
  CHECK(contains(dw_last_error(s), "at most 1e8"));
  CHECK(dw_sim_time(s, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_requested_time(s, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_internal_step(s, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_rotor_count(s, nullptr) == DW_ERR_NULL);

  CHECK(dw_sim_rotor_loads(s, 1, &d, &d, &d, &d) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "rotor = 1 is out of range"));
  CHECK(dw_sim_rotor_loads(s, 0, nullptr, &d, &d, &d) == DW_ERR_NULL);
  CHECK(dw_sim_rotor_loads(s, 0, &d, &d, &d, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_set_collective(s, 0, kNaN) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_collective(s, 0, 41.0) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "[-20, 40]"));
  CHECK(dw_sim_set_collective(s, 0, -20.5) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_collective(s, 3, 5.0) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_collective(s, 0, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_collective(s, 9, &d) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_rpm(s, 0, 0.0) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_rpm(s, 0, -424.0) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_rpm(s, 0, kInf) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_rpm(s, 0, 2e5) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_rpm(s, 1, 400.0) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_rpm(s, 0, nullptr) == DW_ERR_NULL);

  CHECK(dw_sim_set_hub_motion(s, 0, nullptr, vel) == DW_ERR_NULL);
  CHECK(dw_sim_set_hub_motion(s, 0, pos, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_set_hub_motion(s, 1, pos, vel) == DW_ERR_ARGUMENT);
  double bad_pos[3] = {0, kNaN, 4.9};
  CHECK(dw_sim_set_hub_motion(s, 0, bad_pos, vel) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "position_m[1]"));
  double low_pos[3] = {0, 0, 0.0};
  CHECK(dw_sim_set_hub_motion(s, 0, low_pos, vel) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "above the ground"));
  double fast[3] = {0, 0, -1500.0};
  CHECK(dw_sim_set_hub_motion(s, 0, pos, fast) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "velocity_mps[2]"));
  CHECK(dw_sim_hub_motion(s, 0, nullptr, vel) == DW_ERR_NULL);

  CHECK(dw_sim_velocity(s, 1, nullptr, out) == DW_ERR_NULL);
  CHECK(dw_sim_velocity(s, 1, pt, nullptr) == DW_ERR_NULL);
  const double nan_pt[3] = {1.0, kNaN, 2.0};
  CHECK(dw_sim_velocity(s, 1, nan_pt, out) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "xyz[1]"));
  CHECK(out[0] == 7.0);  // nothing written
  CHECK(dw_sim_velocity(s, std::numeric_limits<size_t>::max(), pt, out) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_velocity(s, 0, nullptr, nullptr) == DW_OK);  // nothing asked, nothing needed

  CHECK(dw_sim_cluster_count(s, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_ledger(s, &d, nullptr, &d, &d) == DW_ERR_NULL);
  CHECK(dw_sim_event_counts(s, &i64, &i64, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_dust_concentration(s, 0.0, 1, pt, &d) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_dust_concentration(s, kNaN, 1, pt, &d) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_dust_concentration(s, 2e4, 1, pt, &d) == DW_ERR_ARGUMENT);
  const double under[3] = {1.0, 0.0, -0.1};
  CHECK(dw_sim_dust_concentration(s, 1.0, 1, under, &d) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "below the ground"));
  CHECK(dw_sim_dust_concentration(s, 1.0, 1, nullptr, &d) == DW_ERR_NULL);
  CHECK(dw_sim_dust_concentration(s, 1.0, std::numeric_limits<size_t>::max(), pt, &d) ==
        DW_ERR_ARGUMENT);
  CHECK(dw_sim_event_count(s, 0, &i64) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_event_count(s, DW_EVENT_ALL, &i64) == DW_ERR_ARGUMENT);  // a mask, not one kind
  CHECK(contains(dw_last_error(s), "not one event kind"));

  const double nan_eye[3] = {0.0, 0.0, kNaN};
  CHECK(dw_sim_line_of_sight(s, nan_eye, 1, pt, 10.0, &d, &d) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "eye_m[2]"));
  const double inf_direction[3] = {-kInf, 0.0, 0.0};
  CHECK(dw_sim_line_of_sight(s, pt, 1, inf_direction, 10.0, &d, &d) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "directions[0]"));
  CHECK(dw_sim_line_of_sight(s, pt, 1, pt, kNaN, &d, &d) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "range_m"));
  CHECK(dw_sim_line_of_sight(s, pt, 1, pt, 2e5, &d, &d) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_line_of_sight(s, pt, 1, pt, -1.0, &d, &d) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_line_of_sight(s, pt, std::numeric_limits<size_t>::max(), pt, 10.0, &d, &d) ==
        DW_ERR_ARGUMENT);
  CHECK(dw_sim_line_of_sight(s, pt, 1, nullptr, 10.0, &d, &d) == DW_ERR_NULL);

  CHECK(dw_sim_step(s, -kInf) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_advance_to(s, kInf) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_rpm(s, 0, kNaN) == DW_ERR_ARGUMENT);
  double inf_vel[3] = {kInf, 0, 0};
  CHECK(dw_sim_set_hub_motion(s, 0, pos, inf_vel) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(s), "velocity_mps[0]"));
  CHECK(dw_sim_set_event_callback(s, 128, nullptr, nullptr) == DW_ERR_ARGUMENT);

  // None of it changed the handle: it steps exactly as one that never saw a bad call.
  CHECK(dw_sim_rotor_count(s, &n) == DW_OK);
  CHECK(n == 1);
  CHECK(sim_time(s) == 0.0);
  CHECK(requested_time(s) == 0.0);
  CHECK(dw_sim_collective(s, 0, &d) == DW_OK);
  CHECK(d == 7.0);
  CHECK(dw_sim_rpm(s, 0, &d) == DW_OK);
  CHECK(d == 424.0);
  CHECK(dw_sim_hub_motion(s, 0, pos, vel) == DW_OK);
  CHECK(pos[2] == 4.912);
  CHECK(vel[2] == 0.0);
  CHECK(fingerprint(s, 3) == fingerprint(clean, 3));
  // The last failure's message stays until the next failure.
  CHECK(contains(dw_last_error(s), "dw_sim_set_event_callback"));
}

TEST_CASE("capi: a caller's dt maps to whole internal steps with the remainder carried") {
  Handle sim(rotor_case());
  const double dt = internal_step(sim);
  CHECK(dt == doctest::Approx(30.0 * kPi / 180.0 / (424.0 * 2.0 * kPi / 60.0)).epsilon(1e-12));
  const double frame = 1.0 / 60.0;
  double previous = 0.0;
  for (int f = 1; f <= 12; ++f) {
    REQUIRE(dw_sim_step(sim, frame) == DW_OK);
    const double t = sim_time(sim), req = requested_time(sim);
    CHECK(req == doctest::Approx(f * frame).epsilon(1e-12));
    // dw_sim_time() is a whole number of internal steps, and the last step not taken would
    // have ended after the requested time.
    const double k = std::round(t / dt);
    CHECK(t == doctest::Approx(k * dt).epsilon(1e-12));
    CHECK(t <= req + 1e-9);
    CHECK(t + dt > req + 1e-9);
    CHECK(t >= previous);
    previous = t;
  }
  // A target that is a whole number of steps away is reached exactly, not one step short.
  const double t0 = sim_time(sim);
  REQUIRE(dw_sim_advance_to(sim, t0 + 3.0 * dt) == DW_OK);
  CHECK(sim_time(sim) == doctest::Approx(t0 + 3.0 * dt).epsilon(1e-13));
  // The same target again is allowed and takes no step, and so is one a rounding error
  // behind; a real step back is refused.
  const double req = requested_time(sim);
  REQUIRE(dw_sim_advance_to(sim, req) == DW_OK);
  CHECK(sim_time(sim) == doctest::Approx(t0 + 3.0 * dt).epsilon(1e-13));
  REQUIRE(dw_sim_advance_to(sim, req - 1e-12) == DW_OK);
  CHECK(requested_time(sim) == req);
  CHECK(dw_sim_advance_to(sim, req - 1e-6) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(sim), "time only goes forward"));
  // Less than a step: nothing moves but the requested time.
  REQUIRE(dw_sim_step(sim, 0.25 * dt) == DW_OK);
  CHECK(sim_time(sim) == doctest::Approx(t0 + 3.0 * dt).epsilon(1e-13));
  CHECK(requested_time(sim) == doctest::Approx(t0 + 3.25 * dt).epsilon(1e-13));
}

TEST_CASE("capi: loads and velocities equal the C++ engine's at the same steps") {
  const std::string text = rotor_case("[dust]\ndiameter_um = 100\n[dust.bed]\nsize_m = 20.0\n"
                                      "particles = 100\n");
  Handle c_sim(text);
  const dustwake::Case c = dustwake::parse_case(text);
  // The C++ Simulation sets run.threads for this thread for good; the test gives it back.
  const int host_threads = omp_get_max_threads();
  dustwake::Simulation cpp(c);
  dustwake::DustCloud dust(c);
  const double dt = internal_step(c_sim);
  REQUIRE(dt == cpp.dt());
  const auto air = [&cpp](const double* p, std::size_t k, double* v) { cpp.velocity(p, k, v); };
  for (int k = 0; k < 5; ++k) {
    dust.step(cpp.dt(), air);
    cpp.step();
  }
  REQUIRE(dw_sim_advance_to(c_sim, 5.0 * dt) == DW_OK);
  REQUIRE(sim_time(c_sim) == cpp.time());
  double t = 0, q = 0, p = 0, ct = 0;
  REQUIRE(dw_sim_rotor_loads(c_sim, 0, &t, &q, &p, &ct) == DW_OK);
  const dustwake::RotorResult r = cpp.rotor_results().front();
  CHECK(t == r.thrust_N);
  CHECK(q == r.torque_Nm);
  CHECK(p == r.power_W);
  CHECK(ct == r.CT);
  CHECK(t > 1e4);  // a lifting rotor, not zeros

  std::vector<double> pts;
  for (int i = 0; i < 20; ++i) pts.insert(pts.end(), {0.4 * i - 4.0, 0.3 * i, 0.1 + 0.3 * i});
  std::vector<double> from_c(pts.size()), from_cpp(pts.size());
  REQUIRE(dw_sim_velocity(c_sim, 20, pts.data(), from_c.data()) == DW_OK);
  cpp.velocity(pts.data(), 20, from_cpp.data());
  CHECK(from_c == from_cpp);

  size_t n = 0;
  REQUIRE(dw_sim_cluster_count(c_sim, &n) == DW_OK);
  REQUIRE(n == dust.clusters().size());
  std::vector<double> z(n), w(n);
  REQUIRE(dw_sim_export_clusters(c_sim, n, nullptr, nullptr, z.data(), nullptr, nullptr, w.data(),
                                 nullptr, nullptr, nullptr) == DW_OK);
  CHECK(z == dust.clusters().z);
  CHECK(w == dust.clusters().vz);
  omp_set_num_threads(host_threads);
}

TEST_CASE("capi: two handles stepping on two threads give the sequential results") {
  // Different collectives, so that a mix-up between the handles would show.
  std::string a_text = rotor_case(), b_text = rotor_case();
  b_text.replace(b_text.find("collective_deg = 7.0"), 20, "collective_deg = 9.0");
  const int host_threads = omp_get_max_threads();
  std::vector<double> a_seq, b_seq, a_par, b_par;
  {
    Handle a(a_text), b(b_text);
    a_seq = fingerprint(a, 6);
    b_seq = fingerprint(b, 6);
  }
  {
    Handle a(a_text), b(b_text);
    std::thread ta([&] { a_par = fingerprint(a, 6); });
    std::thread tb([&] { b_par = fingerprint(b, 6); });
    ta.join();
    tb.join();
  }
  CHECK(a_par == a_seq);
  CHECK(b_par == b_seq);
  CHECK(a_seq != b_seq);
  // run.threads = 1 held only inside the calls: the host's OpenMP setting is untouched.
  CHECK(omp_get_max_threads() == host_threads);
}

TEST_CASE("capi: flying the hub equals a case with that hub velocity and stops at the ground") {
  // An impulsive start: the prescribed start wake is laid out along the hub's past path,
  // which differs between the two (the case's hub has always moved).
  std::string still = rotor_case();
  still.replace(still.find("turns = 1.0"), 11, "turns = 1.0\nstart = \"impulsive\"");
  std::string moving = still;
  moving.replace(moving.find("hub_m = [0.0, 0.0, 4.912]"), 25,
                 "hub_m = [0.0, 0.0, 4.912]\nhub_velocity_mps = [1.0, 0.0, -2.0]");
  Handle from_case(moving);
  Handle flown(still);
  const double pos[3] = {0.0, 0.0, 4.912}, vel[3] = {1.0, 0.0, -2.0};
  REQUIRE(dw_sim_set_hub_motion(flown, 0, pos, vel) == DW_OK);
  CHECK(fingerprint(flown, 4) == fingerprint(from_case, 4));

  // The getter reports the hub at the requested time.
  double p[3], v[3];
  REQUIRE(dw_sim_hub_motion(flown, 0, p, v) == DW_OK);
  const double t = requested_time(flown);
  CHECK(p[0] == doctest::Approx(1.0 * t));
  CHECK(p[2] == doctest::Approx(4.912 - 2.0 * t));
  CHECK(v[2] == -2.0);

  // Set from a frame time that is not a whole number of steps: the hub passes through the
  // given position at the requested time.
  const double here[3] = {2.0, 1.0, 3.0}, descend[3] = {0.0, 0.0, -10.0};
  REQUIRE(dw_sim_set_hub_motion(flown, 0, here, descend) == DW_OK);
  REQUIRE(dw_sim_hub_motion(flown, 0, p, v) == DW_OK);
  CHECK(p[0] == 2.0);
  CHECK(p[2] == doctest::Approx(3.0).epsilon(1e-14));

  // At 10 m/s down from 3 m the hub reaches the ground at 0.3 s: an advance past that is
  // refused before any step, with nothing changed.
  const double before = sim_time(flown), req = requested_time(flown);
  CHECK(dw_sim_advance_to(flown, req + 0.5) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(flown), "ground"));
  // The message names the first step that would start below the ground, not the last.
  const std::string message = dw_last_error(flown);
  const auto at = message.find("z = ");
  REQUIRE(at != std::string::npos);
  const double z = std::stod(message.substr(at + 4));
  CHECK(z <= 0.0);
  CHECK(z > -10.0 * internal_step(flown));
  CHECK(sim_time(flown) == before);
  CHECK(requested_time(flown) == req);
  CHECK(dw_sim_advance_to(flown, req + 0.1) == DW_OK);
}

TEST_CASE("capi: rpm changes the internal step and the loads and keeps the azimuth going") {
  Handle sim(rotor_case());
  Handle same(rotor_case());
  REQUIRE(dw_sim_step(sim, 0.05) == DW_OK);
  REQUIRE(dw_sim_step(same, 0.05) == DW_OK);
  // The same speed again: only rounding in the azimuth's new reference.
  REQUIRE(dw_sim_set_rpm(same, 0, 424.0) == DW_OK);
  REQUIRE(dw_sim_step(same, 0.05) == DW_OK);
  REQUIRE(dw_sim_step(sim, 0.05) == DW_OK);
  CHECK(thrust(same) == doctest::Approx(thrust(sim)).epsilon(1e-9));

  const double dt0 = internal_step(sim);
  REQUIRE(dw_sim_set_rpm(sim, 0, 300.0) == DW_OK);
  double rpm = 0;
  REQUIRE(dw_sim_rpm(sim, 0, &rpm) == DW_OK);
  CHECK(rpm == 300.0);
  CHECK(internal_step(sim) == doctest::Approx(dt0 * 424.0 / 300.0).epsilon(1e-12));
  const double t0 = sim_time(sim);
  REQUIRE(dw_sim_step(sim, 0.2) == DW_OK);
  CHECK(sim_time(sim) > t0);
  // At 300 rpm and the same collective the thrust falls, roughly with Omega^2.
  const double slow = thrust(sim), fast = thrust(same);
  CHECK(slow < 0.75 * fast);
  CHECK(slow > 0.3 * fast);
}

TEST_CASE("capi: the collective after creation is the case's and a higher one lifts more") {
  Handle low(rotor_case()), high(rotor_case());
  double deg = 0;
  REQUIRE(dw_sim_collective(high, 0, &deg) == DW_OK);
  CHECK(deg == 7.0);
  REQUIRE(dw_sim_set_collective(high, 0, 9.0) == DW_OK);
  REQUIRE(dw_sim_collective(high, 0, &deg) == DW_OK);
  CHECK(deg == doctest::Approx(9.0).epsilon(1e-14));
  REQUIRE(dw_sim_step(low, 0.05) == DW_OK);
  REQUIRE(dw_sim_step(high, 0.05) == DW_OK);
  CHECK(thrust(high) > 1.1 * thrust(low));
}

TEST_CASE("capi: a rotor with trim_thrust_N is trimmed out of ground effect at creation") {
  std::string text = rotor_case();
  text.replace(text.find("collective_deg = 7.0"), 20, "trim_thrust_N = 20000.0");
  Handle sim(text);
  double deg = 0;
  REQUIRE(dw_sim_collective(sim, 0, &deg) == DW_OK);
  const std::vector<double> expected =
      dustwake::trim_collectives_out_of_ground_effect(dustwake::parse_case(text));
  CHECK(deg == expected.front());
  CHECK(deg > 3.0);
  CHECK(deg < 12.0);
}

TEST_CASE("capi: a thrust the rotor cannot reach is a case error from the trim, not an internal error") {
  // Regression (fuzzing, tests/fuzz/regression/trim_unreachable_thrust.toml): at 7 rpm the
  // first collective estimate ran off to thousands of degrees and the wake integration
  // failed, which came out as DW_ERR_INTERNAL.
  const std::string slow =
      "[run]\nthreads = 1\n[[rotor]]\nblades = 2\nradius_m = 2.0\nchord_m = 0.15\nrpm = 7.0\n"
      "hub_m = [0.0, 0.0, 4.0]\ntrim_thrust_N = 2000.0\nstations = 10\n"
      "[rotor.airfoil]\ncl_max = 0.4\n[wake]\nazimuth_step_deg = 45.0\nturns = 0.25\n";
  dw_sim* sim = reinterpret_cast<dw_sim*>(0x1);
  CHECK(dw_sim_create_from_string(slow.c_str(), &sim) == DW_ERR_CASE);
  CHECK(sim == nullptr);
  CHECK(contains(dw_last_error(nullptr), "dw_sim_create_from_string: trim: "));
}

TEST_CASE("capi: a case without dust has no clusters and a zero ledger") {
  Handle sim(rotor_case());
  size_t n = 9;
  REQUIRE(dw_sim_cluster_count(sim, &n) == DW_OK);
  CHECK(n == 0);
  REQUIRE(dw_sim_export_clusters(sim, 0, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr,
                                 nullptr, nullptr, nullptr) == DW_OK);
  double a = 1, b = 1, c = 1, d = 1;
  REQUIRE(dw_sim_ledger(sim, &a, &b, &c, &d) == DW_OK);
  CHECK(a + b + c + d == 0.0);
  int64_t e = 1, f = 1, g = 1;
  REQUIRE(dw_sim_event_counts(sim, &e, &f, &g) == DW_OK);
  CHECK(e + f + g == 0);
  const double pt[3] = {0, 0, 1};
  double conc = 1;
  REQUIRE(dw_sim_dust_concentration(sim, 1.0, 1, pt, &conc) == DW_OK);
  CHECK(conc == 0.0);
}

TEST_CASE("capi: clusters export into caller arrays and the ledger balances") {
  Handle sim(wind_dust_case());
  size_t n = 0;
  REQUIRE(dw_sim_cluster_count(sim, &n) == DW_OK);
  REQUIRE(n == 51);  // 50 bed clusters and the placed one
  std::vector<double> x(n, -7), z(n, -7), diameter(n, -7), weight(n, -7);
  std::vector<int> state(n, -7);
  // Too small: nothing written.
  CHECK(dw_sim_export_clusters(sim, n - 1, x.data(), nullptr, z.data(), nullptr, nullptr,
                               nullptr, diameter.data(), weight.data(), state.data()) ==
        DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(sim), "capacity = 50"));
  CHECK(x[0] == -7.0);
  CHECK(state[0] == -7);
  REQUIRE(dw_sim_export_clusters(sim, n, x.data(), nullptr, z.data(), nullptr, nullptr, nullptr,
                                 diameter.data(), weight.data(), state.data()) == DW_OK);
  int bed = 0, airborne = 0;
  for (size_t i = 0; i < n; ++i) {
    CHECK(std::abs(x[i]) <= 0.5);
    bed += state[i] == DW_CLUSTER_BED;
    airborne += state[i] == DW_CLUSTER_AIRBORNE;
  }
  CHECK(bed == 50);
  CHECK(airborne == 1);
  CHECK(diameter[50] == doctest::Approx(1e-3).scale(0.0));
  CHECK(z[50] == 0.3);
  CHECK(weight[50] == 1.0);

  double initial = 0, resting = 0, mobilised = 0, exited = 0;
  REQUIRE(dw_sim_ledger(sim, &initial, &resting, &mobilised, &exited) == DW_OK);
  const double grain100 = 2650.0 * kPi * 1e-12 / 6.0, grain1000 = 2650.0 * kPi * 1e-9 / 6.0;
  CHECK(initial == doctest::Approx(50 * grain100 + grain1000).epsilon(1e-12));
  CHECK(mobilised == doctest::Approx(grain1000).epsilon(1e-12));
  for (int f = 0; f < 12; ++f) REQUIRE(dw_sim_step(sim, 1.0 / 60.0) == DW_OK);
  REQUIRE(dw_sim_ledger(sim, &initial, &resting, &mobilised, &exited) == DW_OK);
  CHECK(exited > 0.0);  // the wind carries lifted grains out of the 2 m domain
  CHECK(resting + mobilised + exited == doctest::Approx(initial).epsilon(1e-12));
  int64_t lifted = 0, deposited = 0, exits = 0;
  REQUIRE(dw_sim_event_counts(sim, &lifted, &deposited, &exits) == DW_OK);
  CHECK(lifted > 0);
  CHECK(deposited >= 1);  // the falling 1 mm grain
  CHECK(exits > 0);
}

TEST_CASE("capi: dust concentration is the mass in the sphere over its volume above the ground") {
  // Two airborne grains, no wind, no rotor; gravity off so that they stay where they are for
  // this check before any step.
  const std::string text =
      "[dust]\ndiameter_um = 100\n"
      "[[dust.cluster]]\nposition_m = [0.0, 0.0, 2.0]\nweight = 1000.0\n"
      "[[dust.cluster]]\nposition_m = [0.5, 0.0, 2.0]\nweight = 3000.0\n"
      "[[dust.cluster]]\nposition_m = [5.0, 0.0, 0.0]\nweight = 9000.0\n";  // on the ground
  Handle sim(text);
  const double grain = 2650.0 * kPi * 1e-12 / 6.0;
  const double pts[] = {0.0, 0.0, 2.0,    // both airborne grains within 1 m
                        0.0, 0.0, 0.0,    // 2 m away: inside a 3 m sphere cut by the ground
                        20.0, 0.0, 5.0,   // nothing near
                        5.0, 0.0, 0.5};   // the resting grain is ground, not air
  double c[4] = {-1, -1, -1, -1};
  REQUIRE(dw_sim_dust_concentration(sim, 1.0, 4, pts, c) == DW_OK);
  CHECK(c[0] == doctest::Approx(4000.0 * grain / (4.0 / 3.0 * kPi)).epsilon(1e-12));
  CHECK(c[1] == 0.0);  // 2 m is outside the 1 m sphere
  CHECK(c[2] == 0.0);
  CHECK(c[3] == 0.0);
  REQUIRE(dw_sim_dust_concentration(sim, 3.0, 2, pts, c) == DW_OK);
  // Centred on the ground: half the sphere is air.
  CHECK(c[1] == doctest::Approx(4000.0 * grain / (2.0 / 3.0 * kPi * 27.0)).epsilon(1e-12));
  // Centred at z = 2 with r = 3: the sphere minus its 1 m cap below the ground.
  const double cap = kPi * 1.0 * (3.0 * 3.0 - 1.0) / 3.0;
  CHECK(c[0] == doctest::Approx(4000.0 * grain / (4.0 / 3.0 * kPi * 27.0 - cap)).epsilon(1e-12));
}

namespace {

struct EventLog {
  dw_sim* sim = nullptr;
  int64_t counts[3] = {0, 0, 0};  // entrainment, deposition, exit
  int calls = 0;
  int stop_at_call = -1;          // return non-zero at this call
  bool kinds_ordered = true;
  int last_kind = 0;
  double last_time = -1.0;
  dw_status step_inside = DW_OK, destroy_inside = DW_OK, query_inside = DW_ERR_INTERNAL;
  double time_inside = -1.0;
};

int log_event(int kind, int64_t count, double time_s, void* user_data) {
  EventLog& log = *static_cast<EventLog*>(user_data);
  if (time_s == log.last_time && kind <= log.last_kind) log.kinds_ordered = false;
  log.last_kind = kind;
  log.last_time = time_s;
  if (kind == DW_EVENT_ENTRAINMENT || kind == DW_EVENT_DEPOSITION || kind == DW_EVENT_EXIT)
    log.counts[kind == DW_EVENT_ENTRAINMENT ? 0 : kind == DW_EVENT_DEPOSITION ? 1 : 2] += count;
  ++log.calls;
  if (log.sim) {
    // Queries are allowed; anything that changes the handle is refused.
    log.query_inside = dw_sim_time(log.sim, &log.time_inside);
    log.step_inside = dw_sim_step(log.sim, 0.01);
    log.destroy_inside = dw_sim_destroy(log.sim);
  }
  return log.calls == log.stop_at_call ? 1 : 0;
}

}  // namespace

TEST_CASE("capi: event callbacks report each kind's count per step and may stop the advance") {
  SUBCASE("every kind: the counts add up to the counters") {
    Handle sim(wind_dust_case());
    EventLog log;
    REQUIRE(dw_sim_set_event_callback(sim, DW_EVENT_ALL, log_event, &log) == DW_OK);
    for (int f = 0; f < 12; ++f) REQUIRE(dw_sim_step(sim, 1.0 / 60.0) == DW_OK);
    int64_t e = 0, d = 0, x = 0;
    REQUIRE(dw_sim_event_counts(sim, &e, &d, &x) == DW_OK);
    CHECK(e > 0);
    CHECK(x > 0);
    CHECK(log.counts[0] == e);
    CHECK(log.counts[1] == d);
    CHECK(log.counts[2] == x);
    CHECK(log.kinds_ordered);
  }
  SUBCASE("the mask filters the kinds and NULL removes the callback") {
    Handle sim(wind_dust_case());
    EventLog log;
    REQUIRE(dw_sim_set_event_callback(sim, DW_EVENT_EXIT, log_event, &log) == DW_OK);
    for (int f = 0; f < 3; ++f) REQUIRE(dw_sim_step(sim, 1.0 / 60.0) == DW_OK);
    CHECK(log.counts[0] == 0);
    CHECK(log.counts[1] == 0);
    const int calls = log.calls;
    REQUIRE(dw_sim_set_event_callback(sim, DW_EVENT_ALL, nullptr, &log) == DW_OK);
    for (int f = 0; f < 3; ++f) REQUIRE(dw_sim_step(sim, 1.0 / 60.0) == DW_OK);
    CHECK(log.calls == calls);
  }
  SUBCASE("a non-zero return stops after that step") {
    Handle sim(wind_dust_case());
    EventLog log;
    log.stop_at_call = 1;
    REQUIRE(dw_sim_set_event_callback(sim, DW_EVENT_ENTRAINMENT, log_event, &log) == DW_OK);
    CHECK(dw_sim_advance_to(sim, 0.1) == DW_ERR_STOPPED_BY_CALLBACK);
    CHECK(contains(dw_last_error(sim), "callback"));
    // The first step lifts grains: the advance stopped there, 0.01 s in, and the caller's
    // clock was set back to the state's time.
    CHECK(sim_time(sim) == doctest::Approx(internal_step(sim)));
    CHECK(requested_time(sim) == sim_time(sim));
    CHECK(log.calls == 1);
    // The handle goes on.
    CHECK(dw_sim_advance_to(sim, 0.05) == DW_OK);
  }
  SUBCASE("a callback may query its handle but not step or destroy it") {
    Handle sim(wind_dust_case());
    EventLog log;
    log.sim = sim;
    REQUIRE(dw_sim_set_event_callback(sim, DW_EVENT_ENTRAINMENT, log_event, &log) == DW_OK);
    REQUIRE(dw_sim_step(sim, 0.01) == DW_OK);
    REQUIRE(log.calls >= 1);
    CHECK(log.query_inside == DW_OK);
    CHECK(log.time_inside == doctest::Approx(0.01).scale(0.0));
    CHECK(log.step_inside == DW_ERR_STATE);
    CHECK(log.destroy_inside == DW_ERR_STATE);
    CHECK(contains(dw_last_error(sim), "dw_sim_destroy"));
    // Outside the callback everything works again.
    REQUIRE(dw_sim_set_event_callback(sim, 0, nullptr, nullptr) == DW_OK);
    CHECK(dw_sim_step(sim, 0.01) == DW_OK);
  }
}

namespace {

struct KindSums {
  int64_t by_bit[7] = {0, 0, 0, 0, 0, 0, 0};
};

int sum_kinds(int kind, int64_t count, double, void* user_data) {
  auto& s = *static_cast<KindSums*>(user_data);
  for (int b = 0; b < 7; ++b)
    if (kind == (1 << b)) s.by_bit[b] += count;
  return 0;
}

}  // namespace

TEST_CASE("capi: bombardment events reach the callbacks and dw_sim_event_count of each kind") {
  // A 20 m/s wind over a 100 um bed blowing down a little: grains lift, hop, impact and eject.
  Handle sim("[air]\nwind_mps = [20.0, 0.0, -1.0]\n"
             "[dust]\ndiameter_um = 100\ndomain_half_width_m = 50.0\n"
             "[dust.bed]\nsize_m = 4.0\nparticles = 500\n"
             "[dust.bombardment]\nmode = \"particle\"\n");
  KindSums sums;
  REQUIRE(dw_sim_set_event_callback(sim, DW_EVENT_ALL, sum_kinds, &sums) == DW_OK);
  for (int f = 0; f < 12; ++f) REQUIRE(dw_sim_step(sim, 1.0 / 60.0) == DW_OK);
  for (int b = 0; b < 7; ++b) {
    CAPTURE(b);
    int64_t n = -1;
    REQUIRE(dw_sim_event_count(sim, 1 << b, &n) == DW_OK);
    CHECK(n == sums.by_bit[b]);
  }
  int64_t lifted = 0, deposited = 0, exits = 0;
  REQUIRE(dw_sim_event_counts(sim, &lifted, &deposited, &exits) == DW_OK);
  CHECK(lifted == sums.by_bit[0]);
  CHECK(deposited == sums.by_bit[1]);
  CHECK(exits == sums.by_bit[2]);
  MESSAGE("impacts " << sums.by_bit[3] << ", rebounds " << sums.by_bit[4] << ", ejections "
                     << sums.by_bit[5]);
  CHECK(sums.by_bit[3] > 0);
  CHECK(sums.by_bit[5] > 0);
  double initial = 0, resting = 0, mobilised = 0, exited = 0;
  REQUIRE(dw_sim_ledger(sim, &initial, &resting, &mobilised, &exited) == DW_OK);
  CHECK(resting + mobilised + exited == doctest::Approx(initial).epsilon(1e-12));
  int64_t n = 0;
  CHECK(dw_sim_event_count(sim, 3, &n) == DW_ERR_ARGUMENT);
  CHECK(std::string(dw_last_error(sim)).rfind("dw_sim_event_count: kind = 3 ", 0) == 0);  // once
  CHECK(dw_sim_event_count(sim, DW_EVENT_IMPACT, nullptr) == DW_ERR_NULL);
}

TEST_CASE("capi: line of sight gives Beer-Lambert through a box of clusters and ends at the ground") {
  // 4 x 4 x 4 airborne clusters at the centres of the 0.5 m cells of the box x, y in [0, 2],
  // z in [1, 3]: sigma = w Q_ext pi d^2 / 4 / h^3 in the box (SPEC 6a), zero outside.
  const double w = 1e6, d = 100e-6, h = 0.5, q = 2.0;
  std::ostringstream toml;
  toml << "[dust]\ndiameter_um = 100\n";
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        toml << "[[dust.cluster]]\nposition_m = [" << 0.25 + h * i << ", " << 0.25 + h * j << ", "
             << 1.25 + h * k << "]\nweight = " << w << "\n";
  Handle sim(toml.str());
  const double sigma = w * q * kPi * d * d / 4.0 / (h * h * h);
  const double eye_side[3] = {-5.0, 1.1, 2.1}, eye_above[3] = {1.1, 1.1, 5.0};
  const double along_x[3] = {1.0, 0.0, 0.0}, down[3] = {0.0, 0.0, -2.0}, up[3] = {0.0, 0.0, 1.0};
  double tau = -1, T = -1;
  REQUIRE(dw_sim_line_of_sight(sim, eye_side, 1, along_x, 100.0, &tau, &T) == DW_OK);
  CHECK(tau == doctest::Approx(2.0 * sigma).epsilon(1e-12));  // 2 m through the box
  CHECK(T == doctest::Approx(std::exp(-2.0 * sigma)).epsilon(1e-12));
  REQUIRE(dw_sim_line_of_sight(sim, eye_above, 1, down, 100.0, &tau, &T) == DW_OK);
  CHECK(tau == doctest::Approx(2.0 * sigma).epsilon(1e-12));  // down through it to the ground
  REQUIRE(dw_sim_line_of_sight(sim, eye_above, 1, down, 2.5, &tau, nullptr) == DW_OK);
  CHECK(tau == doctest::Approx(0.5 * sigma).epsilon(1e-12));  // ends at z = 2.5
  REQUIRE(dw_sim_line_of_sight(sim, eye_above, 1, up, 100.0, nullptr, &T) == DW_OK);
  CHECK(T == 1.0);
  MESSAGE("sigma " << sigma << " 1/m; T through 2 m " << std::exp(-2.0 * sigma));

  Handle clear(rotor_case());  // no dust: every ray is clear
  REQUIRE(dw_sim_line_of_sight(clear, eye_side, 1, along_x, 100.0, &tau, &T) == DW_OK);
  CHECK(tau == 0.0);
  CHECK(T == 1.0);

  const double zero[3] = {0, 0, 0}, below[3] = {0, 0, -1};
  CHECK(dw_sim_line_of_sight(sim, eye_side, 1, zero, 100.0, &tau, &T) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(sim), "direction 0 is zero"));
  CHECK(dw_sim_line_of_sight(sim, below, 1, along_x, 100.0, &tau, &T) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_line_of_sight(sim, eye_side, 1, along_x, 0.0, &tau, &T) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(sim), "range_m"));
  CHECK(dw_sim_line_of_sight(sim, nullptr, 1, along_x, 10.0, &tau, &T) == DW_ERR_NULL);
  CHECK(dw_sim_line_of_sight(sim, eye_side, 0, nullptr, 10.0, nullptr, nullptr) == DW_OK);
}

// The C API's event records (capi/dustwake.h, Event records): per internal step and kind they
// match the counts the event callback is given, they are those of the last internal step
// after a call, making them changes nothing in the simulation, and every argument's error path.
//
// The cases have no rotor (a wind over a small bed of 100 um grains blowing down a little), so
// that each test case runs in a second or two.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "capi_handle.hpp"
#include "dustwake.h"

namespace {

using dustwake::testing::Handle;

// tests/test_capi.cpp's bombardment case: grains lift, hop, impact and eject.
const char* const kParticleCase =
    "[air]\nwind_mps = [20.0, 0.0, -1.0]\n"
    "[dust]\ndiameter_um = 100\ndomain_half_width_m = 50.0\n"
    "[dust.bed]\nsize_m = 4.0\nparticles = 500\n"
    "[dust.bombardment]\nmode = \"particle\"\n";

// The same in cluster mode with a small budget, so that merging happens too.
const char* const kMergeCase =
    "[air]\nwind_mps = [20.0, 0.0, -1.0]\n"
    "[dust]\ndiameter_um = 100\ndomain_half_width_m = 50.0\n"
    "[dust.bed]\nsize_m = 4.0\nparticles = 500\n"
    "[dust.bombardment]\nmode = \"cluster\"\nejecta_clusters = 2\n"
    "[dust.merge]\nbudget = 400\n";

void step(dw_sim* sim, double dt) {
  const dw_status s = dw_sim_step(sim, dt);
  INFO(std::string(dw_last_error(sim)));
  REQUIRE(s == DW_OK);
}

std::vector<dw_event_record> records_of(const dw_sim* sim) {
  size_t n = 0;
  REQUIRE(dw_sim_event_record_count(sim, &n) == DW_OK);
  std::vector<dw_event_record> out(n);
  size_t written = 0;
  REQUIRE(dw_sim_event_records(sim, 0, out.size(), out.data(), &written) == DW_OK);
  REQUIRE(written == n);
  return out;
}

int bit_index(int kind) {
  for (int b = 0; b < 7; ++b)
    if (kind == (1 << b)) return b;
  return -1;
}

std::vector<unsigned char> state_of(const dw_sim* sim) {
  size_t size = 0;
  REQUIRE(dw_sim_state_size(sim, &size) == DW_OK);
  std::vector<unsigned char> bytes(size);
  REQUIRE(dw_sim_get_state(sim, bytes.data(), bytes.size(), &size) == DW_OK);
  return bytes;
}

// What the callback sees: per kind the callbacks' counts and the records of that kind (each
// step's read once, in the callback of its kind), and the mismatches.
struct Seen {
  const dw_sim* sim = nullptr;
  double step_s = 0.0;
  int64_t counts[7] = {0, 0, 0, 0, 0, 0, 0};
  int64_t records[7] = {0, 0, 0, 0, 0, 0, 0};
  std::vector<dw_event_record> last_step;  // all the records of the last step called back
  double last_time_s = -1.0;
  int mismatches = 0;
  int out_of_step = 0;  // records whose time is not inside the step
  int bad_fields = 0;
};

int check_step(int kind, int64_t count, double time_s, void* user_data) {
  Seen& s = *static_cast<Seen*>(user_data);
  const std::vector<dw_event_record> all = records_of(s.sim);
  int64_t of_kind = 0;
  for (const dw_event_record& r : all) {
    if (r.kind != kind) continue;
    of_kind += kind == DW_EVENT_MERGE ? r.other_id : 1;  // merge: groups per record
    if (r.time_s < time_s - s.step_s - 1e-12 || r.time_s > time_s + 1e-12) ++s.out_of_step;
    const bool merge = kind == DW_EVENT_MERGE;
    if ((merge ? r.cluster_id != -1 : r.cluster_id < 0) ||
        (kind == DW_EVENT_EJECTION || merge ? r.other_id < 0 : r.other_id != -1) ||
        !(r.weight >= 0.0) || (kind != DW_EVENT_IMPACT && (r.ejected_grains != 0.0 ||
                                                           r.crater_volume_m3 != 0.0)))
      ++s.bad_fields;
  }
  for (const dw_event_record& r : all)
    if (bit_index(r.kind) < 0) ++s.bad_fields;
  const int b = bit_index(kind);
  s.counts[b] += count;
  s.records[b] += of_kind;
  if (of_kind != count) ++s.mismatches;
  s.last_step = all;
  s.last_time_s = time_s;
  return 0;
}

// Steps `frames` 60 Hz frames with records and the callback on every kind, checking after
// each frame that the records held are those of its last internal step.
Seen run_and_check(dw_sim* sim, int frames) {
  Seen seen;
  seen.sim = sim;
  REQUIRE(dw_sim_internal_step(sim, &seen.step_s) == DW_OK);
  REQUIRE(dw_sim_set_event_records(sim, DW_EVENT_ALL) == DW_OK);
  REQUIRE(dw_sim_set_event_callback(sim, DW_EVENT_ALL, check_step, &seen) == DW_OK);
  for (int f = 0; f < frames; ++f) {
    step(sim, 1.0 / 60.0);
    double t = 0.0;
    REQUIRE(dw_sim_time(sim, &t) == DW_OK);
    const std::vector<dw_event_record> now = records_of(sim);
    if (seen.last_time_s == t) {  // the frame's last step was called back: its records
      REQUIRE(now.size() == seen.last_step.size());
      CHECK(std::memcmp(now.data(), seen.last_step.data(), now.size() * sizeof(dw_event_record)) == 0);
    } else {
      CHECK(now.empty());  // a step without events
    }
  }
  CHECK(seen.mismatches == 0);
  CHECK(seen.out_of_step == 0);
  CHECK(seen.bad_fields == 0);
  for (int b = 0; b < 7; ++b) {
    CAPTURE(b);
    int64_t n = -1;
    REQUIRE(dw_sim_event_count(sim, 1 << b, &n) == DW_OK);
    CHECK(seen.counts[b] == n);
    CHECK(seen.records[b] == n);
  }
  return seen;
}

}  // namespace

TEST_CASE("capi events: each step's records match the callback's counts, kind by kind") {
  SUBCASE("particle mode") {
    Handle sim(kParticleCase);
    const Seen seen = run_and_check(sim, 12);
    MESSAGE("impacts " << seen.records[3] << ", rebounds " << seen.records[4] << ", ejections "
                       << seen.records[5]);
    CHECK(seen.records[0] > 0);
    CHECK(seen.records[3] > 0);
    CHECK(seen.records[5] > 0);
  }
  SUBCASE("cluster mode with merging") {
    Handle sim(kMergeCase);
    const Seen seen = run_and_check(sim, 12);
    MESSAGE("impacts " << seen.records[3] << ", ejections " << seen.records[5] << ", merges "
                       << seen.records[6]);
    CHECK(seen.records[5] > 0);
    CHECK(seen.records[6] > 0);
  }
}

TEST_CASE("capi events: an impact's record carries the crater and N_B, an ejection its parent") {
  Handle sim(kParticleCase);
  REQUIRE(dw_sim_set_event_records(sim, DW_EVENT_IMPACT | DW_EVENT_EJECTION) == DW_OK);
  int impacts = 0, cratered = 0, ejections = 0, other_kinds = 0, bad_impacts = 0, bad_ejections = 0;
  for (int f = 0; f < 12; ++f) {
    step(sim, 1.0 / 60.0);
    for (const dw_event_record& r : records_of(sim)) {
      if (r.kind == DW_EVENT_IMPACT) {
        ++impacts;
        // Before the impact: on the ground, coming down, a real cluster.
        if (!(r.position_m[2] > -1e-9 && r.velocity_mps[2] <= 0.0 && r.mass_kg > 0.0)) ++bad_impacts;
        if (r.crater_volume_m3 > 0.0 && r.ejected_grains > 0.0) ++cratered;
      } else if (r.kind == DW_EVENT_EJECTION) {
        ++ejections;
        // Born at the impact of another cluster, leaving the ground.
        if (!(r.other_id >= 0 && r.other_id != r.cluster_id && r.velocity_mps[2] > 0.0))
          ++bad_ejections;
      } else {
        ++other_kinds;  // not in the mask
      }
    }
  }
  MESSAGE(impacts << " impacts (" << cratered << " with a crater), " << ejections << " ejections");
  CHECK(other_kinds == 0);
  CHECK(bad_impacts == 0);
  CHECK(bad_ejections == 0);
  CHECK(impacts > 0);
  CHECK(cratered > 0);
  CHECK(ejections > 0);
}

TEST_CASE("capi events: making records changes nothing in the simulation") {
  // The same case three times: without records, with all of them, and switched on and off
  // again (the engine's callback then stays registered with no kinds). The states (every
  // cluster, the bed, the random streams, the counters) must be equal byte for byte.
  for (const char* text : {kParticleCase, kMergeCase}) {
    Handle plain(text), recorded(text), toggled(text);
    REQUIRE(dw_sim_set_event_records(recorded, DW_EVENT_ALL) == DW_OK);
    REQUIRE(dw_sim_set_event_records(toggled, DW_EVENT_ALL) == DW_OK);
    size_t made = 0;
    for (int f = 0; f < 12; ++f) {
      if (f == 4) REQUIRE(dw_sim_set_event_records(toggled, 0) == DW_OK);
      step(plain, 1.0 / 60.0);
      step(recorded, 1.0 / 60.0);
      step(toggled, 1.0 / 60.0);
      size_t n = 0;
      REQUIRE(dw_sim_event_record_count(recorded, &n) == DW_OK);
      made += n;
      if (f >= 4) {
        REQUIRE(dw_sim_event_record_count(toggled, &n) == DW_OK);
        CHECK(n == 0);
      }
    }
    CHECK(made > 0);
    const std::vector<unsigned char> a = state_of(plain), b = state_of(recorded),
                                     c = state_of(toggled);
    CHECK(a == b);
    CHECK(a == c);
  }
}

namespace {
struct Reentry {
  dw_sim* sim = nullptr;
  dw_status from_callback = DW_OK;
  size_t count_in_callback = 0;
};

int switch_from_callback(int, int64_t, double, void* user_data) {
  auto& r = *static_cast<Reentry*>(user_data);
  r.from_callback = dw_sim_set_event_records(r.sim, 0);
  dw_sim_event_record_count(r.sim, &r.count_in_callback);
  return 0;
}
}  // namespace

TEST_CASE("capi events: off by default, emptied by set_state and by a call without a step") {
  Handle sim(kParticleCase);
  step(sim, 1.0 / 60.0);
  CHECK(records_of(sim).empty());  // off by default
  REQUIRE(dw_sim_set_event_records(sim, DW_EVENT_ALL) == DW_OK);
  const std::vector<unsigned char> saved = state_of(sim);
  step(sim, 1.0 / 60.0);
  REQUIRE_FALSE(records_of(sim).empty());  // the wind lifts grains in every step
  step(sim, 1e-6);                         // takes no internal step
  CHECK(records_of(sim).empty());
  step(sim, 1.0 / 60.0);
  REQUIRE_FALSE(records_of(sim).empty());
  REQUIRE(dw_sim_set_state(sim, saved.data(), saved.size()) == DW_OK);
  CHECK(records_of(sim).empty());
  step(sim, 1.0 / 60.0);  // the switch is the handle's, not the state's: still on
  CHECK_FALSE(records_of(sim).empty());
  REQUIRE(dw_sim_set_event_records(sim, DW_EVENT_ALL) == DW_OK);
  CHECK(records_of(sim).empty());  // switching empties them

  Handle no_dust("[[rotor]]\nblades = 4\nradius_m = 4.912\nchord_m = 0.27\nroot_cutout = 0.22\n"
                 "twist_deg = -6.2\nrpm = 424.0\nhub_m = [0.0, 0.0, 4.912]\ncollective_deg = 7.0\n"
                 "stations = 10\n[wake]\nazimuth_step_deg = 30.0\nturns = 1.0\n");
  REQUIRE(dw_sim_set_event_records(no_dust, DW_EVENT_ALL) == DW_OK);
  step(no_dust, 0.02);
  CHECK(records_of(no_dust).empty());
}

TEST_CASE("capi events: pages, and every argument's error path") {
  Handle sim(kParticleCase);
  REQUIRE(dw_sim_set_event_records(sim, DW_EVENT_ALL) == DW_OK);
  step(sim, 4.0 / 60.0);
  const std::vector<dw_event_record> all = records_of(sim);
  REQUIRE(all.size() > 3);
  std::vector<dw_event_record> paged;
  dw_event_record page[3];
  size_t written = 0;
  for (size_t first = 0;; first += written) {
    REQUIRE(dw_sim_event_records(sim, first, 3, page, &written) == DW_OK);
    if (written == 0) break;
    CHECK(written <= 3);
    paged.insert(paged.end(), page, page + written);
  }
  REQUIRE(paged.size() == all.size());
  CHECK(std::memcmp(paged.data(), all.data(), all.size() * sizeof(dw_event_record)) == 0);
  for (size_t k = 1; k < all.size(); ++k) CHECK(all[k - 1].time_s <= all[k].time_s);

  written = 99;
  CHECK(dw_sim_event_records(sim, all.size(), 0, nullptr, &written) == DW_OK);
  CHECK(written == 0);
  written = 99;
  CHECK(dw_sim_event_records(sim, all.size() + 1, 3, page, &written) == DW_ERR_ARGUMENT);
  CHECK(written == 99);  // nothing written
  CHECK(std::string(dw_last_error(sim)).rfind("dw_sim_event_records: first = ", 0) == 0);
  CHECK(dw_sim_event_records(sim, 0, 3, nullptr, &written) == DW_ERR_NULL);
  CHECK(dw_sim_event_records(sim, 0, 3, page, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_event_records(nullptr, 0, 3, page, &written) == DW_ERR_NULL);
  CHECK(dw_sim_event_record_count(sim, nullptr) == DW_ERR_NULL);
  size_t n = 0;
  CHECK(dw_sim_event_record_count(nullptr, &n) == DW_ERR_NULL);
  CHECK(dw_sim_set_event_records(nullptr, DW_EVENT_ALL) == DW_ERR_NULL);
  CHECK(dw_sim_set_event_records(sim, 128) == DW_ERR_ARGUMENT);
  CHECK(std::string(dw_last_error(sim)).rfind("dw_sim_set_event_records: mask = 128 ", 0) == 0);
  REQUIRE(dw_sim_event_record_count(sim, &n) == DW_OK);
  CHECK(n == all.size());  // the refused calls changed nothing

  // From a callback: reading works, switching is refused.
  Reentry r;
  r.sim = sim;
  REQUIRE(dw_sim_set_event_callback(sim, DW_EVENT_ENTRAINMENT, switch_from_callback, &r) == DW_OK);
  step(sim, 1.0 / 60.0);
  CHECK(r.from_callback == DW_ERR_STATE);
  CHECK(r.count_in_callback > 0);
}

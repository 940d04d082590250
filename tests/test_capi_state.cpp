// The C API's state (capi/dustwake.h, State): checkpoints to a file and a new handle,
// in-memory roll-back, refusal of damaged or foreign states, and DW_DISCARD (a failed step
// undone). The reference is the simulation itself: a restored handle must reproduce, byte for
// byte, the state the original reaches (the state is everything a step changes, so equal
// bytes mean equal futures), and a refused call must leave the bytes as they were.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "capi_handle.hpp"
#include "dustwake.h"
#include "dustwake/case.hpp"
#include "dustwake/dust_cloud.hpp"
#include "dustwake/engine.hpp"
#include "dustwake/simulation.hpp"
#include "scratch_dir.hpp"

namespace {

using dustwake::testing::Handle;

// The Bo105 rotor at z/R = 1 with a one-turn wake at 30 deg steps (12 steps per revolution),
// in a 20 m/s wind blowing down a little over a bed with bombardment in cluster mode (merging
// on): grains that the wind lifts and a placed 300 um cluster that strikes the bed make
// impacts, ejecta and merges, so every random stream and the bed's reservoir take part.
std::string bombardment_case(const std::string& rotor_control = "collective_deg = 7.0\n") {
  return "[run]\nthreads = 1\nseed = 7\n[air]\nwind_mps = [20.0, 0.0, -1.0]\n"
         "[[rotor]]\nblades = 4\nradius_m = 4.912\nchord_m = 0.27\nroot_cutout = 0.22\n"
         "twist_deg = -6.2\nrpm = 424.0\nhub_m = [0.0, 0.0, 4.912]\n" + rotor_control +
         "stations = 10\n"
         "[wake]\nazimuth_step_deg = 30.0\nturns = 1.0\n"
         "[ground]\nimages = true\n"
         "[dust]\ndiameter_um = 100\n"
         "[dust.bed]\nsize_m = 12.0\nparticles = 300\n"
         "[dust.bombardment]\nmode = \"cluster\"\nejecta_clusters = 2\nbed_cell_m = 1.0\n"
         "[dust.merge]\nbudget = 200\n"
         "[[dust.cluster]]\nposition_m = [3.0, 0.0, 0.2]\nvelocity_mps = [0.0, 0.0, -8.0]\n"
         "diameter_um = 300\nweight = 1000\n";
}

std::vector<unsigned char> state_of(const dw_sim* sim) {
  size_t size = 0;
  REQUIRE(dw_sim_state_size(sim, &size) == DW_OK);
  std::vector<unsigned char> bytes(size);
  size_t written = 0;
  REQUIRE(dw_sim_get_state(sim, bytes.data(), bytes.size(), &written) == DW_OK);
  REQUIRE(written == size);
  return bytes;
}

void advance(dw_sim* sim, double t) {
  const dw_status s = dw_sim_advance_to(sim, t);
  INFO(std::string(dw_last_error(sim)));
  REQUIRE(s == DW_OK);
}

int64_t count(const dw_sim* sim, int kind) {
  int64_t n = -1;
  REQUIRE(dw_sim_event_count(sim, kind, &n) == DW_OK);
  return n;
}

bool contains(const char* text, const std::string& part) {
  return std::string(text).find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("capi state: a checkpoint restored in a new handle reaches the same state byte for byte") {
  dustwake::testing::ScratchDir dir("capi_checkpoint");
  const std::string path = (dir.path / "run.dwck").string();
  Handle original(bombardment_case());
  advance(original, 0.06);  // t1: 5 internal steps of 11.8 ms
  REQUIRE(dw_sim_save_checkpoint(original, path.c_str()) == DW_OK);
  advance(original, 0.15);  // t2
  // The run must have exercised the bombardment, or the test would not cover its state.
  CHECK(count(original, DW_EVENT_IMPACT) > 0);
  CHECK(count(original, DW_EVENT_EJECTION) > 0);
  MESSAGE("impacts " << count(original, DW_EVENT_IMPACT) << ", ejections "
                     << count(original, DW_EVENT_EJECTION) << ", merges "
                     << count(original, DW_EVENT_MERGE) << ", entrainments "
                     << count(original, DW_EVENT_ENTRAINMENT));

  dw_sim* raw = nullptr;
  const dw_status s = dw_sim_create_from_checkpoint(path.c_str(), &raw);
  INFO(std::string(dw_last_error(nullptr)));
  REQUIRE(s == DW_OK);
  Handle restored(raw);
  double t = 0.0;
  REQUIRE(dw_sim_requested_time(restored, &t) == DW_OK);
  CHECK(t == 0.06);
  advance(restored, 0.15);
  const auto a = state_of(original), b = state_of(restored);
  MESSAGE("state at t2: " << a.size() << " bytes");
  CHECK(a == b);
  double ta = 0, tb = 1, thrust_a = 0, thrust_b = 1, q = 0, p = 0, ct = 0;
  REQUIRE(dw_sim_time(original, &ta) == DW_OK);
  REQUIRE(dw_sim_time(restored, &tb) == DW_OK);
  CHECK(ta == tb);
  REQUIRE(dw_sim_rotor_loads(original, 0, &thrust_a, &q, &p, &ct) == DW_OK);
  REQUIRE(dw_sim_rotor_loads(restored, 0, &thrust_b, &q, &p, &ct) == DW_OK);
  CHECK(thrust_a == thrust_b);
}

TEST_CASE("capi state: with the dust's velocity grid a restored handle continues byte for byte") {
  // Refreshed every 4 internal steps (at steps 0, 4, 8, ...): a checkpoint after 4 steps is
  // taken just before a refresh, one after 5 steps between two, where the restored handle
  // must interpolate the held samples of step 4 rather than sample anew.
  const std::string grid = "[dust.velocity_grid]\nrefresh_steps = 4\nspacing_m = 1.0\n"
                           "height_m = 3.0\n";
  const std::string text = bombardment_case() + grid;
  dustwake::testing::ScratchDir dir("capi_checkpoint_grid");
  for (const double t1 : {0.05, 0.06}) {
    CAPTURE(t1);
    const std::string path = (dir.path / "grid.dwck").string();
    Handle original(text);
    advance(original, t1);
    REQUIRE(dw_sim_save_checkpoint(original, path.c_str()) == DW_OK);
    const auto at_t1 = state_of(original);
    advance(original, 0.15);
    const auto at_t2 = state_of(original);
    dw_sim* raw = nullptr;
    REQUIRE(dw_sim_create_from_checkpoint(path.c_str(), &raw) == DW_OK);
    Handle restored(raw);
    advance(restored, 0.15);
    CHECK(state_of(restored) == at_t2);
    // In memory too: roll the original back and run again.
    REQUIRE(dw_sim_set_state(original, at_t1.data(), at_t1.size()) == DW_OK);
    advance(original, 0.15);
    CHECK(state_of(original) == at_t2);
  }
  // The dust moved in the grid's samples, not in the direct sum.
  Handle with(text), without(bombardment_case());
  advance(with, 0.06);
  advance(without, 0.06);
  size_t na = 0, nb = 0;
  REQUIRE(dw_sim_cluster_count(with, &na) == DW_OK);
  REQUIRE(dw_sim_cluster_count(without, &nb) == DW_OK);
  std::vector<double> za(na), zb(nb);
  REQUIRE(dw_sim_export_clusters(with, na, nullptr, nullptr, za.data(), nullptr, nullptr,
                                 nullptr, nullptr, nullptr, nullptr) == DW_OK);
  REQUIRE(dw_sim_export_clusters(without, nb, nullptr, nullptr, zb.data(), nullptr, nullptr,
                                 nullptr, nullptr, nullptr, nullptr) == DW_OK);
  double xa = 0.0, xb = 0.0;
  for (double v : za) xa += v;
  for (double v : zb) xb += v;
  CHECK(xa != xb);
}

TEST_CASE("capi state: a trimmed rotor's checkpoint keeps the held collective without a new trim") {
  dustwake::testing::ScratchDir dir("capi_checkpoint_trim");
  const std::string path = (dir.path / "trim.dwck").string();
  Handle original(bombardment_case("trim_thrust_N = 20000.0\n"));
  double held = 0.0, restored_collective = -1.0;
  REQUIRE(dw_sim_collective(original, 0, &held) == DW_OK);
  advance(original, 0.03);
  REQUIRE(dw_sim_save_checkpoint(original, path.c_str()) == DW_OK);
  dw_sim* raw = nullptr;
  REQUIRE(dw_sim_create_from_checkpoint(path.c_str(), &raw) == DW_OK);
  Handle restored(raw);
  REQUIRE(dw_sim_collective(restored, 0, &restored_collective) == DW_OK);
  CHECK(restored_collective == held);
  CHECK(state_of(original) == state_of(restored));
}

TEST_CASE("capi state: get and set roll a handle back, and the rerun repeats the first") {
  Handle sim(bombardment_case());
  advance(sim, 0.05);
  const auto at_t1 = state_of(sim);
  advance(sim, 0.12);
  const auto first = state_of(sim);
  REQUIRE(dw_sim_set_state(sim, at_t1.data(), at_t1.size()) == DW_OK);
  CHECK(state_of(sim) == at_t1);  // loading and saving again gives the same bytes
  double t = 0.0;
  REQUIRE(dw_sim_requested_time(sim, &t) == DW_OK);
  CHECK(t == 0.05);
  advance(sim, 0.12);
  CHECK(state_of(sim) == first);
}

namespace {

// What a host reads each frame: rotor 0's loads, the air at a point below the rotor, the
// dust ledger and the cluster count. Compared as bytes, so "equal" means bit for bit.
std::vector<double> frame_readings(const dw_sim* sim) {
  std::vector<double> out(10, 0.0);
  REQUIRE(dw_sim_rotor_loads(sim, 0, &out[0], &out[1], &out[2], &out[3]) == DW_OK);
  const double probe[3] = {1.0, 0.5, 1.0};
  REQUIRE(dw_sim_velocity(sim, 1, probe, &out[4]) == DW_OK);
  double initial = 0.0;
  REQUIRE(dw_sim_ledger(sim, &initial, &out[7], &out[8], &out[9]) == DW_OK);
  size_t clusters = 0;
  REQUIRE(dw_sim_cluster_count(sim, &clusters) == DW_OK);
  out.push_back(double(clusters));
  return out;
}

// One 60 Hz frame of a descending approach: the hub sinks at 0.5 m/s from z = 4.912 m.
void fly_frame(dw_sim* sim, int frame) {
  const double t = frame / 60.0;
  const double position[3] = {0.0, 0.0, 4.912 - 0.5 * t}, velocity[3] = {0.0, 0.0, -0.5};
  REQUIRE(dw_sim_set_hub_motion(sim, 0, position, velocity) == DW_OK);
  advance(sim, (frame + 1) / 60.0);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("capi state: reading the state every frame changes nothing, and a restore goes on alike") {
  // Three handles fly the same 30 frames: one never saves, one reads its state every frame,
  // one writes a checkpoint every frame; two more start from frame 10 (the reader's state,
  // a roll-back target, and the writer's checkpoint) and fly on from there. The case's default tolerance
  // makes ARKODE take several steps per internal step, so its step control is exercised.
  dustwake::testing::ScratchDir dir("capi_reads");
  const std::string path = (dir.path / "frame.dwck").string(),
                    path_10 = (dir.path / "frame_10.dwck").string();
  Handle plain(bombardment_case()), reader(bombardment_case()), writer(bombardment_case());
  std::vector<unsigned char> at_frame_10;
  std::vector<std::vector<double>> reference;
  for (int frame = 0; frame < 30; ++frame) {
    CAPTURE(frame);
    fly_frame(plain, frame);
    fly_frame(reader, frame);
    fly_frame(writer, frame);
    const auto state = state_of(reader);
    if (frame == 10) at_frame_10 = state;
    REQUIRE(dw_sim_save_checkpoint(writer, path.c_str()) == DW_OK);
    if (frame == 10) REQUIRE(dw_sim_save_checkpoint(writer, path_10.c_str()) == DW_OK);
    reference.push_back(frame_readings(plain));
    CHECK(same_bits(frame_readings(reader), reference.back()));
    CHECK(same_bits(frame_readings(writer), reference.back()));
  }
  CHECK(state_of(reader) == state_of(plain));
  CHECK(state_of(writer) == state_of(plain));
  CHECK(count(plain, DW_EVENT_IMPACT) > 0);

  Handle restored(bombardment_case());
  REQUIRE(dw_sim_set_state(restored, at_frame_10.data(), at_frame_10.size()) == DW_OK);
  dw_sim* raw = nullptr;
  REQUIRE(dw_sim_create_from_checkpoint(path_10.c_str(), &raw) == DW_OK);
  Handle from_file(raw);
  for (int frame = 11; frame < 30; ++frame) {
    CAPTURE(frame);
    fly_frame(restored, frame);
    fly_frame(from_file, frame);
    CHECK(same_bits(frame_readings(restored), reference[std::size_t(frame)]));
    CHECK(same_bits(frame_readings(from_file), reference[std::size_t(frame)]));
  }
  CHECK(state_of(restored) == state_of(plain));
  CHECK(state_of(from_file) == state_of(plain));
}

TEST_CASE("capi state: a get_state refused for a small buffer leaves the future untouched") {
  // A refused call changes nothing either. A tight tolerance makes ARKODE take several steps
  // per internal step, where its controller's memory of the last steps sets the next one.
  std::string text = bombardment_case();
  const std::string wake = "[wake]\n";
  text.insert(text.find(wake) + wake.size(), "rtol = 1e-9\n");
  Handle asked(text), untouched(text);
  advance(asked, 0.05);
  advance(untouched, 0.05);
  unsigned char small[8];
  size_t size = 0;
  REQUIRE(dw_sim_get_state(asked, small, sizeof small, &size) == DW_ERR_ARGUMENT);
  advance(asked, 0.12);
  advance(untouched, 0.12);
  CHECK(state_of(asked) == state_of(untouched));
}

TEST_CASE("capi state: damaged, truncated and foreign states are refused and change nothing") {
  Handle sim(bombardment_case());
  advance(sim, 0.05);
  const auto good = state_of(sim);

  auto refused = [&](const std::vector<unsigned char>& bytes, const std::string& words) {
    CAPTURE(words);
    CHECK(dw_sim_set_state(sim, bytes.data(), bytes.size()) == DW_ERR_ARGUMENT);
    CHECK(contains(dw_last_error(sim), words));
    MESSAGE(std::string(dw_last_error(sim)));
    CHECK(state_of(sim) == good);
  };
  for (std::size_t cut : {std::size_t(3), std::size_t(40), good.size() / 2, good.size() - 1})
    refused(std::vector<unsigned char>(good.begin(), good.begin() + long(cut)), "truncated");
  auto longer = good;
  longer.push_back(0);
  refused(longer, "left over");
  auto bad_tag = good;
  bad_tag[0] = 'X';
  refused(bad_tag, "section 'DWH1'");
  // Another case (another seed): the fingerprint of the case text differs.
  Handle other(bombardment_case() + "\n# another comment\n");
  const auto foreign = state_of(other);
  refused(foreign, "another case");
  // Damaged bytes near the end (the cluster arrays, values rather than structure) are caught
  // by the checksum.
  int refusals = 0;
  for (std::size_t at = good.size() - 200; at < good.size(); at += 7) {
    auto damaged = good;
    damaged[at] ^= 0xFF;
    if (dw_sim_set_state(sim, damaged.data(), damaged.size()) == DW_ERR_ARGUMENT) ++refusals;
  }
  CHECK(refusals == 29);
  CHECK(state_of(sim) == good);

  size_t size = 0;
  unsigned char small[8];
  CHECK(dw_sim_get_state(sim, small, sizeof small, &size) == DW_ERR_ARGUMENT);
  CHECK(size == good.size());
  CHECK(contains(dw_last_error(sim), "capacity = 8"));
  CHECK(dw_sim_get_state(sim, small, sizeof small, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_set_state(sim, nullptr, 10) == DW_ERR_NULL);
}

TEST_CASE("capi state: every single flipped bit of a state is refused, and the handle goes on") {
  // A small state: a two-bladed rotor without dust, one internal step of a quarter-turn wake in 45 deg steps.
  const std::string text =
      "[run]\nthreads = 1\n[[rotor]]\nblades = 2\nradius_m = 2.0\nchord_m = 0.2\n"
      "rpm = 400.0\nhub_m = [0.0, 0.0, 4.0]\ncollective_deg = 6.0\nstations = 10\n"
      "[wake]\nazimuth_step_deg = 45.0\nturns = 0.25\nfar_wake_turns = 0\n";
  Handle sim(text);
  double dt = 0.0;
  REQUIRE(dw_sim_internal_step(sim, &dt) == DW_OK);
  advance(sim, dt);
  const auto good = state_of(sim);
  MESSAGE("state: " << good.size() << " bytes, " << 8 * good.size() << " bits");
  std::size_t refused = 0, with_message = 0;
  auto damaged = good;
  for (std::size_t bit = 0; bit < 8 * good.size(); ++bit) {
    damaged[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
    if (dw_sim_set_state(sim, damaged.data(), damaged.size()) == DW_ERR_ARGUMENT) ++refused;
    if (contains(dw_last_error(sim), "dw_sim_set_state: state: ")) ++with_message;
    damaged[bit / 8] = good[bit / 8];
  }
  CHECK(refused == 8 * good.size());
  CHECK(with_message == 8 * good.size());
  // A flip inside the payload is named as damage (the tag, format and length say their own).
  damaged[good.size() - 1] ^= 1u;
  CHECK(dw_sim_set_state(sim, damaged.data(), damaged.size()) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(sim), "checksum"));
  CHECK(state_of(sim) == good);
  advance(sim, 2.0 * dt);  // still usable
}

TEST_CASE("capi state: a checkpoint file with a flipped bit is refused") {
  dustwake::testing::ScratchDir dir("capi_checkpoint_flip");
  const std::string path = (dir.path / "run.dwck").string(),
                    flipped = (dir.path / "flipped.dwck").string();
  Handle sim(bombardment_case());
  advance(sim, 0.02);
  REQUIRE(dw_sim_save_checkpoint(sim, path.c_str()) == DW_OK);
  const std::string bytes = dustwake::testing::read_all(path);
  int refused = 0, tries = 0;
  for (std::size_t bit = 0; bit < 8 * bytes.size(); bit += 8 * bytes.size() / 40 + 1, ++tries) {
    std::string damaged = bytes;
    damaged[bit / 8] = char(damaged[bit / 8] ^ (1 << (bit % 8)));
    std::ofstream(flipped, std::ios::binary | std::ios::trunc) << damaged;
    dw_sim* raw = nullptr;
    if (dw_sim_create_from_checkpoint(flipped.c_str(), &raw) == DW_ERR_IO && !raw) ++refused;
    dw_sim_destroy(raw);
  }
  CHECK(refused == tries);
}

TEST_CASE("capi state: checkpoint files that are missing, not checkpoints or unwritable are errors") {
  dustwake::testing::ScratchDir dir("capi_checkpoint_errors");
  dw_sim* raw = reinterpret_cast<dw_sim*>(0x1);
  CHECK(dw_sim_create_from_checkpoint((dir.path / "none").string().c_str(), &raw) == DW_ERR_IO);
  CHECK(raw == nullptr);
  CHECK(contains(dw_last_error(nullptr), "cannot read checkpoint '"));
  CHECK(!contains(dw_last_error(nullptr), "case file"));
  const std::string junk = (dir.path / "junk.dwck").string();
  std::ofstream(junk) << "[run]\nseed = 1\n";
  CHECK(dw_sim_create_from_checkpoint(junk.c_str(), &raw) == DW_ERR_IO);
  CHECK(contains(dw_last_error(nullptr), "section 'DWCK'"));
  CHECK(dw_sim_create_from_checkpoint(nullptr, &raw) == DW_ERR_NULL);
  CHECK(dw_sim_create_from_checkpoint(junk.c_str(), nullptr) == DW_ERR_NULL);

  Handle sim(bombardment_case());
  // A directory cannot be made under a regular file.
  CHECK(dw_sim_save_checkpoint(sim, (dir.path / "junk.dwck" / "run.dwck").string().c_str()) ==
        DW_ERR_IO);
  CHECK(dw_sim_save_checkpoint(sim, nullptr) == DW_ERR_NULL);
  // No directory is created for a checkpoint: a missing one is an error that names it.
  const auto missing = dir.path / "no_such_dir";
  CHECK(dw_sim_save_checkpoint(sim, (missing / "run.dwck").string().c_str()) == DW_ERR_IO);
  CHECK(contains(dw_last_error(sim), "does not exist"));
  CHECK(contains(dw_last_error(sim), "no_such_dir"));
  CHECK(!std::filesystem::exists(missing));
  // A checkpoint cut short is refused.
  const std::string whole = (dir.path / "whole.dwck").string(), cut = (dir.path / "cut.dwck").string();
  REQUIRE(dw_sim_save_checkpoint(sim, whole.c_str()) == DW_OK);
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  CHECK(dw_sim_create_from_checkpoint(cut.c_str(), &raw) == DW_ERR_IO);
  CHECK(contains(dw_last_error(nullptr), "truncated"));
}

TEST_CASE("capi state: the state entry points refuse a NULL handle") {
  size_t n = 0;
  unsigned char b[4];
  dw_sim* raw = nullptr;
  CHECK(dw_sim_state_size(nullptr, &n) == DW_ERR_NULL);
  CHECK(dw_sim_get_state(nullptr, b, 4, &n) == DW_ERR_NULL);
  CHECK(dw_sim_set_state(nullptr, b, 4) == DW_ERR_NULL);
  CHECK(dw_sim_save_checkpoint(nullptr, "x") == DW_ERR_NULL);
  CHECK(contains(dw_last_error(nullptr), "dw_sim_save_checkpoint: sim is NULL"));
  CHECK(dw_sim_create_from_checkpoint(nullptr, &raw) == DW_ERR_NULL);
}

TEST_CASE("capi state: a step the wake integrator cannot finish is discarded and undone") {
  // wake.max_substeps = 1 with a tolerance of 1e-9: one Heun-Euler step of a whole emission
  // step cannot meet it, so ARKODE gives up inside the first step of the call.
  std::string text = bombardment_case();
  text.insert(text.find("[ground]"), "rtol = 1e-9\nmax_substeps = 1\n");
  Handle strict(text);
  const auto before = state_of(strict);
  const dw_status s = dw_sim_step(strict, 1.0 / 60.0);
  CHECK(s == DW_DISCARD);
  CHECK(contains(dw_last_error(strict), "failed"));
  CHECK(contains(dw_last_error(strict), "undone"));
  MESSAGE(std::string(dw_last_error(strict)));
  CHECK(state_of(strict) == before);
  double t = -1.0;
  REQUIRE(dw_sim_requested_time(strict, &t) == DW_OK);
  CHECK(t == 0.0);
  // The handle stays usable: a dt too short for an internal step succeeds, and the discard
  // repeats deterministically.
  CHECK(dw_sim_step(strict, 1e-4) == DW_OK);
  CHECK(dw_sim_step(strict, 1.0 / 60.0) == DW_DISCARD);
  REQUIRE(dw_sim_requested_time(strict, &t) == DW_OK);
  CHECK(t == 1e-4);
}

TEST_CASE("capi state: the C++ engine refuses a damaged state and keeps its own") {
  const dustwake::Case c = dustwake::parse_case(bombardment_case());
  dustwake::Engine engine(c);
  engine.step();
  dustwake::Simulation& sim = engine.simulation();
  dustwake::DustCloud& dust = *engine.dust();
  const std::string sim_state = sim.save_state(), dust_state = dust.save_state();
  CHECK_THROWS_AS(sim.load_state(dust_state), dustwake::StateError);
  CHECK_THROWS_AS(dust.load_state(sim_state), dustwake::StateError);
  CHECK_THROWS_AS(sim.load_state(sim_state.substr(0, sim_state.size() / 3)), dustwake::StateError);
  CHECK(sim.save_state() == sim_state);
  CHECK(dust.save_state() == dust_state);
}

// Tests of the run layer: run_case() on a tiny case and write_run()'s output directory,
// complete and interrupted.
#include <doctest/doctest.h>

#include "scratch_dir.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "dustwake/case.hpp"
#include "dustwake/run.hpp"
#include "io/run_writer.hpp"

namespace fs = std::filesystem;
using namespace dustwake;

namespace {

// One two-bladed rotor at a fixed collective, two turns with a two-turn wake, coarse steps
// and a 5 x 5 ground grid: every phase runs, in well under a second of wall time.
const std::string kTinyCase = R"(
[run]
duration_s = 0.2830188679245283  # 2 turns at 424 rpm

[[rotor]]
blades = 2
radius_m = 4.912
hub_m = [0.0, 0.0, 4.912]
collective_deg = 8.0
stations = 10

[wake]
azimuth_step_deg = 30.0
turns = 2.0

[output]
average_turns = 1.0
grid_points = 5
)";

using dustwake::testing::read_all;

using dustwake::testing::ScratchDir;

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

std::size_t line_count(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

void check_summary_keys(const std::string& summary) {
  for (const char* key :
       {"\"rotors\"", "\"name\"", "\"thrust_N\"", "\"CT\"", "\"power_W\"", "\"induced_power_W\"",
        "\"profile_power_W\"", "\"collective_deg\"", "\"induced_power_factor\"",
        "\"trim_collective_deg\"", "\"groundwash\"", "\"max_mean_speed_mps\"",
        "\"r_of_max_over_R\"", "\"under_hub_max_mps\"", "\"azimuthal_max_radial_mps\"",
        "\"r_of_azimuthal_max_over_R\"", "\"bl_thickness_m\"",
        "\"averaged_turns\"", "\"radial_profiles\"", "\"z_over_R_of_max\"", "\"markers\"",
        "\"sim_time_s\"", "\"wall_time_s\"", "\"steps\"", "\"rhs_evaluations\"",
        "\"interrupted\"", "\"case\"", "\"version\"", "\"preset\""})
    CHECK_MESSAGE(summary.find(key) != std::string::npos, "summary.json lacks " << key);
}

}  // namespace

TEST_CASE("run_case and write_run: a tiny complete run") {
  const Case c = parse_case(kTinyCase, {}, "tiny.toml");
  double last_progress = -1.0;
  RunObserver obs;
  obs.on_progress = [&](double t, double total) {
    CHECK(t <= total);
    last_progress = t;
  };
  const RunResult r = run_case(c, obs);

  CHECK_FALSE(r.interrupted);
  CHECK(r.steps == 24);  // 2 turns of 12 steps: no extra step from rounding
  CHECK(last_progress == doctest::Approx(c.run.duration_s));
  REQUIRE(r.rotors.size() == 1);
  CHECK(r.rotors[0].thrust_N > 0.0);
  CHECK(r.trim_collective_deg.at(0) == doctest::Approx(8.0));
  CHECK(r.history.rows.size() == 24);
  CHECK(r.history.columns.size() == 7);
  CHECK(r.groundwash.grid.size() == 25);
  CHECK(r.groundwash.samples == 6);  // every second step of the last turn
  CHECK(r.groundwash.averaged_turns == doctest::Approx(1.0));
  CHECK(std::isfinite(r.groundwash.max_mean_speed_mps));
  CHECK(std::isfinite(r.groundwash.under_hub_max_mps));  // the grid centre is under the hub
  REQUIRE(r.groundwash.profiles.size() == 6);
  CHECK(r.groundwash.profiles[0].z_over_R.size() == 60);
  CHECK(r.groundwash.profiles[0].z_over_R.front() == doctest::Approx(0.01).scale(0.0));
  CHECK(r.groundwash.profiles[0].z_over_R.back() == doctest::Approx(1.5));
  CHECK_FALSE(r.wake.empty());
  CHECK_FALSE(r.ground_effect.has_value());

  ScratchDir dir;
  io::write_run(dir.path, c, r);
  const std::string summary = read_all(dir.path / "summary.json");
  check_summary_keys(summary);
  CHECK(summary.find("\"interrupted\": false") != std::string::npos);
  CHECK(summary.find("\"ground_effect\"") == std::string::npos);

  const std::string history = read_all(dir.path / "history.csv");
  CHECK(first_line(history) ==
        "t_s,rotor0_thrust_N,rotor0_CT,rotor0_power_W,rotor0_induced_power_W,"
        "rotor0_collective_deg,markers");
  CHECK(line_count(history) == 25);
  const std::string ground = read_all(dir.path / "groundwash.csv");
  CHECK(first_line(ground) ==
        "x_m,y_m,r_over_R,mean_u_mps,mean_v_mps,mean_vector_mps,mean_speed_mps");
  CHECK(line_count(ground) == 26);
  const std::string radial = read_all(dir.path / "radial_velocity.csv");
  CHECK(first_line(radial) ==
        "z_over_R,Vr_over_vh_r0.50,Vr_over_vh_r1.00,Vr_over_vh_r1.25,Vr_over_vh_r1.50,"
        "Vr_over_vh_r1.75,Vr_over_vh_r2.00");
  CHECK(line_count(radial) == 61);
  const std::string vtp = read_all(dir.path / "wake.vtp");
  CHECK(vtp.find("<VTKFile") != std::string::npos);
  CHECK(vtp.find("Name=\"gamma\"") != std::string::npos);
  CHECK(vtp.find("Name=\"core_radius\"") != std::string::npos);
}

TEST_CASE("run_case: a run stopped after the first step is interrupted and its files complete") {
  const Case c = parse_case(kTinyCase, {}, "tiny.toml");
  int polls = 0;
  RunObserver obs;
  obs.should_stop = [&] { return ++polls > 1; };
  const RunResult r = run_case(c, obs);
  CHECK(r.interrupted);
  CHECK(r.steps == 1);
  CHECK(r.history.rows.size() == 1);
  CHECK(r.groundwash.samples == 0);  // the averaging window had not begun
  CHECK(std::isnan(r.groundwash.max_mean_speed_mps));
  CHECK(std::isnan(r.groundwash.r_of_max_over_R));

  ScratchDir dir;
  io::write_run(dir.path, c, r);
  const std::string summary = read_all(dir.path / "summary.json");
  check_summary_keys(summary);
  CHECK(summary.find("\"interrupted\": true") != std::string::npos);
  CHECK(summary.back() == '\n');
  CHECK(line_count(read_all(dir.path / "history.csv")) == 2);
  CHECK(line_count(read_all(dir.path / "groundwash.csv")) == 26);
  CHECK(line_count(read_all(dir.path / "radial_velocity.csv")) == 61);
  const std::string vtp = read_all(dir.path / "wake.vtp");
  CHECK(vtp.find("</VTKFile>") != std::string::npos);
  for (const auto& e : fs::directory_iterator(dir.path))  // no temporary files left behind
    CHECK(e.path().filename().string().rfind(".", 0) != 0);
}

TEST_CASE("run_case: a run stopped before its first step still writes every file") {
  const Case c = parse_case(kTinyCase, {}, "tiny.toml");
  RunObserver obs;
  obs.should_stop = [] { return true; };
  const RunResult r = run_case(c, obs);
  CHECK(r.interrupted);
  CHECK(r.steps == 0);
  ScratchDir dir;
  io::write_run(dir.path, c, r);
  check_summary_keys(read_all(dir.path / "summary.json"));
  CHECK(line_count(read_all(dir.path / "history.csv")) == 1);
  CHECK(read_all(dir.path / "wake.vtp").find("</VTKFile>") != std::string::npos);
}

TEST_CASE("run_case: a one-height ground-effect sweep") {
  const Case c = parse_case(kTinyCase + "\n[ground_effect]\nz_over_R = [1.0]\nrevolutions = 1\n",
                            {}, "tiny_sweep.toml");
  const RunResult r = run_case(c);
  REQUIRE(r.ground_effect.has_value());
  REQUIRE(r.ground_effect->points.size() == 1);
  const GroundEffectPoint& p = r.ground_effect->points[0];
  CHECK(p.cheeseman_bennett == doctest::Approx(1.0 / (1.0 - 1.0 / 16.0)));
  CHECK(std::isfinite(p.thrust_ratio_constant_collective));
  CHECK(p.thrust_ratio_constant_collective > 0.5);
  CHECK(p.thrust_ratio_constant_collective < 2.0);
  CHECK(std::isfinite(p.thrust_ratio_constant_power));
  CHECK(std::isnan(p.thrust_ratio_constant_power_standard_error));  // one revolution only

  ScratchDir dir;
  io::write_run(dir.path, c, r);
  const std::string summary = read_all(dir.path / "summary.json");
  for (const char* key : {"\"ground_effect\"", "\"thrust_ratio_constant_power\"",
                          "\"thrust_ratio_constant_collective\"", "\"cheeseman_bennett\"",
                          "\"relative_difference_constant_power\"",
                          "\"thrust_ratio_constant_power_standard_error\""})
    CHECK_MESSAGE(summary.find(key) != std::string::npos, "summary.json lacks " << key);
}

TEST_CASE("run_case: a sweep height that puts the hub below the ground is a CaseError") {
  Case c = parse_case(kTinyCase + "\n[[rotor]]\nhub_m = [20.0, 0.0, 1.0]\ncollective_deg = 8.0\n"
                                  "[ground_effect]\nz_over_R = [0.3]\nrevolutions = 1\n",
                      {}, "two_rotors.toml");
  CHECK_THROWS_AS(run_case(c), CaseError);
}

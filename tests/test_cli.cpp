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
#include <sstream>
#include <string>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/cluster_store.hpp"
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
  CHECK(summary.find("\"max_mean_speed_mps\": null") != std::string::npos);  // nan: no samples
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

namespace {

// No rotor, no gravity and a uniform wind of 7 m/s along x with turbulence off: cluster A
// (20 um, class 0) is placed airborne moving with the wind, so the drag on it is zero and it
// flies at exactly 7 m/s for its whole flight (every step is U dt, so flight_m / flight_s =
// |U|); cluster B (50 um, class 1) starts at rest and is blown up to speed, so its distance
// flown is less than its speed now times its time in flight; cluster C (2 mm, class 2) leaves
// through the domain's top in the first step, so it is not mobilised at the output time. One
// output time, 0.02 s (two steps of the rotorless 0.01 s).
const std::string kWindCase = R"(
[run]
duration_s = 0.04

[air]
gravity_mps2 = 0.0
wind_mps = [7.0, 0.0, 0.0]

[dust]
diameter_um = 20
turbulence = false
output_times_s = [0.02]
domain_top_m = 10.0

[[dust.cluster]]
position_m = [0.0, 0.0, 1.5]
velocity_mps = [7.0, 0.0, 0.0]
weight = 1000.0

[[dust.cluster]]
position_m = [0.0, 1.0, 1.5]
diameter_um = 50
weight = 3000.0

[[dust.cluster]]
position_m = [0.0, -1.0, 9.99]
velocity_mps = [7.0, 0.0, 5.0]
diameter_um = 2000
weight = 5000.0

[visibility]
enabled = false
)";

// A histogram CSV's rows: time_s, size_class, diameter_um, bin_low, bin_high, weight, fraction.
std::vector<std::vector<double>> csv_rows(const std::string& text, const std::string& header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  CHECK(line == header);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// Weight of class k in the bin [lo, lo + 2) of a histogram's rows.
double bin_weight(const std::vector<std::vector<double>>& rows, int k, double lo) {
  double w = 0.0;
  for (const auto& r : rows)
    if (int(r[1]) == k && std::abs(r[3] - lo) < 1e-9) w += r[5];
  return w;
}

}  // namespace

TEST_CASE("run_case and write_run: time-averaged speeds beside instantaneous ones") {
  const Case c = parse_case(kWindCase, {}, "wind.toml");
  const RunResult r = run_case(c);
  REQUIRE(r.dust);
  const DustResult& d = *r.dust;
  REQUIRE(d.classes.size() == 3);
  REQUIRE(d.snapshots.size() >= 1);
  const ClusterStore& at = d.snapshots.front().clusters;  // the clusters at the output time
  CHECK(d.snapshots.front().time_s == doctest::Approx(0.02));
  REQUIRE(at.size() == 2);  // C has left
  // The closed form: A flew at exactly |U| = 7 m/s all along.
  CHECK(at.mean_flight_speed(0) == doctest::Approx(7.0).epsilon(1e-12));
  CHECK(std::sqrt(at.vx[0] * at.vx[0] + at.vy[0] * at.vy[0] + at.vz[0] * at.vz[0]) ==
        doctest::Approx(7.0).epsilon(1e-12));
  // B accelerated from rest: its average speed is below its speed now.
  const double b_now = std::sqrt(at.vx[1] * at.vx[1] + at.vy[1] * at.vy[1] + at.vz[1] * at.vz[1]);
  CHECK(at.mean_flight_speed(1) > 0.0);
  CHECK(at.mean_flight_speed(1) < b_now);
  CHECK(d.counters.exits == 1);

  ScratchDir dir;
  io::write_run(dir.path, c, r);
  REQUIRE(fs::exists(dir.path / "dust_mean_speed_histogram.csv"));
  const std::string header = "time_s,size_class,diameter_um,bin_low,bin_high,weight,fraction";
  const auto mean = csv_rows(read_all(dir.path / "dust_mean_speed_histogram.csv"), header);
  const auto now = csv_rows(read_all(dir.path / "dust_speed_histogram.csv"), header);
  REQUIRE_FALSE(mean.empty());

  // Per class, the weights sum to the class's mobilised weight at the output time (the
  // snapshot's mobilised clusters), as the instantaneous histogram's do; the fractions to 1.
  for (int k = 0; k < 3; ++k) {
    double mobilised = 0.0, w_mean = 0.0, w_now = 0.0, f_mean = 0.0;
    for (std::size_t i = 0; i < at.size(); ++i)
      if (at.size_class[i] == k && is_mobilised(at.state[i])) mobilised += at.weight[i];
    for (const auto& row : mean) {
      CHECK(row[0] == doctest::Approx(0.02));
      CHECK(row[4] - row[3] == doctest::Approx(2.0));
      if (int(row[1]) == k) w_mean += row[5], f_mean += row[6];
    }
    for (const auto& row : now)
      if (int(row[1]) == k) w_now += row[5];
    CAPTURE(k);
    CHECK(w_mean == doctest::Approx(mobilised));
    CHECK(w_now == doctest::Approx(mobilised));
    if (mobilised > 0.0) CHECK(f_mean == doctest::Approx(1.0));
  }
  for (const auto& row : mean) CHECK(int(row[1]) != 2);  // C is in neither
  for (const auto& row : now) CHECK(int(row[1]) != 2);

  // A lands in 7 m/s's bin, [6, 8), in both histograms; B in the bins of its own speeds.
  CHECK(bin_weight(now, 0, 6.0) == doctest::Approx(1000.0));
  CHECK(bin_weight(mean, 0, 6.0) == doctest::Approx(1000.0));
  const double b_mean_bin = 2.0 * std::floor(at.mean_flight_speed(1) / 2.0);
  const double b_now_bin = 2.0 * std::floor(b_now / 2.0);
  CHECK(bin_weight(mean, 1, b_mean_bin) == doctest::Approx(3000.0));
  CHECK(bin_weight(now, 1, b_now_bin) == doctest::Approx(3000.0));
  // The two measures differ for B here (its first step flew no distance: the first-order
  // Adams-Bashforth step uses the velocity at the step's start, 0), so the files differ.
  CHECK(b_mean_bin < b_now_bin);

  // summary.json: the class's weighted mean of the time-averaged speeds, at the end.
  CHECK(d.classes[0].mean_flight_speed_mps == doctest::Approx(7.0).epsilon(1e-12));
  CHECK(d.classes[2].mean_flight_speed_mps == 0.0);
  const std::string summary = read_all(dir.path / "summary.json");
  CHECK(summary.find("\"mean_flight_speed_mps\"") != std::string::npos);
  CHECK(summary.find("\"mean_speed_fraction\"") != std::string::npos);
  CHECK(summary.find("\"mean_speed_bin_mps\"") != std::string::npos);
}

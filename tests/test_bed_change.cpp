// The bed's erosion map (DustCloud::bed_change, bed_change.csv, summary dust.bed_change):
// checked against the bed's construction (SPEC 0: the erodible column rho_p x packing x z_soil
// under each cell, plus the bed's surface sample) and against conservation of mass (SPEC 6: what
// the cells lost is what moves or left).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "dust_test_support.hpp"
#include "dustwake/run.hpp"
#include "io/run_writer.hpp"
#include "scratch_dir.hpp"

using dustwake::BedChangeMap;
using dust_test::grain_mass;
using dust_test::kRhoP;
using dust_test::split_wind;

namespace {

constexpr double kPacking = 0.6, kDepth = 0.24;  // the dust.bed defaults, written here

std::string bed_case(const std::string& bombardment, const std::string& weights) {
  return "[run]\nseed = 5\n[dust]\ndiameter_um = 100\nturbulence = false\n"
         "[dust.bed]\nparticles = 2000\nsize_m = 4.0\ncenter_m = [0, 0]\nweights = \"" +
         weights + "\"\n" + bombardment;
}

const std::string kBombardment = "[dust.bombardment]\nmode = \"particle\"\nbed_cell_m = 1.0\n";

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

}  // namespace

TEST_CASE("bed change: no map without bombardment") {
  auto cloud = dust_test::make_cloud(bed_case("", "unit"));
  CHECK(cloud->bed_change().cells_per_side == 0);
}

TEST_CASE("bed change: each cell starts with its erodible column and its surface sample") {
  auto cloud = dust_test::make_cloud(bed_case(kBombardment, "unit"));
  const BedChangeMap b = cloud->bed_change();
  REQUIRE(b.cells_per_side == 4);
  CHECK(b.cell_m == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(b.x0_m == doctest::Approx(-2.0).epsilon(1e-15));
  CHECK(b.bulk_density_kg_m3 == doctest::Approx(kRhoP * kPacking).epsilon(1e-15));
  const double column = kRhoP * kPacking * kDepth * 1.0;  // kg under 1 m^2
  const double m0 = grain_mass(100e-6);
  std::vector<long> grains(16, 0);
  const dustwake::ClusterStore& s = cloud->clusters();
  for (std::size_t i = 0; i < s.size(); ++i)
    ++grains[std::size_t(std::floor(s.y[i] + 2.0) * 4 + std::floor(s.x[i] + 2.0))];
  for (std::size_t k = 0; k < 16; ++k) {
    CAPTURE(k);
    CHECK(b.initial_kg[k] == doctest::Approx(column + double(grains[k]) * m0).epsilon(1e-13));
    CHECK(b.now_kg[k] == b.initial_kg[k]);
  }
  CHECK(sum(b.initial_kg) == doctest::Approx(cloud->ledger().initial_kg).epsilon(1e-13));
}

TEST_CASE("bed change: what the cells lost is what moves or left, and the bed erodes where the wind lifts") {
  for (const std::string weights : {"unit", "mass"}) {
    CAPTURE(weights);
    auto cloud = dust_test::make_cloud(bed_case(kBombardment, weights));
    for (int n = 0; n < 40; ++n) cloud->step(0.005, split_wind);
    const BedChangeMap b = cloud->bed_change();
    const dustwake::MassLedger l = cloud->ledger();
    double change = 0.0, upwind = 0.0, deepest = 0.0, deepest_x = 0.0;
    for (std::size_t k = 0; k < b.now_kg.size(); ++k) {
      const double dm = b.now_kg[k] - b.initial_kg[k];
      change += dm;
      const double x = b.x0_m + (double(k % 4) + 0.5) * b.cell_m;
      if (x < 0.0) upwind += dm;
      // The surface change by its definition: the lost or gained volume of bed over the area.
      CHECK(b.surface_change_m(k) == doctest::Approx(dm / (kRhoP * kPacking * 1.0)).epsilon(1e-12));
      if (b.surface_change_m(k) < deepest) {
        deepest = b.surface_change_m(k);
        deepest_x = x;
      }
    }
    MESSAGE(weights << " weights: cells changed by " << change << " kg, mobilised " << l.mobilised_kg
                    << " kg, exited " << l.exited_kg << " kg; upwind half " << upwind
                    << " kg; deepest erosion " << -deepest << " m at x = " << deepest_x << " m");
    CHECK(std::abs(change + l.mobilised_kg + l.exited_kg) <= 1e-12 * l.initial_kg);
    CHECK(upwind < 0.0);
    CHECK(deepest < 0.0);
    CHECK(deepest_x < 0.0);
  }
}

TEST_CASE("bed change: a run writes bed_change.csv and the summary's extremes") {
  // A uniform 20 m/s wind over the 4 m bed, no rotor, 0.1 s.
  const dustwake::Case c = dustwake::parse_case(
      bed_case(kBombardment, "unit") + "[air]\nwind_mps = [20.0, 0.0, -1.0]\n",
      {"run.duration_s = 0.1", "dust.output_times_s = []"}, "bed.toml");
  const dustwake::RunResult r = dustwake::run_case(c);
  REQUIRE(r.dust);
  const BedChangeMap& b = r.dust->bed_change;
  REQUIRE(b.cells_per_side == 4);
  double erosion = 0.0, deposit = 0.0;
  for (std::size_t k = 0; k < b.now_kg.size(); ++k) {
    erosion = std::max(erosion, -b.surface_change_m(k));
    deposit = std::max(deposit, b.surface_change_m(k));
  }
  CHECK(erosion > 0.0);
  dustwake::testing::ScratchDir dir;
  dustwake::io::write_run(dir.path, c, r);
  const std::string csv = dustwake::testing::read_all(dir.path / "bed_change.csv");
  CHECK(csv.rfind("x_m,y_m,initial_kg_per_m2,kg_per_m2,surface_change_m\n", 0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 16);
  const nlohmann::ordered_json s = dustwake::io::run_summary(c, r);
  const nlohmann::ordered_json& summary = s.at("dust").at("bed_change");
  CHECK(summary.at("cells_per_side") == 4);
  CHECK(summary.at("max_erosion_m").get<double>() == erosion);
  CHECK(summary.at("max_deposit_m").get<double>() == deposit);
}

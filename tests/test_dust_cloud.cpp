// DustCloud's bookkeeping against independent references: deposition at the crossing point of
// the Adams-Bashforth step reconstructed here from the recorded velocities (SPEC 3-4), exits
// and the mass ledger against the grain masses computed here (SPEC 6), the mass-weighted bed
// against rho_p x packing x depth x L^2, reproducibility (same seed, one or two threads), and
// the [dust] validation messages of parse_case().
#include <doctest/doctest.h>

#include <omp.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "dust_test_support.hpp"
#include "dustwake/case.hpp"
#include "dustwake/dust_cloud.hpp"

using dustwake::ClusterState;
using dustwake::ClusterStore;
using dustwake::DustCloud;
using namespace dust_test;

namespace {

struct Snapshot {
  double x, y, z, vx, vy, vz;
};

Snapshot snapshot(const ClusterStore& s, std::size_t i) {
  return {s.x[i], s.y[i], s.z[i], s.vx[i], s.vy[i], s.vz[i]};
}

// Paper Eq. 16 started at first and second order (SPEC 3): the displacement of step n from the
// velocities at the starts of steps n, n-1, n-2 (h[n] is the state before step n).
std::array<double, 3> ab_step(const std::vector<Snapshot>& h, std::size_t n, std::size_t first,
                              double dt) {
  const auto v = [&](std::size_t m) { return std::array<double, 3>{h[m].vx, h[m].vy, h[m].vz}; };
  std::array<double, 3> out{};
  for (int k = 0; k < 3; ++k) {
    const std::size_t kk = std::size_t(k);
    if (n == first) out[kk] = v(n)[kk] * dt;
    else if (n == first + 1) out[kk] = (3 * v(n)[kk] - v(n - 1)[kk]) * dt / 2;
    else out[kk] = (23 * v(n)[kk] - 16 * v(n - 1)[kk] + 5 * v(n - 2)[kk]) * dt / 12;
  }
  return out;
}

}  // namespace

TEST_CASE("dust deposition: a falling cluster stops at z = 0 where its path crosses the ground") {
  const double dt = 0.01;
  struct Setup {
    std::string name;
    std::array<double, 3> wind, v0;
  };
  // Still air; and a horizontal wind below the 100 um threshold (|U| = 5.39 < 6.49 m/s) so
  // that the deposited cluster stays down.
  const Setup setups[] = {{"still air", {0, 0, 0}, {0, 0, 0}},
                          {"wind", {5.0, 2.0, 0.0}, {3.0, 0.0, -0.5}}};
  for (const Setup& su : setups) {
    CAPTURE(su.name);
    // Without turbulence, so that the flow of the last step is known (SPEC 2's log law).
    auto cloud = make_cloud("[dust]\ndiameter_um = 100\nturbulence = false\n" +
                            cluster_toml(0, 0, 1.0, su.v0[0], su.v0[1], su.v0[2], 100, 2.0));
    const auto air = uniform_air(su.wind[0], su.wind[1], su.wind[2]);
    const ClusterStore& s = cloud->clusters();
    std::vector<Snapshot> h;
    bool down = false;
    for (std::size_t n = 0; n < 1000 && !down; ++n) {
      h.push_back(snapshot(s, 0));
      cloud->step(dt, air);
      REQUIRE(s.size() == 1);
      const auto step = ab_step(h, n, 0, dt);
      const Snapshot& b = h[n];
      if (s.state[0] != ClusterState::deposited) {
        // Still flying: the position is Eq. 16 on the recorded velocities.
        CHECK(b.z + step[2] > 0.0);
        CHECK(s.x[0] == doctest::Approx(b.x + step[0]).epsilon(1e-12));
        CHECK(s.y[0] == doctest::Approx(b.y + step[1]).epsilon(1e-12));
        CHECK(s.z[0] == doctest::Approx(b.z + step[2]).epsilon(1e-12));
        continue;
      }
      down = true;
      // The crossing (SPEC 7): on the exact path in the flow held over the step (SPEC 3),
      // x(s) = x0 + U s + (V0 - U) tau (1 - e^(-s/tau)), z adds -g tau (s - tau (1 - e)),
      // with tau from the relative speed at the step's start; its root by bisection. Below
      // delta the flow is the log law scaled from the wind, with no vertical part (SPEC 2, 4).
      const double kr = 100e-6 / 30.0;
      const bool in_bl = b.z < kDelta;
      const double share = in_bl ? std::log(b.z / kr) / std::log(kDelta / kr) : 1.0;
      const std::array<double, 3> F{su.wind[0] * share, su.wind[1] * share, in_bl ? 0.0 : su.wind[2]};
      const double rel = std::sqrt((b.vx - F[0]) * (b.vx - F[0]) + (b.vy - F[1]) * (b.vy - F[1]) +
                                   (b.vz - F[2]) * (b.vz - F[2]));
      const double tau = tau_schiller_naumann(100e-6, rel);
      const auto along = [&](double t, double x0, double v0, double u) {
        return x0 + u * t + (v0 - u) * tau * (1.0 - std::exp(-t / tau));
      };
      const auto height = [&](double t) {
        return along(t, b.z, b.vz, F[2]) - kG * tau * (t - tau * (1.0 - std::exp(-t / tau)));
      };
      REQUIRE(height(dt) <= 0.0);
      double lo = 0.0, hi = dt;
      for (int it = 0; it < 200; ++it) (height(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
      const double x_hit = along(hi, b.x, b.vx, F[0]), y_hit = along(hi, b.y, b.vy, F[1]);
      MESSAGE(su.name << ": deposited in step " << n << " at x = " << s.x[0] << ", y = " << s.y[0]
                      << " (exact path " << x_hit << ", " << y_hit << "; the Adams-Bashforth chord "
                      << b.x + b.z / -step[2] * step[0] << ")");
      CHECK(s.state[0] == ClusterState::deposited);
      CHECK(s.z[0] == 0.0);
      CHECK(s.vx[0] == 0.0);
      CHECK(s.vy[0] == 0.0);
      CHECK(s.vz[0] == 0.0);
      CHECK(std::abs(s.x[0] - x_hit) <= 1e-9);
      CHECK(std::abs(s.y[0] - y_hit) <= 1e-9);
      CHECK(cloud->counters().depositions == 1);
    }
    REQUIRE(down);
    if (su.wind[0] == 0.0) {
      CHECK(s.x[0] == 0.0);
      CHECK(s.y[0] == 0.0);
    } else {
      CHECK(s.x[0] > 0.0);  // carried downwind
    }
    // At rest: counted as resting mass, and it stays (the wind is below its threshold).
    const double mass = 2.0 * grain_mass(100e-6);
    CHECK(cloud->ledger().resting_kg == doctest::Approx(mass).epsilon(1e-14));
    CHECK(cloud->ledger().mobilised_kg == 0.0);
    CHECK(cloud->statistics()[0].mobilised_weight == 0.0);
    const Snapshot at_rest = snapshot(s, 0);
    for (int n = 0; n < 10; ++n) cloud->step(dt, air);
    CHECK(s.state[0] == ClusterState::deposited);
    CHECK(s.x[0] == at_rest.x);
    CHECK(s.y[0] == at_rest.y);
    CHECK(s.z[0] == 0.0);
    CHECK(cloud->counters().depositions == 1);
    CHECK(cloud->counters().entrainments == 0);
  }
}

TEST_CASE("dust exits: a cluster carried past the domain leaves and its mass is counted as exited") {
  const double dt = 0.1;
  const double d_moving = 50e-6, w_moving = 1e6, d_resting = 1e-6, w_resting = 3.0;
  SUBCASE("past dust.domain_half_width_m, sideways") {
    // 10 m/s wind: lifts nothing at 1 um (67 m/s needed); the airborne 50 um cluster moves with
    // it exactly (V0 = U), 1 m per step, and crosses x = 5.5 m in step 6.
    auto cloud = make_cloud("[dust]\ndomain_half_width_m = 5.5\n" +
                            cluster_toml(0, 0, 0, 0, 0, 0, 1.0, w_resting) +
                            cluster_toml(0, 0, 10, 10, 0, 0, 50, w_moving));
    const auto air = uniform_air(10.0, 0.0, 0.0);
    const double initial = w_moving * grain_mass(d_moving) + w_resting * grain_mass(d_resting);
    CHECK(cloud->ledger().initial_kg == doctest::Approx(initial).epsilon(1e-14));
    const std::uint64_t resting_id = cloud->clusters().id[0];
    for (int n = 1; n <= 5; ++n) {
      cloud->step(dt, air);
      REQUIRE(cloud->clusters().size() == 2);
      CHECK(cloud->clusters().x[1] == doctest::Approx(n * 1.0).epsilon(1e-12));
    }
    CHECK(cloud->counters().exits == 0);
    CHECK(cloud->ledger().exited_kg == 0.0);
    cloud->step(dt, air);
    REQUIRE(cloud->clusters().size() == 1);
    CHECK(cloud->clusters().id[0] == resting_id);
    CHECK(cloud->counters().exits == 1);
    const auto l = cloud->ledger();
    MESSAGE("exited " << l.exited_kg << " kg, expected " << w_moving * grain_mass(d_moving)
                      << "; imbalance " << l.relative_imbalance());
    CHECK(std::abs(l.exited_kg - w_moving * grain_mass(d_moving)) <= 1e-12 * l.exited_kg);
    CHECK(l.mobilised_kg == 0.0);
    CHECK(l.resting_kg == doctest::Approx(w_resting * grain_mass(d_resting)).epsilon(1e-14));
    CHECK(l.relative_imbalance() < 1e-12);
  }
  SUBCASE("above dust.domain_top_m") {
    auto cloud = make_cloud("[dust]\ndomain_top_m = 15\n" +
                            cluster_toml(0, 0, 0, 0, 0, 0, 1.0, w_resting) +
                            cluster_toml(0, 0, 10, 0, 0, 20, 50, w_moving));
    const auto air = uniform_air(0.0, 0.0, 20.0);
    cloud->step(dt, air);  // z = 12
    cloud->step(dt, air);  // z ~ 14 (the grain settles slightly against the updraft)
    REQUIRE(cloud->clusters().size() == 2);
    cloud->step(dt, air);  // z ~ 16 > 15
    REQUIRE(cloud->clusters().size() == 1);
    const auto l = cloud->ledger();
    CHECK(std::abs(l.exited_kg - w_moving * grain_mass(d_moving)) <= 1e-12 * l.exited_kg);
    CHECK(l.relative_imbalance() < 1e-12);
  }
}

TEST_CASE("dust bed: mass weights give rho_p x packing x depth x L^2 split by the bins' mass fractions") {
  const double L = 2.0, depth = 0.1, packing = 0.5;
  const double bed_mass = kRhoP * packing * depth * L * L;  // 530 kg
  const long N = 100;
  const std::string bed = "[dust.bed]\nparticles = 100\nsize_m = 2.0\ndepth_m = 0.1\npacking = 0.5\n"
                          "center_m = [3.0, -2.0]\n";
  SUBCASE("one size") {
    const DustCloud cloud(dustwake::parse_case("[dust]\ndiameter_um = 100\n" + bed + "weights = \"mass\"\n"));
    const ClusterStore& s = cloud.clusters();
    REQUIRE(s.size() == std::size_t(N));
    double total = 0.0, total_here = 0.0;
    const double w = bed_mass / (double(N) * grain_mass(100e-6));
    for (std::size_t i = 0; i < s.size(); ++i) {
      total += s.mass(i);
      total_here += s.weight[i] * grain_mass(s.diameter[i]);
      CHECK(s.weight[i] == doctest::Approx(w).epsilon(1e-13));
      CHECK(s.state[i] == ClusterState::bed);
      CHECK(s.z[i] == 0.0);
      CHECK(std::abs(s.x[i] - 3.0) <= 0.5 * L);
      CHECK(std::abs(s.y[i] + 2.0) <= 0.5 * L);
    }
    MESSAGE("bed mass " << total << " kg, expected " << bed_mass);
    CHECK(std::abs(total - bed_mass) <= 1e-12 * bed_mass);
    CHECK(std::abs(total_here - bed_mass) <= 1e-12 * bed_mass);
    CHECK(std::abs(cloud.ledger().initial_kg - bed_mass) <= 1e-12 * bed_mass);
    CHECK(cloud.size_classes()[0].initial_weight == doctest::Approx(double(N) * w).epsilon(1e-13));
  }
  SUBCASE("two size bins") {
    const DustCloud cloud(dustwake::parse_case(
        "[dust]\n[[dust.size_bin]]\ndiameter_um = 10\nmass_fraction = 0.3\n"
        "[[dust.size_bin]]\ndiameter_um = 100\nmass_fraction = 0.7\n" + bed + "weights = \"mass\"\n"));
    const ClusterStore& s = cloud.clusters();
    REQUIRE(s.size() == std::size_t(2 * N));
    REQUIRE(cloud.size_classes().size() == 2);
    double per_class[2] = {0, 0}, total = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      per_class[s.size_class[i]] += s.mass(i);
      total += s.mass(i);
    }
    CHECK(std::abs(per_class[0] - 0.3 * bed_mass) <= 1e-12 * bed_mass);
    CHECK(std::abs(per_class[1] - 0.7 * bed_mass) <= 1e-12 * bed_mass);
    CHECK(std::abs(total - bed_mass) <= 1e-12 * bed_mass);
    CHECK(cloud.size_classes()[0].diameter_m == doctest::Approx(10e-6).epsilon(1e-15));
    // Every class rests on the same sites (paper 4.6: one layout for every size).
    for (std::size_t i = 0; i < std::size_t(N); ++i) {
      CHECK(s.x[i] == s.x[i + std::size_t(N)]);
      CHECK(s.y[i] == s.y[i + std::size_t(N)]);
    }
  }
  SUBCASE("unit weights") {
    const DustCloud cloud(dustwake::parse_case("[dust]\ndiameter_um = 100\n" + bed));
    const ClusterStore& s = cloud.clusters();
    REQUIRE(s.size() == std::size_t(N));
    for (std::size_t i = 0; i < s.size(); ++i) CHECK(s.weight[i] == 1.0);
    CHECK(cloud.ledger().initial_kg == doctest::Approx(double(N) * grain_mass(100e-6)).epsilon(1e-13));
  }
}

namespace {

// A made-up swirling outward flow (no rotor): about 10 m/s, enough to lift 100 um grains
// (6.5 m/s needed), with an up- and downdraft pattern.
void swirl(const double* p, std::size_t n, double* v) {
  for (std::size_t i = 0; i < n; ++i) {
    const double x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
    const double r = std::sqrt(x * x + y * y + 0.25);
    v[3 * i] = (9.0 * x - 5.0 * y) / r;
    v[3 * i + 1] = (9.0 * y + 5.0 * x) / r;
    v[3 * i + 2] = 2.0 * std::sin(x) * std::cos(y) * std::exp(-z);
  }
}

// 100 placed clusters spread over heights 0 to 0.5 m (half of them in the boundary layer) and,
// optionally, a bed of 300 sites.
std::string small_cloud(std::uint64_t seed, bool bed, bool turbulence) {
  std::string toml = "[run]\nseed = " + std::to_string(seed) + "\n[dust]\ndiameter_um = 100\nturbulence = " +
                     (turbulence ? "true" : "false") + "\n";
  if (bed) toml += "[dust.bed]\nparticles = 300\nsize_m = 6.0\ncenter_m = [0, 0]\n";
  for (int i = 0; i < 100; ++i) {
    const double a = 0.7 * i, r = 0.5 + 0.03 * i;
    toml += cluster_toml(r * std::cos(a), r * std::sin(a), 0.005 * i, 0, 0, 0, 100);
  }
  return toml;
}

std::unique_ptr<DustCloud> run_small_cloud(const std::string& toml, int steps) {
  auto cloud = make_cloud(toml);
  for (int n = 0; n < steps; ++n) {
    cloud->step(0.005, swirl);
    REQUIRE(cloud->ledger().relative_imbalance() < 1e-12);
  }
  return cloud;
}

bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool same_clouds(const DustCloud& a, const DustCloud& b) {
  const ClusterStore &s = a.clusters(), &t = b.clusters();
  return bit_identical(s.x, t.x) && bit_identical(s.y, t.y) && bit_identical(s.z, t.z) &&
         bit_identical(s.vx, t.vx) && bit_identical(s.vy, t.vy) && bit_identical(s.vz, t.vz) &&
         s.id == t.id && s.state == t.state;
}

}  // namespace

TEST_CASE("dust reproducibility: bit-identical for one seed with one or two threads and the seed drives the turbulence") {
  const int steps = 80;
  const std::string with_bed = small_cloud(7, true, true);
  const auto first = run_small_cloud(with_bed, steps);
  // Something happened: grains lifted off the bed and the placed ones moved.
  CHECK(first->counters().entrainments > 0);
  MESSAGE("entrainments " << first->counters().entrainments << ", depositions "
                          << first->counters().depositions << ", exits " << first->counters().exits);
  CHECK(same_clouds(*first, *run_small_cloud(with_bed, steps)));

  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = run_small_cloud(with_bed, steps);
  omp_set_num_threads(2);
  const auto two = run_small_cloud(with_bed, steps);
  omp_set_num_threads(saved);
  CHECK(same_clouds(*one, *two));
  CHECK(same_clouds(*one, *first));

  // Without a bed the layout does not depend on the seed: only the turbulence does.
  const auto seven = run_small_cloud(small_cloud(7, false, true), steps);
  const auto eight = run_small_cloud(small_cloud(8, false, true), steps);
  CHECK_FALSE(same_clouds(*seven, *eight));
  const auto seven_calm = run_small_cloud(small_cloud(7, false, false), steps);
  const auto eight_calm = run_small_cloud(small_cloud(8, false, false), steps);
  CHECK(same_clouds(*seven_calm, *eight_calm));
  CHECK_FALSE(same_clouds(*seven, *seven_calm));
}

namespace {

std::string case_error(const std::string& text) {
  try {
    dustwake::parse_case(text, {}, "test.toml");
  } catch (const dustwake::CaseError& e) {
    return e.what();
  }
  return "";
}

void check_error(const std::string& text, std::initializer_list<std::string> parts) {
  const std::string message = case_error(text);
  CHECK_MESSAGE(!message.empty(), "expected a CaseError, but the case parsed: " << text);
  for (const std::string& part : parts)
    CHECK_MESSAGE(message.find(part) != std::string::npos, "expected '" << part << "' in: " << message);
}

}  // namespace

TEST_CASE("dust case errors: ranges and exclusive keys and mass fractions and misspelt keys") {
  check_error("[dust]\ndiameter_um = 0\n", {"dust.diameter_um", "0.1", "10000"});
  check_error("[dust]\ndiameter_um = 2e4\n", {"dust.diameter_um", "0.1", "10000"});
  check_error("[dust]\n[[dust.cluster]]\ndiameter_um = 0.05\n", {"dust.cluster.0.diameter_um", "0.1"});
  check_error("[dust]\n[[dust.size_bin]]\ndiameter_um = 20000\nmass_fraction = 1\n",
              {"dust.size_bin.0.diameter_um", "10000"});
  check_error("[dust]\ndiameter_um = 10\n[[dust.size_bin]]\ndiameter_um = 10\nmass_fraction = 1\n",
              {"diameter_um", "size_bin", "not both"});
  check_error("[dust]\n[[dust.size_bin]]\ndiameter_um = 10\nmass_fraction = 0.5\n"
              "[[dust.size_bin]]\ndiameter_um = 100\nmass_fraction = 0.4\n",
              {"mass fractions", "0.9", "sum to 1"});
  check_error("[dust]\n[dust.bed]\nparticle = 5\n", {"dust.bed.particle", "did you mean 'dust.bed.particles'"});
  check_error("[dust]\n[dust.bed]\nweight = \"mass\"\n", {"did you mean 'dust.bed.weights'"});
  check_error("[dust]\n[dust.bed]\nweights = \"mas\"\n", {"dust.bed.weights", "unit", "mass"});
  check_error("[dust]\ndrag = \"newton\"\n", {"dust.drag", "stokes", "schiller_naumann"});
  check_error("[dust]\n[dust.bed]\npacking = 0.8\n", {"dust.bed.packing", "0.74"});
  // The edges of the diameter range are allowed, and fractions summing to 1 are accepted.
  CHECK(case_error("[dust]\ndiameter_um = 0.1\n").empty());
  CHECK(case_error("[dust]\ndiameter_um = 1e4\n").empty());
  CHECK(case_error("[dust]\n[[dust.size_bin]]\ndiameter_um = 10\nmass_fraction = 0.25\n"
                   "[[dust.size_bin]]\ndiameter_um = 100\nmass_fraction = 0.75\n")
            .empty());
}

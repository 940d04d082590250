// The dust velocity grid (dust.velocity_grid) against the direct evaluation on the real Bo105
// wake of the default case (examples/bo105_hige.toml): accuracy near the ground at several
// spacings, the error of holding the samples over refresh_steps steps, and the cost of a
// refresh, of the direct evaluation and of the interpolation at N points. The numbers of
// docs/architecture.md ("Dust velocity grid") come from this program.
//
//   cmake -B build -DDUSTWAKE_BUILD_BENCH=ON && cmake --build build --target velocity_grid_accuracy
//   build/bench/velocity_grid_accuracy [steps [collective_deg]]
//
// steps: wake steps before measuring (default 255, 1.5 s, 10.6 turns: the 10-turn wake has
// reached the ground and spread); collective_deg: the held collective (default: trimmed out of
// ground effect as `dustwake run` does). Threads: OMP_NUM_THREADS.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/simulation.hpp"
#include "sim/velocity_grid.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using dustwake::AirVelocity;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Errors {
  double rms_relative = 0.0;  // ||e|| / ||u|| over all points
  double max_abs = 0.0;       // max |e_i|, m/s
  double max_relative = 0.0;  // max |e_i| / |u_i| over points with |u_i| >= 2 m/s
  double p99_relative = 0.0;  // 99th percentile of the same
  double rms_speed = 0.0;
};

Errors compare(const std::vector<double>& got, const std::vector<double>& exact) {
  Errors e;
  double num = 0.0, den = 0.0;
  std::vector<double> rel;
  for (std::size_t i = 0; i < exact.size() / 3; ++i) {
    const double* a = got.data() + 3 * i;
    const double* b = exact.data() + 3 * i;
    const double err = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    const double speed = std::hypot(b[0], b[1], b[2]);
    num += err * err;
    den += speed * speed;
    e.max_abs = std::max(e.max_abs, err);
    if (speed >= 2.0) rel.push_back(err / speed);
  }
  e.rms_relative = std::sqrt(num / den);
  e.rms_speed = std::sqrt(den / double(exact.size() / 3));
  if (!rel.empty()) {
    std::sort(rel.begin(), rel.end());
    e.max_relative = rel.back();
    e.p99_relative = rel[std::size_t(0.99 * double(rel.size() - 1))];
  }
  return e;
}

// n points uniform over the square |x|, |y| <= half at height z (or z uniform in [z0, z1]).
std::vector<double> points(std::size_t n, double half, double z0, double z1, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-half, half), z(z0, z1);
  std::vector<double> p(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    p[3 * i] = xy(rng);
    p[3 * i + 1] = xy(rng);
    p[3 * i + 2] = z1 > z0 ? z(rng) : z0;
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 255;
  dustwake::Case c = dustwake::parse_case(dustwake::default_case_text(), {}, "bo105_hige.toml");
  double collective = 0.0;
  if (argc > 2) {
    collective = std::atof(argv[2]);
  } else {
    const auto t0 = Clock::now();
    collective = dustwake::trim_collectives_out_of_ground_effect(c).front();
    std::printf("trimmed out of ground effect in %.1f s\n", seconds_since(t0));
  }
  c.rotors.front().collective_deg = collective;
  c.rotors.front().trim_thrust_N.reset();
  dustwake::Simulation sim(c);
  const auto t0 = Clock::now();
  while (sim.steps() < steps) sim.step();
  std::printf("collective %.4f deg, %ld steps (t = %.3f s) in %.1f s, %zu markers, %d threads\n",
              collective, steps, sim.time(), seconds_since(t0), sim.markers(),
              omp_get_max_threads());
  const AirVelocity direct = [&sim](const double* p, std::size_t n, double* v) {
    sim.velocity(p, n, v);
  };
  const double delta = c.bl_thickness_m(), R = c.rotors.front().radius_m;
  const double bed_half = 0.5 * c.dust->bed->size_m;

  // Accuracy: the bed's points at z = delta (what a resting cluster asks), and points in the
  // air from 0.5 to 3 m; over the whole bed and within 3 R of the hub axis (where the
  // groundwash is strong: |x|, |y| <= 3 R).
  struct Set {
    const char* name;
    std::vector<double> p;
  };
  std::vector<Set> sets{{"bed, z = delta", points(20000, bed_half, delta, delta, 1)},
                        {"bed, z 0.5-3 m", points(20000, bed_half, 0.5, 3.0, 2)},
                        {"|x|,|y|<3R, z = delta", points(20000, 3 * R, delta, delta, 3)},
                        {"|x|,|y|<3R, z 0.5-3 m", points(20000, 3 * R, 0.5, 3.0, 4)}};
  // Points at least 1 m from every filament of the wake and its image in z = 0 (the cores are
  // a few cm to ~0.3 m): where the field is smooth on the spacing, the error must fall as
  // the spacing squared.
  const std::vector<dustwake::FilamentSnapshot> wake = sim.wake_snapshot();
  const auto far_from_filaments = [&](const double* q) {
    for (const dustwake::FilamentSnapshot& f : wake)
      for (std::size_t k = 0; k + 1 < f.points.size(); ++k)
        for (const double image : {1.0, -1.0}) {
          const double ax = f.points[k][0], ay = f.points[k][1], az = image * f.points[k][2];
          const double ux = f.points[k + 1][0] - ax, uy = f.points[k + 1][1] - ay,
                       uz = image * f.points[k + 1][2] - az;
          const double wx = q[0] - ax, wy = q[1] - ay, wz = q[2] - az;
          const double l2 = ux * ux + uy * uy + uz * uz;
          const double t =
              l2 > 0.0 ? std::clamp((wx * ux + wy * uy + wz * uz) / l2, 0.0, 1.0) : 0.0;
          if (std::hypot(wx - t * ux, wy - t * uy, wz - t * uz) < 1.0) return false;
        }
    return true;
  };
  for (std::size_t k : {std::size_t(2), std::size_t(3)}) {
    Set far{k == 2 ? "3R, z = delta, >1 m off" : "3R, z 0.5-3 m, >1 m off", {}};
    for (std::size_t i = 0; i < sets[k].p.size() / 3; ++i)
      if (far_from_filaments(&sets[k].p[3 * i]))
        far.p.insert(far.p.end(), &sets[k].p[3 * i], &sets[k].p[3 * i] + 3);
    std::printf("%s: %zu of %zu points are more than 1 m from every filament\n", sets[k].name,
                far.p.size() / 3, sets[k].p.size() / 3);
    sets.push_back(std::move(far));
  }
  std::vector<std::vector<double>> exact;
  for (const Set& s : sets) {
    exact.emplace_back(s.p.size());
    direct(s.p.data(), s.p.size() / 3, exact.back().data());
  }
  // Lift-off decisions of 100 um grains at z = delta: u(delta) against the outer speed needed
  // (SPEC 2: 6.5 m/s at delta = 0.25 m), horizontal speed as DustCloud uses it.
  const double needed = 6.5;
  std::printf("\n%-24s %6s %6s %9s %9s %9s %9s %9s %8s\n", "points", "dx m", "dz m", "nodes",
              "rms rel", "max|e|", "max rel", "p99 rel", "flips");
  for (const auto& [dx, dz] : std::vector<std::pair<double, double>>{
           {1.0, 0.5}, {0.5, 0.5}, {0.5, 0.25}, {0.25, 0.25}, {0.25, 0.125}}) {
    dustwake::Case g = c;
    g.dust->velocity_grid = dustwake::VelocityGridSettings{};
    g.dust->velocity_grid->spacing_m = dx;
    g.dust->velocity_grid->vertical_spacing_m = dz;
    dustwake::sim::VelocityGrid grid(dustwake::sim::velocity_grid_layout(g));
    const auto ts = Clock::now();
    grid.sample(direct);
    const double refresh = seconds_since(ts);
    for (std::size_t k = 0; k < sets.size(); ++k) {
      std::vector<double> got(sets[k].p.size());
      grid.velocity(sets[k].p.data(), sets[k].p.size() / 3, got.data(), direct);
      const Errors e = compare(got, exact[k]);
      long flips = 0;
      if (!sets[k].p.empty() && sets[k].p[2] == delta)
        for (std::size_t i = 0; i < got.size() / 3; ++i)
          flips += (std::hypot(got[3 * i], got[3 * i + 1]) > needed) !=
                   (std::hypot(exact[k][3 * i], exact[k][3 * i + 1]) > needed);
      std::printf("%-24s %6.3f %6.3f %9zu %9.2e %9.3f %9.2e %9.2e %8ld\n", sets[k].name, dx, dz,
                  grid.node_count(), e.rms_relative, e.max_abs, e.max_relative, e.p99_relative,
                  flips);
    }
    std::printf("  (refresh %.3f s; rms speed at z = delta in 3 R: %.2f m/s)\n", refresh,
                compare(exact[2], exact[2]).rms_speed);
  }

  // Holding: samples of this step against the direct evaluation 1 .. 6 steps later (default
  // spacing), within 3 R.
  {
    dustwake::Case g = c;
    g.dust->velocity_grid = dustwake::VelocityGridSettings{};
    dustwake::sim::VelocityGrid grid(dustwake::sim::velocity_grid_layout(g));
    grid.sample(direct);
    std::printf("\nheld samples (default spacing) against the direct evaluation later:\n");
    for (int later = 1; later <= 6; ++later) {
      sim.step();
      for (std::size_t k : {std::size_t(2), std::size_t(3)}) {
        std::vector<double> got(sets[k].p.size()), now(sets[k].p.size());
        grid.velocity(sets[k].p.data(), sets[k].p.size() / 3, got.data(), direct);
        direct(sets[k].p.data(), sets[k].p.size() / 3, now.data());
        const Errors e = compare(got, now);
        std::printf("  %d step(s) later, %-24s rms rel %.3e, p99 rel %.3e\n", later,
                    sets[k].name, e.rms_relative, e.p99_relative);
      }
    }
  }

  // Cost at N points spread over the bed and up to 3 m (default grid).
  {
    dustwake::Case g = c;
    g.dust->velocity_grid = dustwake::VelocityGridSettings{};
    dustwake::sim::VelocityGrid grid(dustwake::sim::velocity_grid_layout(g));
    auto ts = Clock::now();
    grid.sample(direct);
    const double refresh = seconds_since(ts);
    std::printf("\ncost, default grid (%zu nodes): refresh %.3f s\n", grid.node_count(), refresh);
    for (std::size_t n : {std::size_t(10000), std::size_t(100000), std::size_t(1000000)}) {
      const std::vector<double> p = points(n, bed_half, delta, 3.0, 9);
      std::vector<double> v(p.size());
      ts = Clock::now();
      grid.velocity(p.data(), n, v.data(), direct);
      const double interp = seconds_since(ts);
      double d = -1.0;
      if (n <= 100000) {
        ts = Clock::now();
        direct(p.data(), n, v.data());
        d = seconds_since(ts);
      }
      std::printf("  N = %7zu: direct %.3f s, interpolated %.4f s\n", n, d, interp);
    }
  }
  return 0;
}

// A flight simulator's 60 Hz frame loop with a time budget (dw_sim_step_budget(), issue 23
// item 8) against the same loop without one (dw_sim_step()), on the default case
// (examples/bo105_hige.toml) and on the realtime preset (examples/bo105_hige_realtime.toml).
// A plain program, not a Google Benchmark case: one run takes a trim and a few hundred
// internal steps of the full case, too long to repeat.
//
//   frame_budget [simulated_s = 2] [budget_ms = 5] [case.toml ...]
//
// Each case is created (and trimmed) once; its state at t = 0 is saved, the plain loop run,
// the state restored and the budgeted loop run from the same start. Per loop it prints the
// frames' wall time (mean, max, the fraction over the budget: a frame "overran" when its
// call took longer than budget_ms of wall time), the lag behind_s (mean and max over the
// frames, and at the end), the internal steps taken, and the budgeted loop's numbers over
// the plain loop's from the same run. The wall clock counts the time other processes had the
// cores; the CPU time of the process (bench/cpu_clock.hpp) is printed beside it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cpu_clock.hpp"
#include "dustwake.h"

namespace {

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void check(dw_status s, const dw_sim* sim, const char* what) {
  if (s == DW_OK) return;
  std::fprintf(stderr, "frame_budget: %s: %s (%s)\n", what, dw_status_string(s), dw_last_error(sim));
  std::exit(1);
}

struct Loop {
  double mean_ms = 0.0, max_ms = 0.0, cpu_ms = 0.0;  // per frame
  double overran = 0.0;                              // fraction of frames over the budget
  double mean_lag_s = 0.0, max_lag_s = 0.0, end_lag_s = 0.0;
  double simulated_s = 0.0;
  long steps = 0;
};

// `frames` frames of 1/60 s from the handle's present state; budget_s < 0: dw_sim_step().
Loop run(dw_sim* sim, int frames, double budget_s, double overrun_s) {
  Loop l;
  double dt = 0.0;
  check(dw_sim_internal_step(sim, &dt), sim, "dw_sim_internal_step");
  const double cpu0 = dustwake::bench::cpu_seconds();
  int over = 0;
  for (int f = 0; f < frames; ++f) {
    const double t0 = wall_seconds();
    double behind = 0.0;
    if (budget_s < 0.0) {
      check(dw_sim_step(sim, 1.0 / 60.0), sim, "dw_sim_step");
      check(dw_sim_behind(sim, &behind), sim, "dw_sim_behind");
    } else {
      check(dw_sim_step_budget(sim, 1.0 / 60.0, budget_s, &behind), sim, "dw_sim_step_budget");
    }
    const double wall = wall_seconds() - t0;
    l.mean_ms += 1e3 * wall / frames;
    l.max_ms = std::max(l.max_ms, 1e3 * wall);
    over += wall > overrun_s ? 1 : 0;
    l.mean_lag_s += behind / frames;
    l.max_lag_s = std::max(l.max_lag_s, behind);
    l.end_lag_s = behind;
  }
  l.cpu_ms = 1e3 * (dustwake::bench::cpu_seconds() - cpu0) / frames;
  l.overran = double(over) / frames;
  check(dw_sim_time(sim, &l.simulated_s), sim, "dw_sim_time");
  l.steps = std::lround(l.simulated_s / dt);
  return l;
}

void print(const char* name, const Loop& l) {
  std::printf("  %-9s frame wall ms mean %8.2f max %8.2f | CPU ms %8.2f | overran %5.3f | "
              "lag s mean %7.4f max %7.4f end %7.4f | steps %5ld | simulated %.4f s\n",
              name, l.mean_ms, l.max_ms, l.cpu_ms, l.overran, l.mean_lag_s, l.max_lag_s,
              l.end_lag_s, l.steps, l.simulated_s);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const double simulated = argc > 1 ? std::atof(argv[1]) : 2.0;
  const double budget = (argc > 2 ? std::atof(argv[2]) : 5.0) * 1e-3;
  std::vector<std::string> cases;
  for (int i = 3; i < argc; ++i) cases.push_back(argv[i]);
  if (cases.empty())
    cases = {DUSTWAKE_SOURCE_DIR "/examples/bo105_hige.toml",
             DUSTWAKE_SOURCE_DIR "/examples/bo105_hige_realtime.toml"};
  const int frames = std::max(1, int(simulated * 60.0 + 0.5));
  std::printf("frame_budget: %d frames of 1/60 s, budget %.1f ms\n", frames, 1e3 * budget);
  for (const std::string& path : cases) {
    const double c0 = wall_seconds();
    dw_sim* sim = nullptr;
    check(dw_sim_create_from_file(path.c_str(), &sim), nullptr, "dw_sim_create_from_file");
    double dt = 0.0;
    check(dw_sim_internal_step(sim, &dt), sim, "dw_sim_internal_step");
    std::printf("%s: created (trimmed) in %.1f s wall, internal step %.2f ms\n", path.c_str(),
                wall_seconds() - c0, 1e3 * dt);
    std::fflush(stdout);
    size_t size = 0;
    check(dw_sim_state_size(sim, &size), sim, "dw_sim_state_size");
    std::vector<unsigned char> start(size);
    check(dw_sim_get_state(sim, start.data(), size, &size), sim, "dw_sim_get_state");
    const Loop plain = run(sim, frames, -1.0, budget);
    check(dw_sim_set_state(sim, start.data(), size), sim, "dw_sim_set_state");
    const Loop budgeted = run(sim, frames, budget, budget);
    print("plain", plain);
    print("budgeted", budgeted);
    std::printf("  budgeted / plain: frame wall %.3f, max frame wall %.3f, CPU %.3f, "
                "simulated time %.3f; overran %.3f against %.3f\n",
                budgeted.mean_ms / plain.mean_ms, budgeted.max_ms / plain.max_ms,
                budgeted.cpu_ms / plain.cpu_ms, budgeted.simulated_s / plain.simulated_s,
                budgeted.overran, plain.overran);
    dw_sim_destroy(sim);
  }
  return 0;
}

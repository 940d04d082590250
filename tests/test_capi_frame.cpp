// The C API's frame-loop calls (capi/dustwake.h: Wind, Frames with a time budget, Queries for
// a host): the wind set at run time reaches the wake, the blades, the velocity and the dust
// and is part of the state; a budgeted step keeps both clocks consistent, catches up, and
// takes the plain run's internal steps; the geometry, moving-cluster and loads-time queries.
//
// The cases are test_capi.cpp's tiny ones (one wake turn at 30 deg steps, 10 stations): each
// test case takes a few dozen internal steps. No wall time is asserted anywhere.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "capi_handle.hpp"
#include "dustwake.h"
#include "dustwake/case.hpp"
#include "dustwake/simulation.hpp"

namespace {

using dustwake::testing::Handle;
using dustwake::testing::rotor_case;
using dustwake::testing::wind_dust_case;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// No rotor, still air, one 100 um grain at rest 3 m up (with `grid`: inside a velocity grid
// sampled once in 1000 steps, so that only a new sampling can show it a new wind).
std::string still_grain_case(bool grid) {
  return std::string("[dust]\ndiameter_um = 100\ndomain_half_width_m = 50.0\n"
                     "[[dust.cluster]]\nposition_m = [0.0, 0.0, 3.0]\n"
                     "velocity_mps = [0.0, 0.0, 0.0]\ndiameter_um = 100\n") +
         (grid ? "[dust.velocity_grid]\nrefresh_steps = 1000\nhalf_width_m = 4.0\n"
                 "spacing_m = 1.0\nvertical_spacing_m = 1.0\nheight_m = 6.0\n"
               : "");
}

bool contains(const char* text, const std::string& part) {
  return std::string(text).find(part) != std::string::npos;
}

void ok(dw_status s, const dw_sim* sim) {
  INFO(std::string(dw_last_error(sim)));
  REQUIRE(s == DW_OK);
}

double sim_time(const dw_sim* sim) {
  double t = -1.0;
  ok(dw_sim_time(sim, &t), sim);
  return t;
}

double requested_time(const dw_sim* sim) {
  double t = -1.0;
  ok(dw_sim_requested_time(sim, &t), sim);
  return t;
}

double internal_step(const dw_sim* sim) {
  double dt = -1.0;
  ok(dw_sim_internal_step(sim, &dt), sim);
  return dt;
}

double lag(const dw_sim* sim) {
  double b = -1.0;
  ok(dw_sim_behind(sim, &b), sim);
  return b;
}

double thrust(const dw_sim* sim) {
  double t = 0, q = 0, p = 0, ct = 0;
  ok(dw_sim_rotor_loads(sim, 0, &t, &q, &p, &ct), sim);
  return t;
}

std::vector<double> wind(const dw_sim* sim) {
  std::vector<double> w(3, kNaN);
  ok(dw_sim_wind(sim, w.data()), sim);
  return w;
}

std::vector<unsigned char> state_of(const dw_sim* sim) {
  size_t size = 0;
  ok(dw_sim_state_size(sim, &size), sim);
  std::vector<unsigned char> bytes(size);
  size_t written = 0;
  ok(dw_sim_get_state(sim, bytes.data(), bytes.size(), &written), sim);
  REQUIRE(written == size);
  return bytes;
}

// Thrust after each of `frames` 60 Hz frames, then the velocity at a few points, as doubles.
std::vector<double> fingerprint(dw_sim* sim, int frames) {
  std::vector<double> out;
  for (int f = 0; f < frames; ++f) {
    ok(dw_sim_step(sim, 1.0 / 60.0), sim);
    out.push_back(thrust(sim));
  }
  const double pts[] = {0.0, 0.0, 2.0, 3.0, 1.0, 0.5, -4.0, 2.0, 7.0};
  double vel[9];
  ok(dw_sim_velocity(sim, 3, pts, vel), sim);
  out.insert(out.end(), vel, vel + 9);
  return out;
}

// The first cluster's x velocity, m/s.
double first_u(const dw_sim* sim) {
  size_t n = 0;
  ok(dw_sim_cluster_count(sim, &n), sim);
  REQUIRE(n >= 1);
  std::vector<double> u(n);
  ok(dw_sim_export_clusters(sim, n, nullptr, nullptr, nullptr, u.data(), nullptr, nullptr,
                            nullptr, nullptr, nullptr),
     sim);
  return u[0];
}

}  // namespace

TEST_CASE("capi frame: the wind set at run time is the velocity far from the rotor") {
  Handle h(rotor_case());
  CHECK(wind(h) == std::vector<double>{0.0, 0.0, 0.0});
  ok(dw_sim_step(h, 1.0 / 60.0), h);
  const double w[3] = {3.0, -2.0, 0.5};
  ok(dw_sim_set_wind(h, w), h);
  CHECK(wind(h) == std::vector<double>{3.0, -2.0, 0.5});
  const double far[] = {500.0, 0.0, 10.0, 0.0, -500.0, 300.0};
  double v[6];
  ok(dw_sim_velocity(h, 2, far, v), h);
  for (int p = 0; p < 2; ++p)
    for (int k = 0; k < 3; ++k) CHECK(std::abs(v[3 * p + k] - w[k]) < 1e-3);
  ok(dw_sim_step(h, 1.0 / 60.0), h);  // the wake moved in it, and still far away it is the wind
  ok(dw_sim_velocity(h, 2, far, v), h);
  for (int p = 0; p < 2; ++p)
    for (int k = 0; k < 3; ++k) CHECK(std::abs(v[3 * p + k] - w[k]) < 1e-3);
}

TEST_CASE("capi frame: a bad wind is refused with the key's range and changes nothing") {
  Handle h(rotor_case("[air]\nwind_mps = [1.0, 0.0, 0.0]\n"));
  ok(dw_sim_step(h, 1.0 / 60.0), h);
  const std::vector<unsigned char> before = state_of(h);
  const double too_fast[3] = {0.0, 100.5, 0.0};
  CHECK(dw_sim_set_wind(h, too_fast) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(h), "wind_mps[1] = 100.5"));
  CHECK(contains(dw_last_error(h), "air.wind_mps"));
  CHECK(contains(dw_last_error(h), "[-100, 100]"));
  const double not_a_number[3] = {2.0, 0.0, kNaN};
  CHECK(dw_sim_set_wind(h, not_a_number) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(h), "wind_mps[2]"));
  const double infinite[3] = {-kInf, 0.0, 0.0};
  CHECK(dw_sim_set_wind(h, infinite) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_set_wind(h, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_wind(h, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_set_wind(nullptr, too_fast) == DW_ERR_NULL);
  CHECK(wind(h) == std::vector<double>{1.0, 0.0, 0.0});
  CHECK(state_of(h) == before);
  const double edge[3] = {100.0, -100.0, 0.0};  // the range is closed
  CHECK(dw_sim_set_wind(h, edge) == DW_OK);
}

TEST_CASE("capi frame: a wind set to the case's value is the run never set; another changes it") {
  const std::string text = rotor_case("[air]\nwind_mps = [2.0, 1.0, -0.5]\n");
  Handle plain(text), set(text), other(text);
  const double same[3] = {2.0, 1.0, -0.5}, changed[3] = {6.0, 1.0, -0.5};
  ok(dw_sim_set_wind(set, same), set);
  ok(dw_sim_set_wind(other, changed), other);
  const std::vector<double> a = fingerprint(plain, 4), b = fingerprint(set, 4),
                            c = fingerprint(other, 4);
  CHECK(a == b);
  CHECK(state_of(plain) == state_of(set));
  CHECK(a[0] != c[0]);  // the blades' sections see the wind in the first step
  CHECK(a.back() != c.back());
}

TEST_CASE("capi frame: setting the wind before the first step is the case with that wind") {
  // An impulsive start has no seeded wake, so every use of the wind is a step's: markers,
  // far wake (the one-turn wake grows one within 14 steps), sections and velocity.
  const std::string start = "[wake]\nazimuth_step_deg = 30.0\nturns = 1.0\nstart = \"impulsive\"\n";
  auto text = [&](const std::string& air) {
    return air + "[run]\nthreads = 1\n"
                 "[[rotor]]\nblades = 4\nradius_m = 4.912\nchord_m = 0.27\nroot_cutout = 0.22\n"
                 "twist_deg = -6.2\nrpm = 424.0\nhub_m = [0.0, 0.0, 6.0]\ncollective_deg = 7.0\n"
                 "stations = 10\n" + start + "[ground]\nimages = true\n";
  };
  dustwake::Simulation in_case(dustwake::parse_case(text("[air]\nwind_mps = [4.0, -1.0, 0.0]\n")));
  dustwake::Simulation set(dustwake::parse_case(text("")));
  set.set_wind({4.0, -1.0, 0.0});
  for (int k = 0; k < 14; ++k) {
    in_case.step();
    set.step();
  }
  CHECK(in_case.save_state() == set.save_state());
  CHECK(in_case.rotor_results()[0].thrust_N == set.rotor_results()[0].thrust_N);
}

TEST_CASE("capi frame: the dust moves in the new wind, through a velocity grid too") {
  for (const bool grid : {false, true}) {
    CAPTURE(grid);
    Handle still(still_grain_case(grid)), windy(still_grain_case(grid));
    ok(dw_sim_step(still, 0.05), still);
    ok(dw_sim_step(windy, 0.05), windy);  // the grid (if any) is sampled in still air here
    const double w[3] = {10.0, 0.0, 0.0};
    ok(dw_sim_set_wind(windy, w), windy);
    ok(dw_sim_step(still, 0.2), still);
    ok(dw_sim_step(windy, 0.2), windy);
    CHECK(std::abs(first_u(still)) < 1e-9);
    CHECK(first_u(windy) > 5.0);  // a 100 um grain relaxes to the air in about 0.08 s
  }
}

TEST_CASE("capi frame: the wind is part of the state") {
  Handle h(rotor_case()), fresh(rotor_case());
  ok(dw_sim_step(h, 2.0 / 60.0), h);
  const double w1[3] = {5.0, 0.0, -1.0}, w2[3] = {-3.0, 2.0, 0.0};
  ok(dw_sim_set_wind(h, w1), h);  // at frame k
  ok(dw_sim_step(h, 1.0 / 60.0), h);
  const std::vector<unsigned char> saved = state_of(h);  // at frame k + 1
  const std::vector<double> after = fingerprint(h, 2);
  ok(dw_sim_set_wind(h, w2), h);
  ok(dw_sim_set_state(h, saved.data(), saved.size()), h);
  CHECK(wind(h) == std::vector<double>{5.0, 0.0, -1.0});
  CHECK(fingerprint(h, 2) == after);
  ok(dw_sim_set_state(fresh, saved.data(), saved.size()), fresh);
  CHECK(wind(fresh) == std::vector<double>{5.0, 0.0, -1.0});
  CHECK(fingerprint(fresh, 2) == after);
}

TEST_CASE("capi frame: a zero budget takes one internal step a call and the lag is recovered") {
  Handle budgeted(rotor_case()), stepped(rotor_case());
  const double dt = internal_step(budgeted);
  double requested = 0.0;
  for (dw_sim* sim : {budgeted.sim, stepped.sim}) {
    requested = 0.0;
    for (int f = 0; f < 8; ++f) {
      const double t0 = sim_time(sim);
      double behind = -1.0;
      ok(dw_sim_step_budget(sim, 1.0 / 60.0, 0.0, &behind), sim);
      requested += 1.0 / 60.0;
      const double t1 = sim_time(sim);
      CHECK(std::lround((t1 - t0) / dt) == 1);  // a 16.7 ms frame owes at least one step
      CHECK(requested_time(sim) == requested);
      CHECK(behind == std::max(0.0, requested - t1));
      CHECK(lag(sim) == behind);
      const double steps = t1 / dt;
      CHECK(std::abs(steps - std::round(steps)) < 1e-9);  // whole internal steps
    }
    CHECK(lag(sim) > 3.0 * dt);  // 8 frames of 16.7 ms owe 11 steps of 11.8 ms
  }
  // Catching up: zero-budget calls of a negligible dt, one step each, or one plain step.
  int calls = 0;
  double behind = lag(budgeted);
  while (behind >= dt && calls < 10) {
    ok(dw_sim_step_budget(budgeted, 1e-9, 0.0, &behind), budgeted);
    ++calls;
  }
  CHECK(calls == 3);
  ok(dw_sim_step(stepped, 1e-9), stepped);
  CHECK(lag(stepped) < dt);
  CHECK(sim_time(stepped) == sim_time(budgeted));
  CHECK(thrust(stepped) == thrust(budgeted));
}

TEST_CASE("capi frame: a budgeted run that has caught up is bit for bit the plain run") {
  Handle plain(rotor_case()), zero(rotor_case()), ample(rotor_case());
  for (int f = 0; f < 6; ++f) {
    ok(dw_sim_step(plain, 1.0 / 60.0), plain);
    ok(dw_sim_step_budget(zero, 1.0 / 60.0, 0.0, nullptr), zero);
    double behind = -1.0;
    ok(dw_sim_step_budget(ample, 1.0 / 60.0, 1e6, &behind), ample);
    CHECK(thrust(ample) == thrust(plain));  // an ample budget is never spent: the plain call
    CHECK(behind == lag(plain));
  }
  CHECK(sim_time(zero) < sim_time(plain));
  ok(dw_sim_advance_to(zero, requested_time(zero)), zero);  // owed steps, same requested time
  CHECK(sim_time(zero) == sim_time(plain));
  CHECK(thrust(zero) == thrust(plain));
  CHECK(state_of(zero) == state_of(plain));
  CHECK(state_of(ample) == state_of(plain));
}

TEST_CASE("capi frame: a bad dt_s or max_wall_s is refused and changes nothing") {
  Handle h(rotor_case());
  ok(dw_sim_step_budget(h, 1.0 / 60.0, 0.0, nullptr), h);
  const std::vector<unsigned char> before = state_of(h);
  double behind = 42.0;
  CHECK(dw_sim_step_budget(h, 0.0, 1.0, &behind) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(h), "dt_s"));
  CHECK(dw_sim_step_budget(h, kNaN, 1.0, &behind) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_step_budget(h, 0.01, -1e-3, &behind) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(h), "max_wall_s"));
  CHECK(contains(dw_last_error(h), ">= 0"));
  CHECK(dw_sim_step_budget(h, 0.01, kNaN, &behind) == DW_ERR_ARGUMENT);
  CHECK(dw_sim_step_budget(h, 0.01, kInf, &behind) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(h), "max_wall_s"));
  CHECK(dw_sim_step_budget(nullptr, 0.01, 1.0, &behind) == DW_ERR_NULL);
  CHECK(dw_sim_behind(h, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_behind(nullptr, &behind) == DW_ERR_NULL);
  CHECK(behind == 42.0);
  CHECK(state_of(h) == before);
  // The hub check of dw_sim_advance_to() holds for the steps a budgeted call owes.
  const double pos[3] = {0.0, 0.0, 1.0}, down[3] = {0.0, 0.0, -100.0};
  ok(dw_sim_set_hub_motion(h, 0, pos, down), h);
  const std::vector<unsigned char> flying = state_of(h);
  CHECK(dw_sim_step_budget(h, 0.1, 0.0, &behind) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(h), "below the ground"));
  CHECK(state_of(h) == flying);
}

TEST_CASE("capi frame: rotor geometry is the case's and follows the controls") {
  Handle h(rotor_case());
  double radius = 0, chord = 0, rpm = 0, collective = 0, hub[3] = {0, 0, 0};
  int blades = 0;
  ok(dw_sim_rotor_geometry(h, 0, &radius, &blades, &chord, hub, &rpm, &collective), h);
  CHECK(radius == 4.912);
  CHECK(blades == 4);
  CHECK(chord == 0.27);
  CHECK(hub[0] == 0.0);
  CHECK(hub[1] == 0.0);
  CHECK(hub[2] == 4.912);
  CHECK(rpm == 424.0);
  CHECK(collective == doctest::Approx(7.0).epsilon(1e-14));
  ok(dw_sim_rotor_geometry(h, 0, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr), h);
  CHECK(dw_sim_rotor_geometry(h, 1, &radius, &blades, &chord, hub, &rpm, &collective) ==
        DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(h), "rotor = 1"));
  CHECK(dw_sim_rotor_geometry(nullptr, 0, &radius, nullptr, nullptr, nullptr, nullptr, nullptr) ==
        DW_ERR_NULL);
  // Flown and set: the hub at the requested time, the new rpm and collective.
  const double pos[3] = {1.0, 2.0, 5.0}, vel[3] = {10.0, 0.0, 0.0};
  ok(dw_sim_set_hub_motion(h, 0, pos, vel), h);
  ok(dw_sim_set_collective(h, 0, 8.5), h);
  ok(dw_sim_set_rpm(h, 0, 400.0), h);
  ok(dw_sim_step(h, 0.02), h);
  double expected[3], v[3];
  ok(dw_sim_hub_motion(h, 0, expected, v), h);
  ok(dw_sim_rotor_geometry(h, 0, nullptr, nullptr, nullptr, hub, &rpm, &collective), h);
  CHECK(hub[0] == expected[0]);
  CHECK(hub[0] == doctest::Approx(1.2));
  CHECK(hub[2] == expected[2]);
  CHECK(rpm == 400.0);
  CHECK(collective == doctest::Approx(8.5).epsilon(1e-14));
}

TEST_CASE("capi frame: the moving export is the full export filtered by state") {
  Handle h(wind_dust_case());
  ok(dw_sim_step(h, 0.03), h);
  size_t all = 0, moving = 0;
  ok(dw_sim_cluster_count(h, &all), h);
  ok(dw_sim_moving_cluster_count(h, &moving), h);
  REQUIRE(moving > 0);
  REQUIRE(moving < all);
  std::vector<std::vector<double>> full(8, std::vector<double>(all)), mine(8, std::vector<double>(moving));
  std::vector<int> full_state(all), mine_state(moving);
  ok(dw_sim_export_clusters(h, all, full[0].data(), full[1].data(), full[2].data(),
                            full[3].data(), full[4].data(), full[5].data(), full[6].data(),
                            full[7].data(), full_state.data()),
     h);
  ok(dw_sim_export_moving_clusters(h, moving, mine[0].data(), mine[1].data(), mine[2].data(),
                                   mine[3].data(), mine[4].data(), mine[5].data(),
                                   mine[6].data(), mine[7].data(), mine_state.data()),
     h);
  std::vector<std::vector<double>> filtered(8);
  std::vector<int> filtered_state;
  for (size_t i = 0; i < all; ++i) {
    if (full_state[i] != DW_CLUSTER_BOUNDARY_LAYER && full_state[i] != DW_CLUSTER_AIRBORNE) continue;
    for (int a = 0; a < 8; ++a) filtered[a].push_back(full[a][i]);
    filtered_state.push_back(full_state[i]);
  }
  CHECK(mine == filtered);
  CHECK(mine_state == filtered_state);
  // Too small: refused, nothing written; NULL arrays are skipped.
  std::vector<double> x(moving, -7.0);
  CHECK(dw_sim_export_moving_clusters(h, moving - 1, x.data(), nullptr, nullptr, nullptr, nullptr,
                                      nullptr, nullptr, nullptr, nullptr) == DW_ERR_ARGUMENT);
  CHECK(contains(dw_last_error(h), "dw_sim_moving_cluster_count"));
  CHECK(x == std::vector<double>(moving, -7.0));
  ok(dw_sim_export_moving_clusters(h, moving, nullptr, nullptr, nullptr, nullptr, nullptr,
                                   nullptr, nullptr, nullptr, nullptr),
     h);
  CHECK(dw_sim_moving_cluster_count(h, nullptr) == DW_ERR_NULL);
  // Without dust: none, and an export of capacity 0 is fine.
  Handle rotor(rotor_case());
  ok(dw_sim_moving_cluster_count(rotor, &moving), rotor);
  CHECK(moving == 0);
  ok(dw_sim_export_moving_clusters(rotor, 0, nullptr, nullptr, nullptr, nullptr, nullptr,
                                   nullptr, nullptr, nullptr, nullptr),
     rotor);
}

TEST_CASE("capi frame: the loads' time is the start of the last internal step") {
  Handle h(rotor_case());
  double t = -1.0;
  CHECK(dw_sim_loads_time(h, &t) == DW_ERR_STATE);
  CHECK(contains(dw_last_error(h), "first internal step"));
  CHECK(dw_sim_loads_time(h, nullptr) == DW_ERR_NULL);
  CHECK(dw_sim_loads_time(nullptr, &t) == DW_ERR_NULL);
  for (int f = 0; f < 3; ++f) {
    ok(dw_sim_step(h, 1.0 / 60.0), h);
    ok(dw_sim_loads_time(h, &t), h);
    CHECK(std::abs(t - (sim_time(h) - internal_step(h))) < 1e-12);
  }
  // A new rpm changes the internal step, not the time the last loads were solved at.
  const double before = t, dt_before = internal_step(h);
  ok(dw_sim_set_rpm(h, 0, 300.0), h);
  CHECK(internal_step(h) != dt_before);
  ok(dw_sim_loads_time(h, &t), h);
  CHECK(t == before);
  ok(dw_sim_step(h, 0.05), h);
  ok(dw_sim_loads_time(h, &t), h);
  CHECK(std::abs(t - (sim_time(h) - internal_step(h))) < 1e-12);
}

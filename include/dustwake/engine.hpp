// dustwake::Engine: the coupled step of rotors, wake and dust, the one step that `dustwake run`
// (run_case), the C API and the tests take.
//
// One step t -> t + dt (dt = Simulation::dt(), the wake's emission step):
//  1. dust in the flow: with [dust], every cluster moves in the air at t (one-way coupling),
//     before the blades are solved again, so it sees the wake the step starts from; the air is
//     Simulation::velocity or the dust.velocity_grid interpolating it, and with
//     dust.step_interval = n the dust moves only every n-th step, by n dt;
//  2. the wake (Simulation::step): solve the blades, emit, move the wake, age, account the
//     loads into the revolution mean (and the trim);
//  3. events: the step's dust events by kind, returned for a caller's callbacks.
// The case it steps is a held one (held_case(), trim_and_hold()): its collectives are held.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/dust_cloud.hpp"
#include "dustwake/simulation.hpp"

namespace dustwake {

/// `c` with every rotor's collective held at collective_deg[r] (deg) and no trim target, and
/// without [ground_effect] (a sweep belongs to run_case, not to a stepped engine).
Case held_case(const Case& c, const std::vector<double>& collective_deg);

/// Trim out of ground effect, then hold: held_case() at the collectives of
/// trim_collectives_out_of_ground_effect(c, 45, should_stop). Throws CaseError as the trim.
Case trim_and_hold(const Case& c, const std::function<bool()>& should_stop = {});

/// The held collectives of a held case, deg, per rotor.
std::vector<double> held_collectives(const Case& held);

class Engine {
 public:
  /// The wake of `held` (Simulation) and, with [dust], its cloud and the cloud's air.
  explicit Engine(const Case& held);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// One coupled step (see above); returns the step's dust events, as the change of
  /// DustCloud::counters() over it (all zero without dust).
  DustCounters step();

  /// Sets the uniform wind, m/s, from the next step on (Simulation::set_wind()); when it
  /// changes, the dust's velocity grid (if any) is sampled anew at the next dust step, so
  /// that the dust sees the new wind at once. Setting the wind it has changes nothing.
  void set_wind(const Vec3Array& wind_mps);

  const Case& held() const;
  Simulation& simulation();
  const Simulation& simulation() const;
  DustCloud* dust();  ///< null without [dust]
  const DustCloud* dust() const;

  /// The dust's velocity grid (dust.velocity_grid with refresh_steps > 0): whether there is
  /// one, its nodes and its samplings so far (0 without one).
  bool has_velocity_grid() const;
  std::size_t velocity_grid_nodes() const;
  long velocity_grid_refreshes() const;
  /// The grid's samples and the step they were taken at (with a grid); loading throws
  /// StateError (and changes nothing) for bytes that are not one.
  std::string save_velocity_grid_state() const;
  void load_velocity_grid_state(const std::string& bytes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dustwake

// DustAir: the air velocity a case's dust is stepped in, owned by dustwake::Engine (the one
// coupled step of `dustwake run`, the C API and the tests).
//
// Without dust.velocity_grid (or with refresh_steps = 0) it is Simulation::velocity at every
// point the dust asks for, as before. With it, the carrier's velocity is sampled on the grid
// (VelocityGrid) at the start of every refresh_steps-th step, counted from the last sampling,
// and the samples serve every step until the next: a sample taken at step k serves steps
// k .. k + refresh_steps - 1. Points outside the grid get Simulation::velocity directly.
//
// With dust.step_interval = n > 1 the dust steps only at the wake steps k = 0, n, 2n, ...
// (Simulation::steps(), which the state holds), by n dt, in the air at the start of that step
// (grid refreshed first when due); the other calls do nothing.
//
// The samples and the step they were taken at are state (transfer_state): a restored run
// refreshes at the same steps and interpolates the same samples, so it continues bit for bit.
#pragma once

#include <optional>
#include <string>

#include "dustwake/case.hpp"
#include "dustwake/dust_cloud.hpp"
#include "dustwake/simulation.hpp"
#include "sim/velocity_grid.hpp"

namespace dustwake::sim {

class DustAir {
 public:
  /// The grid of c.dust->velocity_grid when it is set with refresh_steps > 0, else none.
  explicit DustAir(const Case& c);

  /// One dust step t -> t + dt in the carrier's velocity at sim's time (one-way coupling):
  /// refreshes the grid first when due.
  void step(DustCloud& dust, const Simulation& sim);

  /// Drops the grid's samples, so that the next dust step samples anew (the carrier changed
  /// other than by stepping, e.g. Simulation::set_wind()); nothing without a grid.
  void resample();

  bool has_grid() const { return grid_.has_value(); }
  const VelocityGrid* grid() const { return grid_ ? &*grid_ : nullptr; }
  long refreshes() const { return refreshes_; }  ///< samplings so far in this object

  /// The grid's samples and the step they were taken at (nothing without a grid).
  std::string save_state() const;
  /// Restores save_state() of a DustAir of the same case. Throws StateError (and changes
  /// nothing) for bytes that are not one.
  void load_state(const std::string& bytes);

  template <class Archive>
  void transfer_state(Archive& a) {
    if (!grid_) return;
    a(sampled_at_step_);
    a(*grid_);
    if constexpr (!Archive::saving)
      if ((sampled_at_step_ < 0) != !grid_->sampled())
        throw StateError("velocity grid state: the sampling step and the samples disagree");
  }

 private:
  long refresh_steps_ = 0;
  int threads_ = 0;  // run.threads for the grid's loop (0: OpenMP's default)
  long step_interval_ = 1;
  std::optional<VelocityGrid> grid_;
  long sampled_at_step_ = -1;  // Simulation::steps() at the last sampling, -1 = none yet
  long refreshes_ = 0;
};

}  // namespace dustwake::sim

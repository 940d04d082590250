// DustAir: direct or gridded air velocity for the dust step (dust_air.hpp).
#include "sim/dust_air.hpp"

#include "core/state_archive.hpp"

namespace dustwake::sim {

DustAir::DustAir(const Case& c) : threads_(c.run.threads) {
  if (c.dust) step_interval_ = c.dust->step_interval;
  if (!c.dust || !c.dust->velocity_grid || c.dust->velocity_grid->refresh_steps <= 0) return;
  refresh_steps_ = c.dust->velocity_grid->refresh_steps;
  grid_.emplace(velocity_grid_layout(c));
}

void DustAir::step(DustCloud& dust, const Simulation& sim) {
  // Only every step_interval-th wake step moves the dust, by that many wake steps.
  if (sim.steps() % step_interval_ != 0) return;
  const double dt = double(step_interval_) * sim.dt();
  const AirVelocity direct = [&sim](const double* p, std::size_t n, double* v) {
    sim.velocity(p, n, v);
  };
  if (!grid_) {
    dust.step(dt, direct);
    return;
  }
  // Due by the step count since the last sampling, which the state holds, so that a restored
  // run samples at the same steps; a step count behind the sampling (not reached by stepping)
  // samples anew.
  const long now = sim.steps();
  if (sampled_at_step_ < 0 || now - sampled_at_step_ >= refresh_steps_ || now < sampled_at_step_) {
    grid_->sample(direct);
    sampled_at_step_ = now;
    ++refreshes_;
  }
  dust.step(dt, [this, &direct](const double* p, std::size_t n, double* v) {
    grid_->velocity(p, n, v, direct, threads_);
  });
}

void DustAir::resample() {
  if (!grid_) return;
  grid_->clear();
  sampled_at_step_ = -1;
}

std::string DustAir::save_state() const {
  core::StateWriter w;
  const_cast<DustAir&>(*this).transfer_state(w);  // transfer_state only reads when saving
  return w.take();
}

void DustAir::load_state(const std::string& bytes) {
  core::load_all_or_nothing(*this, bytes, save_state(), "velocity grid state");
}

}  // namespace dustwake::sim

// The slumping stage of the dust step (dust.bombardment.repose_angle_deg): the ground cells'
// surface heights relax to the angle of repose (bed_slump.hpp), and what moved goes from cell
// to cell as bed mass through take_from_bed and give_to_bed, in the size classes of the cell it
// came from. Serial and without random draws, so thread-independent.
#include <algorithm>
#include <cmath>

#include "dust/bed_slump.hpp"
#include "dust/dust_cloud_impl.hpp"
#include "dust/id_order.hpp"

namespace dustwake {

using dust::CompensatedSum;

namespace {

// A pass that has not converged after this many sweeps leaves the rest to the next pass.
constexpr long kMaxSlumpSweeps = 10000;
constexpr double kDegree = 3.14159265358979323846 / 180.0;

// Moves `kg` from cell `from` to cell `to` in `from`'s proportions of the size classes, as far
// as it holds; `kg_by_class` is [cell * classes + class].
void move_in_proportion(std::vector<double>& kg_by_class, std::size_t classes, long from, long to,
                        double kg) {
  double* a = &kg_by_class[std::size_t(from) * classes];
  double* b = &kg_by_class[std::size_t(to) * classes];
  CompensatedSum held;
  for (std::size_t k = 0; k < classes; ++k) held.add(a[k]);
  if (!(held.value() > 0.0)) return;
  const double share = std::min(1.0, kg / held.value());
  for (std::size_t k = 0; k < classes; ++k) {
    const double moved = a[k] * share;
    a[k] -= moved;
    b[k] += moved;
  }
}

}  // namespace

// What the cells can give, kg per cell and class: the erodible column and, with mass weights,
// the clusters resting there (the bed's column too; ground_reservoir.hpp), summed in id order.
std::vector<double> DustCloud::Impl::erodible_by_class() const {
  const std::size_t classes = cloud.classes.size();
  const long cells = reservoir.cells_per_side() * reservoir.cells_per_side();
  std::vector<CompensatedSum> sum(std::size_t(cells) * classes);
  for (long cell = 0; cell < cells; ++cell)
    for (std::size_t k = 0; k < classes; ++k)
      sum[std::size_t(cell) * classes + k].add(reservoir.available_kg(cell, int(k)));
  const ClusterStore& s = cloud.store;
  if (c.dust->bed->weights == BedWeights::mass)
    dust::for_each_by_id(s, [&](std::size_t i) {
      const long cell = is_resting(s.state[i]) ? reservoir.cell_at(s.x[i], s.y[i]) : -1;
      if (cell >= 0) sum[std::size_t(cell) * classes + std::size_t(s.size_class[i])].add(s.mass(i));
    });
  std::vector<double> kg(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) kg[k] = sum[k].value();
  return kg;
}

// Every slump_interval_steps steps: heights from each cell's change of mass (as BedChangeMap),
// floors at what the cell can give, the relaxation moving class-proportioned mass on a copy,
// then the net change of each cell and class applied to the bed.
void DustCloud::Impl::slump_bed() {
  const DustSettings& d = *c.dust;
  if (!d.bombardment || !d.bombardment->repose_angle_deg || !d.bed) return;
  if (reservoir.cells_per_side() == 0 || step_index % std::uint64_t(d.bombardment->slump_interval_steps) != 0)
    return;
  const dust::SlumpGrid grid{reservoir.cells_per_side(), reservoir.cell_m()};
  const double kg_per_m = d.density_kg_m3 * d.bed->packing * grid.cell_m * grid.cell_m;
  const std::size_t classes = cloud.classes.size();
  const std::vector<double> now = cell_masses(), before = erodible_by_class();
  std::vector<double> height(now.size()), floor(now.size());
  for (std::size_t cell = 0; cell < now.size(); ++cell) {
    CompensatedSum erodible;
    for (std::size_t k = 0; k < classes; ++k) erodible.add(before[cell * classes + k]);
    height[cell] = (now[cell] - initial_cell_kg[cell]) / kg_per_m;  // BedChangeMap's change
    floor[cell] = height[cell] - erodible.value() / kg_per_m;
  }
  std::vector<double> after = before;
  const dust::SlumpResult r = dust::relax_to_repose(
      grid, std::tan(*d.bombardment->repose_angle_deg * kDegree), height, floor, kMaxSlumpSweeps,
      [&](long from, long to, double dh) { move_in_proportion(after, classes, from, to, dh * kg_per_m); });
  if (r.transfers > 0) apply_slump(before, after);
}

// Per class, the cells that lost mass give it through take_from_bed, and what was taken goes to
// the cells that gained, in proportion to their gain, through give_to_bed: the bed's mass is
// conserved to the rounding of the sums.
void DustCloud::Impl::apply_slump(const std::vector<double>& before, const std::vector<double>& after) {
  const std::size_t classes = cloud.classes.size();
  const long cells = reservoir.cells_per_side() * reservoir.cells_per_side();
  resting_index_built = false;  // the clusters that came to rest in this step count too
  std::vector<double> change(static_cast<std::size_t>(cells));
  for (std::size_t k = 0; k < classes; ++k) {
    CompensatedSum gained;
    for (long cell = 0; cell < cells; ++cell) {
      const std::size_t at = std::size_t(cell) * classes + k;
      change[std::size_t(cell)] = after[at] - before[at];
      if (change[std::size_t(cell)] > 0.0) gained.add(change[std::size_t(cell)]);
    }
    if (gained.value() > 0.0) move_class(int(k), change, gained.value());
  }
}

// One class's net changes: the losses taken, then what was taken shared over the gains.
void DustCloud::Impl::move_class(int cls, const std::vector<double>& change, double gained) {
  const long n = reservoir.cells_per_side();
  const auto x = [&](long cell) { return reservoir.x0_m() + (double(cell % n) + 0.5) * reservoir.cell_m(); };
  const auto y = [&](long cell) { return reservoir.y0_m() + (double(cell / n) + 0.5) * reservoir.cell_m(); };
  CompensatedSum taken;
  for (long cell = 0; cell < n * n; ++cell)
    if (change[std::size_t(cell)] < 0.0) taken.add(take_from_bed(x(cell), y(cell), cls, -change[std::size_t(cell)]));
  const double scale = taken.value() / gained;
  for (long cell = 0; cell < n * n; ++cell)
    if (change[std::size_t(cell)] > 0.0) give_to_bed(x(cell), y(cell), cls, change[std::size_t(cell)] * scale);
}

}  // namespace dustwake

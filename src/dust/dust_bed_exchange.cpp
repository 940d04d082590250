// The bed's side of an impact: ejecta mass taken from the ground cell under it (its erodible
// column, then, with mass weights, the clusters resting there), grains given back, and the
// mass per cell for the erosion map (BedChangeMap). Sums over clusters run in id order
// (id_order.hpp).
#include <algorithm>

#include "dust/dust_cloud_impl.hpp"
#include "dust/id_order.hpp"

namespace dustwake {

using dust::CompensatedSum;

// Takes up to `kg` of class `cls` from the bed under (x, y): the cell's erodible mass, then,
// with mass weights, the resting clusters of that cell (their weights shrink in proportion).
// Returns what was taken, kg.
double DustCloud::Impl::take_from_bed(double x, double y, int cls, double kg) {
  const long cell = reservoir.cell_at(x, y);
  if (cell < 0) return 0.0;
  double taken = reservoir.take(cell, cls, kg);
  const DustSettings& d = *c.dust;
  if (taken >= kg || !d.bed || d.bed->weights != BedWeights::mass) return taken;
  ClusterStore& s = cloud.store;
  if (!resting_index_built) {
    resting_by_cell.clear();
    dust::for_each_by_id(s, [&](std::size_t i) {
      if (!is_resting(s.state[i]) || !(s.weight[i] > 0.0)) return;
      const long ci = reservoir.cell_at(s.x[i], s.y[i]);
      if (ci >= 0) resting_by_cell[ci * long(cloud.classes.size()) + s.size_class[i]].push_back(i);
    });
    resting_index_built = true;
  }
  auto it = resting_by_cell.find(cell * long(cloud.classes.size()) + cls);
  if (it == resting_by_cell.end()) return taken;
  CompensatedSum have;
  for (std::size_t i : it->second)
    if (is_resting(s.state[i])) have.add(s.mass(i));
  if (!(have.value() > 0.0)) return taken;
  const double fraction = std::min(1.0, (kg - taken) / have.value());
  CompensatedSum removed;
  for (std::size_t i : it->second)
    if (is_resting(s.state[i])) {
      const double before = s.mass(i);
      s.weight[i] *= 1.0 - fraction;
      removed.add(before - s.mass(i));
    }
  return taken + removed.value();
}

void DustCloud::Impl::give_to_bed(double x, double y, int cls, double kg) {
  reservoir.give(reservoir.cell_at(x, y), cls, kg);
}

// Per ground cell: its erodible mass and the clusters resting on it, kg (empty without cells).
std::vector<double> DustCloud::Impl::cell_masses() const {
  const long n = reservoir.cells_per_side();
  std::vector<CompensatedSum> sum(std::size_t(n * n));
  for (long cell = 0; cell < n * n; ++cell) sum[std::size_t(cell)].add(reservoir.cell_kg(cell));
  const ClusterStore& s = cloud.store;
  if (n > 0)
    dust::for_each_by_id(s, [&](std::size_t i) {
      if (!is_resting(s.state[i])) return;
      const long cell = reservoir.cell_at(s.x[i], s.y[i]);
      if (cell >= 0) sum[std::size_t(cell)].add(s.mass(i));
    });
  std::vector<double> kg(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) kg[k] = sum[k].value();
  return kg;
}

}  // namespace dustwake

// GroundReservoir: the per-cell erodible mass of the bed.
#include "dust/ground_reservoir.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dust/compensated_sum.hpp"
#include "dustwake/case.hpp"

namespace dustwake::dust {

GroundReservoir::GroundReservoir(double cx, double cy, double size_m, double cell_m,
                                 const std::vector<double>& kg_per_m2)
    : classes_(int(kg_per_m2.size())) {
  // Checked before the conversion to long, which is undefined for a quotient out of its range
  // (a 1e4 m bed in 1e-300 m cells once became one cell); the case parser says the same with
  // the key's place in the file.
  const double per_side = std::ceil(size_m / cell_m - 1e-9);
  if (!(per_side <= double(kMaxBedCellsPerSide))) {
    std::ostringstream m;
    m << "dust.bombardment.bed_cell_m = " << cell_m << ": the bed of " << size_m
      << " m would have more than " << kMaxBedCellsPerSide << " ground cells a side";
    throw CaseError(m.str());
  }
  n_ = std::max(1L, long(per_side));
  cell_ = size_m / double(n_);
  x0_ = cx - 0.5 * size_m;
  y0_ = cy - 0.5 * size_m;
  kg_.resize(std::size_t(n_ * n_) * std::size_t(classes_));
  const double area = cell_ * cell_;
  for (std::size_t c = 0; c < std::size_t(n_ * n_); ++c)
    for (int k = 0; k < classes_; ++k) kg_[c * std::size_t(classes_) + std::size_t(k)] = kg_per_m2[std::size_t(k)] * area;
}

long GroundReservoir::cell_at(double x, double y) const {
  if (n_ == 0) return -1;
  const double fx = (x - x0_) / cell_, fy = (y - y0_) / cell_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < double(n_) && fy < double(n_))) return -1;
  return long(fy) * n_ + long(fx);
}

double GroundReservoir::available_kg(long cell, int cls) const {
  if (cell < 0) return 0.0;
  return kg_[std::size_t(cell) * std::size_t(classes_) + std::size_t(cls)];
}

double GroundReservoir::take(long cell, int cls, double kg) {
  if (cell < 0 || !(kg > 0.0)) return 0.0;
  double& have = kg_[std::size_t(cell) * std::size_t(classes_) + std::size_t(cls)];
  const double taken = std::min(have, kg);
  have -= taken;
  return taken;
}

double GroundReservoir::cell_kg(long cell) const {
  double kg = 0.0;
  for (int k = 0; k < classes_; ++k) kg += available_kg(cell, k);
  return kg;
}

void GroundReservoir::give(long cell, int cls, double kg) {
  if (cell < 0 || !(kg > 0.0)) return;
  kg_[std::size_t(cell) * std::size_t(classes_) + std::size_t(cls)] += kg;
}

double GroundReservoir::total_kg() const {
  CompensatedSum s;
  for (double v : kg_) s.add(v);
  return s.value();
}

}  // namespace dustwake::dust

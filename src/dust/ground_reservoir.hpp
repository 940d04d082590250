// The erodible mass of the sediment bed per ground cell and size class (SPEC 6): what an
// impact's crater can eject. Cells tile the bed's square; outside it the ground has no
// sediment and an impact ejects nothing.
//
// With unit bed weights (the paper's particle model) the bed clusters are a sample of the
// surface and the cells hold the whole erodible column beneath, rho_p x packing x depth x
// area x mass fraction. With mass weights the bed clusters already carry that column, so the
// cells start empty and the crater draws on the resting clusters of its cell instead (see
// DustCloud); mass that goes back into the bed (ejecta that never leave it) refills the cell.
#pragma once

#include <cstddef>
#include <vector>

namespace dustwake::dust {

class GroundReservoir {
 public:
  GroundReservoir() = default;
  /// A square of side `size_m` centred at (cx, cy) in cells of about `cell_m` (the side is
  /// divided evenly), `classes` size classes, each cell of class k holding kg_per_m2[k] x area.
  GroundReservoir(double cx, double cy, double size_m, double cell_m,
                  const std::vector<double>& kg_per_m2);

  /// The cell under (x, y), or -1 outside the bed.
  long cell_at(double x, double y) const;
  double available_kg(long cell, int cls) const;
  /// Takes up to `kg` from the cell (never below zero); returns what was taken.
  double take(long cell, int cls, double kg);
  void give(long cell, int cls, double kg);
  /// Every cell's mass, summed with compensation, kg.
  double total_kg() const;
  std::size_t cells_times_classes() const { return kg_.size(); }
  long cells_per_side() const { return n_; }
  double cell_m() const { return cell_; }
  /// The square's corner of least x and y, m.
  double x0_m() const { return x0_; }
  double y0_m() const { return y0_; }
  /// The cell's mass over all size classes, kg (cell = iy * cells_per_side() + ix).
  double cell_kg(long cell) const;
  /// The cells' mass (the layout comes from the case).
  template <class Archive>
  void transfer_state(Archive& a) {
    a(kg_);
  }

 private:
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  long n_ = 0;         // cells per side
  int classes_ = 0;
  std::vector<double> kg_;  // [cell * classes + class]
};

}  // namespace dustwake::dust

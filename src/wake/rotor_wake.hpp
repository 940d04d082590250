// RotorWake: the vortex lattice that the blades of one rotor shed (SPEC 1).
//
// Each blade trails J + 1 filaments from release nodes along its span. Markers are emitted
// in rows, one row per emission step, and move freely afterwards; row 0 is the blade itself.
// The lattice cell between rows k and k+1 and filaments j and j+1 is a vortex ring whose
// circulation G[k][j] is the bound circulation of that strip when row k left the blade,
// frozen from then on (Kelvin). Superposing the rings gives the physical segments:
//   bound vortex (row 0)        G[0][j]
//   shed segment at row k >= 1  G[k][j] - G[k-1][j]     (change of bound circulation)
//   trailed segment, line j     G[k][j-1] - G[k][j]      (spanwise change; G[.][-1] = G[.][J] = 0)
// The oldest row has no closing segment: the wake ends open at its truncation age.
//
// Trailed models (wake.trailed):
//  - tip_root: one strip (J = 1). Between the blade and the first free row (the first
//    azimuth step of wake age) the trailed vorticity is still the full sheet: every
//    lifting-line node trails Gamma_{j-1} - Gamma_j, so the lifting line sees the near wake
//    of a Weissinger-type lattice, not a concentrated vortex beside its tip panels. The sheet
//    rolls up by the first free row (tip vortices are rolled up within about 30 deg of age;
//    Leishman, Principles of Helicopter Aerodynamics, sec. 10.6): Betz roll-up: the tip vortex carries all trailed vorticity
//    outboard of the circulation peak, i.e. Gamma_max, and is released at its centroid; the
//    root vortex likewise carries -Gamma_max from the inboard part, released at that
//    centroid. The tip core starts at wake.core_radius_chords x chord (the measured tight
//    roll-up); the root vortex, which does not roll up tightly, starts with the radial spread
//    (second moment) of the inboard trailed vorticity as its core.
//  - full_sheet: one strip per lifting-line panel (J = panels), filaments at every node.
#pragma once

#include <deque>
#include <vector>

#include "dustwake/case.hpp"
#include "field/vortex_segments.hpp"
#include "rotor/lifting_line.hpp"
#include "rotor/rotor_geometry.hpp"

namespace dustwake::wake {

using Vec3 = Eigen::Vector3d;

/// What one blade sheds now. The emitted row: release radii (J + 1), strip circulations (J),
/// core radii (J + 1). The near wake between the blade and that row: the bound circulation
/// of every lifting-line panel, and for every lifting-line node the release node its
/// trailed filament rolls up into.
struct BladeRelease {
  std::vector<double> node_r;
  std::vector<double> gamma;
  std::vector<double> r0;
  std::vector<double> bound_gamma;  ///< per lifting-line panel, m^2/s
  std::vector<int> rolls_into;      ///< per lifting-line node: index into node_r
  std::vector<int> strip_source;    ///< per emitted strip: the panel whose circulation it takes
};

/// The release of a blade with these sections (lift-positive circulations) under `model`.
BladeRelease release_from_sections(const rotor::RotorGeometry& g,
                                   const std::vector<rotor::Section>& sections, TrailedModel model,
                                   double tip_core_r0);

/// One filament of the wake as a polyline, for snapshots.
struct WakeFilament {
  std::vector<Vec3> points;
  std::vector<double> gamma;        ///< per segment, m^2/s (signed along the polyline)
  std::vector<double> core_radius;  ///< per segment, m
};

class RotorWake {
 public:
  RotorWake(const rotor::RotorGeometry& geometry, const WakeSettings& settings, double nu);

  /// Sets what each blade sheds now (ring 0, between the blade and the newest free row).
  void set_release(std::vector<BladeRelease> per_blade);
  const std::vector<BladeRelease>& release() const { return release_; }

  /// Emits a free row at each blade's release nodes at time t, carrying the current release.
  void emit(double t);
  /// Drops the rows older than max_age_s at time t.
  void drop_older_than(double t, double max_age_s);

  std::size_t free_markers() const;  ///< markers in the ODE state (rows >= 1)
  std::size_t rows() const { return rows_.empty() ? 0 : rows_.front().size(); }
  void gather(double* y) const;       ///< copies free marker positions into y (3 per marker)
  void scatter(const double* y);      ///< copies them back

  /// Appends the segments of the whole lattice, free markers taken from y (as gathered, or
  /// the stored positions when y is null), blades at time tau. Without ring 0 the bound
  /// vortex and the attached trailed segments are left out and the row-1 shed segment keeps
  /// only G[1]: the part of the wake that does not depend on the circulation being solved.
  void append_segments(const double* y, double tau, field::VortexSegments& out, bool images,
                       bool include_ring0) const;
  /// Appends ring 0 alone (bound vortex, attached trailed segments, -G[0] at row 1).
  void append_ring0(double tau, field::VortexSegments& out, bool images) const;
  /// Appends the part of ring 0 that panel `panel` of blade `blade` carries, scaled to its
  /// circulation `gamma`: ring 0 is the sum of these over the panels (linear in Gamma for a
  /// fixed roll-up mapping, which the lifting-line solver uses for its Jacobian).
  void append_ring0_panel(int blade, int panel, double gamma, double tau,
                          field::VortexSegments& out, bool images) const;

  /// The filaments as polylines at time t, for VTK snapshots.
  std::vector<WakeFilament> filaments(double t) const;

 private:
  struct Row {
    std::vector<Vec3> nodes;    // J + 1 marker positions
    std::vector<double> gamma;  // J ring circulations of the cells behind this row
    std::vector<double> r0;     // J + 1 initial core radii of the filaments from this row
    double birth = 0.0;         // emission time, s
  };
  double core(double r0, double birth, double tau) const;
  void add(field::VortexSegments& out, const Vec3& a, const Vec3& b, double gamma, double rc,
           bool images) const;
  Vec3 blade_node(int blade, int node, double tau) const;

  const rotor::RotorGeometry& g_;
  WakeSettings settings_;
  double nu_, shed_r0_;
  std::vector<BladeRelease> release_;
  std::vector<std::deque<Row>> rows_;  // per blade; front = newest (row 1)
};

}  // namespace dustwake::wake

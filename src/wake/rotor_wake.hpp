// RotorWake: the vortex lattice that the blades of one rotor shed (SPEC 1).
//
// Markers are emitted in rows, one row per emission step, and move freely afterwards; row 0
// is the blade itself (its lifting-line nodes). The cell between rows k and k+1 on strip j is
// a vortex ring whose circulation G[k][j] is the bound circulation of that strip when row k
// left the blade, frozen from then on (Kelvin). Superposing the rings gives the segments:
//   bound vortex (row 0)        G[0][j]
//   shed segment at row k >= 1  G[k][j] - G[k-1][j]     (change of bound circulation)
//   trailed segment, line j     G[k][j-1] - G[k][j]      (spanwise change; zero outside)
// The oldest row has no closing segment: the wake ends open at its truncation age, or goes on
// as the prescribed far wake of wake.far_wake_turns (wake/far_wake.hpp), or, on the ground,
// as the prescribed wall jet (wake/ground_jet.hpp).
//
// Rows are "sheet" rows (a filament from every lifting-line node) or "rolled" rows (a root
// and a tip filament). wake.trailed = full_sheet keeps every row a sheet row. tip_root keeps
// the sheet for wake.near_wake_deg of age and then rolls each row up (Betz roll-up; Betz
// 1932, Leishman, Principles of Helicopter Aerodynamics, sec. 10.6): the tip vortex gathers
// the trailed vorticity outboard of the circulation peak, Gamma_max in all, at its centroid;
// the root vortex gathers the inboard part, -Gamma_max, at its centroid. Between the last
// sheet row and the first rolled row each sheet filament runs to the vortex it rolls into.
// Tip vortices are observed rolled up within about 30 deg of age (Leishman, sec. 10.6),
// hence the default. The tip core starts at wake.core_radius_chords x chord; the root vortex,
// which does not roll up tightly, starts with the radial spread (second moment) of the
// inboard trailed vorticity as its core.
#pragma once

#include <deque>
#include <vector>

#include "dustwake/case.hpp"
#include "field/vortex_segments.hpp"
#include "rotor/lifting_line.hpp"
#include "rotor/rotor_geometry.hpp"

namespace dustwake::wake {

using Vec3 = Eigen::Vector3d;

/// What one blade sheds now, from its bound circulation.
struct BladeRelease {
  std::vector<double> gamma;  ///< per lifting-line panel, m^2/s (lift-positive)
  int peak = 0;               ///< panel of the circulation peak (in the sense of the lift)
  double root_r = 0.0, tip_r = 0.0;    ///< Betz release radii, m
  double root_r0 = 0.0, tip_r0 = 0.0;  ///< initial core radii of the rolled vortices, m
  template <class Archive>
  void transfer_state(Archive& a) {
    a(gamma, peak, root_r, tip_r, root_r0, tip_r0);
  }
};

/// The release of a blade with these sections; tip_core_r0 is the chord-based core, m.
BladeRelease release_from_sections(const rotor::RotorGeometry& g,
                                   const std::vector<rotor::Section>& sections,
                                   double tip_core_r0);

/// One filament of the wake as a polyline, for snapshots.
struct WakeFilament {
  std::vector<Vec3> points;
  std::vector<double> gamma;        ///< per segment, m^2/s (signed along the polyline)
  std::vector<double> core_radius;  ///< per segment, m
};

class RotorWake {
 public:
  /// nu: kinematic viscosity, m^2/s (core growth); wind: uniform wind, m/s, which carries the
  /// far wake as it carries the free markers.
  RotorWake(const rotor::RotorGeometry& geometry, const WakeSettings& settings, double nu,
            const Vec3& wind = Vec3::Zero());

  /// The uniform wind that carries the far wake from now on, m/s (Simulation::set_wind()).
  void set_wind(const Vec3& wind) { wind_ = wind; }
  const Vec3& wind() const { return wind_; }

  /// Sets what each blade sheds now (ring 0, between the blade and the newest free row).
  void set_release(std::vector<BladeRelease> per_blade);
  const std::vector<BladeRelease>& release() const { return release_; }

  /// Fills the wake with rows as a developed hover wake would have them at t = 0: markers
  /// emitted every dt before, on Landgrebe's prescribed tip-vortex geometry for thrust
  /// coefficient ct (Landgrebe 1972; Leishman, Principles of Helicopter Aerodynamics,
  /// sec. 10.6), all filaments descending and contracting with the tip vortex, carrying the
  /// current release. Stops at wake.turns of age or where a marker would come below
  /// min_height_m (the ground).
  void seed_prescribed(double ct, double dt, double min_height_m);
  /// Emits a free row at each blade's lifting-line nodes at time t, carrying the release.
  void emit(double t);
  /// Rolls up the sheet rows older than the near-wake age and drops the rows older than
  /// max_age_s, at time t.
  void age(double t, double max_age_s);

  std::size_t free_markers() const;  ///< markers in the ODE state (rows >= 1)
  void gather(double* y) const;       ///< copies free marker positions into y (3 per marker)
  void scatter(const double* y);      ///< copies them back

  /// Appends the segments of the whole lattice, free markers taken from y (as gathered, or
  /// the stored positions when y is null), blades at time tau. Without ring 0 the bound
  /// vortex and the attached trailed segments are left out and the row-1 shed segment keeps
  /// only G[1]: the part of the wake that does not depend on the circulation being solved.
  void append_segments(const double* y, double tau, field::VortexSegments& out, bool images,
                       bool include_ring0) const;
  /// Appends ring 0 alone (bound vortex, attached trailed segments, its edge at row 1).
  void append_ring0(double tau, field::VortexSegments& out, bool images) const;
  /// Appends the part of ring 0 that panel `panel` of blade `blade` carries, scaled to its
  /// circulation `gamma`: ring 0 is the sum of these over the panels (linear in Gamma for a
  /// fixed roll-up mapping, which the lifting-line solver uses for its Jacobian).
  void append_ring0_panel(int blade, int panel, double gamma, double tau,
                          field::VortexSegments& out, bool images) const;

  /// Every row and the release (core/state_archive.hpp). Loading checks the blade count and
  /// that each row's sizes are a sheet's or a rolled row's of this rotor.
  template <class Archive>
  void transfer_state(Archive& a) {
    const std::size_t blades = rows_.size();
    a(release_, rows_);
    if constexpr (!Archive::saving) check_loaded(blades);
  }

  /// The filaments as polylines at time t, for VTK snapshots.
  std::vector<WakeFilament> filaments(double t) const;

 private:
  struct Row {
    std::vector<Vec3> nodes;    // sheet: panels + 1; rolled: {root, tip}
    std::vector<double> gamma;  // ring circulations of the cells behind this row, per strip
    std::vector<double> r0;     // initial core radius of the filament from each node
    BladeRelease release;       // what the blade shed with this row (for the roll-up)
    double birth = 0.0;         // emission time, s
    bool sheet() const { return nodes.size() > 2 || gamma.size() > 1; }
    template <class Archive>
    void transfer_state(Archive& a) {
      a(nodes, gamma, r0, release, birth);
    }
  };
  void check_loaded(std::size_t blades) const;  // throws StateError
  Row make_row(const BladeRelease& rel, const std::vector<Vec3>& nodes, double birth) const;
  void roll_up(Row& row) const;
  // Node of `older` that filament `node` of `row` continues into.
  static int continues_into(const Row& row, std::size_t node, const Row& older);
  // Circulation that ring `row` puts on strip `strip` of the next older row `older`.
  static double ring_on(const Row& row, std::size_t strip, const Row& older);
  // The far wake of one blade's filaments beyond its oldest row (positions pos, as rows).
  void append_far_wake(const std::deque<Row>& rows, const std::vector<std::vector<Vec3>>& pos,
                       double tau, field::VortexSegments& out, bool images) const;
  // The ground jet of filament j of one blade (wake/ground_jet.hpp), with images.
  void append_ground_jet(const std::deque<Row>& rows, const std::vector<std::vector<Vec3>>& pos,
                         std::size_t j, long per_turn, int stride, double tau,
                         field::VortexSegments& out) const;
  double core(double r0, double birth, double tau) const;
  void add(field::VortexSegments& out, const Vec3& a, const Vec3& b, double gamma, double rc,
           bool images) const;

  const rotor::RotorGeometry& g_;
  WakeSettings settings_;
  double nu_, chord_r0_;
  Vec3 wind_;
  bool rolls_up_;
  std::vector<BladeRelease> release_;
  std::vector<std::deque<Row>> rows_;  // per blade; front = newest (row 1)
};

}  // namespace dustwake::wake

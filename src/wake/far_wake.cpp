#include "wake/far_wake.hpp"

#include <cmath>

namespace dustwake::wake {

double far_wake_pitch(int blades, double tip_gamma, double period_s) {
  // A far wake of `blades` helices of circulation Gamma and pitch h is a vortex cylinder of
  // sheet strength blades Gamma / h: velocity w = blades Gamma / h inside it, 0 outside. The
  // sheet convects at the mean of the two, w / 2, so one turn later it is h = (w / 2) period
  // lower: h^2 = blades Gamma period / 2 (Joukowski's vortex-cylinder rotor wake; Branlard,
  // Wind Turbine Aerodynamics and Vorticity-Based Methods, 2017, ch. 17). For the Bo105 at its
  // weight (Gamma = 8.6 m^2/s) h = 1.56 m: the wake descends at w / 2 = v_h, as momentum
  // theory's far wake (w = 2 v_h) has it.
  return std::sqrt(std::max(0.0, double(blades) * std::abs(tip_gamma) * period_s / 2.0));
}

FarWakePath far_wake_path(const std::vector<Vec3>& last_turn, const Vec3& drift, double turns,
                          int stride, double floor_z) {
  FarWakePath path;
  const long n = long(last_turn.size()) - 1;  // emission steps per turn
  if (n < 1 || !(turns > 0.0) || stride < 1 || !(drift.norm() > 0.0)) return path;
  if (!(last_turn.back().z() > floor_z)) return path;  // the free wake has come down to it
  const long total = std::lround(turns * double(n));
  Vec3 previous = last_turn.back();
  long previous_m = 0;
  for (long m = stride; previous_m < total; m += stride) {
    if (m > total) m = total;
    // m emission steps beyond the oldest marker: the marker of the last turn at the same
    // phase, r = m mod n steps past its front, one turn older for each turn completed.
    const long completed = m / n, phase = m % n;
    Vec3 p = last_turn[std::size_t(phase)] + double(completed + 1) * drift;
    if (p.z() <= floor_z) {  // comes down to the floor: end there
      const double s = (previous.z() - floor_z) / (previous.z() - p.z());
      p = previous + s * (p - previous);
      p.z() = floor_z;
      path.points.push_back(p);
      path.rows.push_back(double(previous_m) + s * double(m - previous_m));
      break;
    }
    path.points.push_back(p);
    path.rows.push_back(double(m));
    previous = p;
    previous_m = m;
  }
  return path;
}

}  // namespace dustwake::wake

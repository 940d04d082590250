// trim_collectives_out_of_ground_effect (simulation.hpp): the trim of every rotor with
// trim_thrust_N, out of ground effect, in two phases.
//
// Start-up: the wake's first 2 wake.turns revolutions, in which the per-revolution controller
// (TrimController) brings each collective near its trim; none of it is judged, since the
// seeded start wake has not yet been convected away.
// Hold and correct: the collectives are held (the mean of the controller's last three),
// kSettle revolutions let the wake take them up, and the mean thrust of the next kWindow
// revolutions gives each rotor one Newton step with the blade-element slope. The step is the
// answer once every rotor's window mean was within kAccept of its target; otherwise the
// corrected collectives are held again. A window mean, not the first revolutions near the
// target, is judged because a free wake's revolution thrust scatters by a few per cent and
// wanders (docs/validation.md, "Trim out of ground effect", has the measurements).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dustwake/simulation.hpp"
#include "rotor/lifting_line.hpp"
#include "rotor/rotor_geometry.hpp"

namespace dustwake {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr int kSettle = 3;  // in those steps the revolution thrust followed within one
// The window mean's scatter sets the trim's precision; a longer window would narrow it.
constexpr int kWindow = 12;
constexpr double kAccept = 0.03;
// When no revolutions are left for another hold, a last window within kReachable is taken
// too: 3% to 10% off is more likely the free wake's wander than a thrust out of reach, and
// its Newton step is still the best estimate; a rotor that cannot reach its thrust stays
// further off.
constexpr double kReachable = 0.10;

class OgeTrim {
 public:
  OgeTrim(const Case& c, const std::function<bool()>& should_stop)
      : c_(c), sim_(without_images(c)), should_stop_(should_stop),
        per_rev_(std::lround(sim_.revolution_period() / sim_.dt())) {
    for (const auto& r : c.rotors) collective_.push_back(r.collective_deg.value_or(0.0));
  }

  const std::vector<double>& collectives() const { return collective_; }

  // The start-up; false when stopped. Ends with the held collectives and the trim targets off.
  bool start_up() {
    const int revolutions = 2 * int(std::ceil(c_.wake.turns));
    const int averaged = std::min(3, revolutions);  // the controller's last (up to) three
    std::vector<double> sum(c_.rotors.size(), 0.0);  // deg
    for (; rev_ < revolutions; ++rev_) {
      if (!revolution(rev_ + 1)) return false;
      if (rev_ < revolutions - averaged) continue;
      const std::vector<RotorResult> m = sim_.revolution_mean();
      for (std::size_t r = 0; r < c_.rotors.size(); ++r) sum[r] += m[r].collective_deg;
    }
    for (std::size_t r = 0; r < c_.rotors.size(); ++r) {
      if (!trims(r)) continue;
      collective_[r] = averaged > 0 ? sum[r] / double(averaged) : sim_.collective_deg(r);
      sim_.set_trim_target(r, TrimTarget::none, 0.0);
    }
    return true;
  }

  // One hold: settle, then each rotor's window-mean thrust, N (empty when stopped).
  std::vector<double> hold() {
    for (std::size_t r = 0; r < c_.rotors.size(); ++r)
      if (trims(r)) sim_.set_collective_deg(r, collective_[r]);
    std::vector<double> thrust(c_.rotors.size(), 0.0);
    for (int k = 0; k < kSettle + kWindow; ++k) {
      if (!revolution(++rev_)) return {};
      if (k < kSettle) continue;
      const std::vector<RotorResult> m = sim_.revolution_mean();
      for (std::size_t r = 0; r < c_.rotors.size(); ++r) thrust[r] += m[r].thrust_N / kWindow;
    }
    return thrust;
  }

  // The Newton step of every trimmed rotor from its window mean; returns the largest miss.
  double correct(const std::vector<double>& thrust) {
    double worst = 0.0;
    for (std::size_t r = 0; r < c_.rotors.size(); ++r) {
      if (!trims(r)) continue;
      const double target = *c_.rotors[r].trim_thrust_N;
      const double slope = rotor::blade_element_thrust_slope(rotor::RotorGeometry(c_.rotors[r]),
                                                             target, c_.air.density_kg_m3) * kDeg;
      worst = std::max(worst, std::abs(thrust[r] / target - 1.0));
      collective_[r] += (target - thrust[r]) / slope;  // N/deg
    }
    return worst;
  }

  int revolutions_done() const { return rev_; }
  int start_up_revolutions() const { return 2 * int(std::ceil(c_.wake.turns)); }

 private:
  static Case without_images(Case c) {
    c.ground.images = false;
    return c;
  }
  bool trims(std::size_t r) const { return c_.rotors[r].trim_thrust_N.has_value(); }

  // One rotor revolution; false when stopped. A wake integration that fails at a collective
  // the trim chose makes the case untrimmable: a case error, not an engine bug.
  bool revolution(int rev) {
    if (should_stop_ && should_stop_()) return false;
    try {
      for (long k = 0; k < per_rev_; ++k) sim_.step();
    } catch (const CaseError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw CaseError("trim: revolution " + std::to_string(rev) +
                      " out of ground effect failed: " + e.what());
    }
    return true;
  }

  const Case& c_;
  Simulation sim_;
  const std::function<bool()>& should_stop_;
  long per_rev_;
  int rev_ = 0;
  std::vector<double> collective_;  // deg
};

}  // namespace

std::vector<double> trim_collectives_out_of_ground_effect(const Case& c, double max_revolutions,
                                                          const std::function<bool()>& should_stop) {
  bool any = false;
  for (const auto& r : c.rotors) any = any || r.trim_thrust_N.has_value();
  if (!any) {
    std::vector<double> out;
    for (const auto& r : c.rotors) out.push_back(r.collective_deg.value_or(0.0));
    return out;
  }
  OgeTrim trim(c, should_stop);
  if (!trim.start_up()) return trim.collectives();
  const int last_rev = trim.start_up_revolutions() + int(max_revolutions);
  while (trim.revolutions_done() + kSettle + kWindow <= last_rev) {
    const std::vector<double> thrust = trim.hold();
    if (thrust.empty()) return trim.collectives();
    const double worst = trim.correct(thrust);
    const bool last = trim.revolutions_done() + kSettle + kWindow > last_rev;
    if (worst < kAccept || (last && worst < kReachable)) return trim.collectives();
  }
  throw CaseError("trim: the mean thrust of " + std::to_string(kWindow) +
                  " revolutions at a held collective did not come within " +
                  std::to_string(int(100 * kReachable)) + "% of rotor.N.trim_thrust_N in " +
                  std::to_string(int(max_revolutions)) +
                  " revolutions out of ground effect after the wake's start-up (2 wake.turns "
                  "revolutions)");
}

}  // namespace dustwake

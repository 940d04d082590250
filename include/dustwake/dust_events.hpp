// What happens to dust clusters, as events (SPEC 7): one record per entrainment, impact,
// rebound, ejection, deposition, merge or exit, at the time it happens inside a step.
#pragma once

#include <array>
#include <cstdint>
#include <functional>

namespace dustwake {

/// The kinds of SPEC 7. The values are bit positions of an EventMask.
enum class EventKind : std::uint8_t {
  entrainment = 0,  ///< a resting cluster lifts off (Owen), at the step's start
  impact = 1,       ///< a moving cluster's path reaches z = 0, at the crossing time
  rebound = 2,      ///< the impacting grains leave the ground again (Eq. 20)
  ejection = 3,     ///< a cluster of ejecta born at an impact (Eqs. 18-30)
  deposition = 4,   ///< a cluster comes to rest on the ground (or goes back into the bed)
  merge = 5,        ///< clusters merged into two (SPEC 6), at the step's end
  exit = 6,         ///< a cluster left the domain box, at the step's end
};
constexpr int kEventKinds = 7;

using EventMask = std::uint32_t;
constexpr EventMask event_bit(EventKind k) { return EventMask(1) << unsigned(k); }
constexpr EventMask kAllEvents = (EventMask(1) << kEventKinds) - 1;

/// Name of a kind as written in events.csv and summary.json ("impact", ...).
const char* event_kind_name(EventKind k);

struct DustEvent {
  EventKind kind = EventKind::impact;
  double time_s = 0.0;                        ///< when it happened, s
  std::uint64_t cluster_id = 0;               ///< the cluster it happened to (or was born)
  /// ejection: the impacting cluster's id; merge: the number of clusters merged; else 0
  std::uint64_t other_id = 0;
  std::array<double, 3> position_m{};         ///< where, m
  std::array<double, 3> velocity_mps{};       ///< cluster velocity (impact: before it), m/s
  double weight = 0.0;                        ///< grains of the cluster (merge: of the group)
  double mass_kg = 0.0;                       ///< weight x grain mass, kg
  double ejected_grains = 0.0;                ///< impact: N_B per impacting grain (Eq. 19)
  double crater_volume_m3 = 0.0;              ///< impact: theta per impacting grain (Eq. 18)
};

/// Receives events in time order, after the step that made them.
using EventCallback = std::function<void(const DustEvent&)>;

}  // namespace dustwake

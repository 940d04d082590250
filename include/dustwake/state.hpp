// The saved state of a simulation: what Simulation::save_state() and DustCloud::save_state()
// return and load_state() takes back.
//
// A state is everything a step changes (wake markers and circulations, blade kinematics,
// collectives, trim and revolution averages, the wake integrator's step control, every dust
// cluster, the bed's erodible mass, counters and ledger; the dust's draws are keyed by the
// seed, ids and step and hold no state), not the case:
// it is loaded into an object built from the same case. Loading it and stepping on gives,
// bit for bit, the numbers the saved object would have given, and saving again gives the
// same bytes. The bytes are those of this build (byte order, sizes, format version): keep
// them for a restart on the same machine and version, not as an archive format.
#pragma once

#include <stdexcept>

namespace dustwake {

/// Thrown by load_state() for bytes that are not a state of this build and case (damaged,
/// truncated, from another case or version); the object is then left as it was.
class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dustwake

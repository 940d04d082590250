// VelocityField: induced velocity at a batch of points from a set of vortex segments.
//
// One interface for every way of summing Biot-Savart (the direct O(N M) sum now; a fast
// summation later). Implementations are built from a snapshot of the segments and are
// read-only afterwards, so one field may be evaluated from many threads. Velocities in m/s,
// positions in m, arrays of points packed as x0, y0, z0, x1, ...
#pragma once

#include <cstddef>
#include <memory>

namespace dustwake {

namespace field {
struct VortexSegments;
}

class VelocityField {
 public:
  virtual ~VelocityField() = default;
  /// Writes into `velocity` (3 n doubles) the velocity induced at the n `points` (3 n doubles).
  virtual void induced_velocity(const double* points, std::size_t n, double* velocity) const = 0;
};

/// The direct sum over all segments, parallel over points with OpenMP. The segments are
/// referenced, not copied: they must outlive the field and not change while it is used.
std::unique_ptr<VelocityField> make_direct_sum_field(const field::VortexSegments& segments);

}  // namespace dustwake

// Direct Biot-Savart sum: every point against every segment. O(points x segments); the inner
// loop runs over the structure-of-arrays segments so that the compiler vectorises it.
#include <omp.h>

#include "dustwake/velocity_field.hpp"
#include "field/segment_kernel.hpp"
#include "field/vortex_segments.hpp"

namespace dustwake {
namespace {

class DirectSumField final : public VelocityField {
 public:
  explicit DirectSumField(const field::VortexSegments& s) : s_(s) {}

  void induced_velocity(const double* points, std::size_t n, double* velocity) const override {
    const std::size_t m = s_.size();
    const double* ax = s_.ax.data();
    const double* ay = s_.ay.data();
    const double* az = s_.az.data();
    const double* bx = s_.bx.data();
    const double* by = s_.by.data();
    const double* bz = s_.bz.data();
    const double* g = s_.gamma_over_4pi.data();
    const double* rc4 = s_.rc4.data();
    // Points are independent and each sums its segments in a fixed order: the result does
    // not depend on the thread count.
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < static_cast<long long>(n); ++i) {
      const double px = points[3 * i], py = points[3 * i + 1], pz = points[3 * i + 2];
      double u = 0.0, v = 0.0, w = 0.0;
#pragma omp simd reduction(+ : u, v, w)
      for (std::size_t j = 0; j < m; ++j) {
        field::add_segment_velocity(px, py, pz, ax[j], ay[j], az[j], bx[j], by[j], bz[j], g[j],
                                    rc4[j], u, v, w);
      }
      velocity[3 * i] = u;
      velocity[3 * i + 1] = v;
      velocity[3 * i + 2] = w;
    }
  }

 private:
  const field::VortexSegments& s_;
};

}  // namespace

std::unique_ptr<VelocityField> make_direct_sum_field(const field::VortexSegments& segments) {
  return std::make_unique<DirectSumField>(segments);
}

}  // namespace dustwake

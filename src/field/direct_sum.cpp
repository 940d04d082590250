// Direct Biot-Savart sum: every point against every segment, O(points x segments), as a
// plain loop over VortexSegments. This is the scalar reference of the vectorised sum
// (direct_kernel.cpp). It stays scalar because this file is compiled without
// -fno-math-errno -fno-trapping-math (see CMakeLists.txt): GCC cannot vectorise the kernel's
// sqrt and selects here, whatever the `omp simd` below asks.
#include <omp.h>

#include "dustwake/velocity_field.hpp"
#include "field/direct_kernel.hpp"
#include "field/segment_kernel.hpp"
#include "field/vortex_segments.hpp"

namespace dustwake {
namespace {

// One point against all segments. Compiled twice, for AVX2 and for the baseline, and picked
// at load time (GCC function multi-versioning): the same binary runs everywhere and uses
// 4-wide vectors where the processor has them.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
void sum_segments(double px, double py, double pz, const field::VortexSegments& s,
                  double* out) {
  const std::size_t m = s.size();
  const double* ax = s.ax.data();
  const double* ay = s.ay.data();
  const double* az = s.az.data();
  const double* bx = s.bx.data();
  const double* by = s.by.data();
  const double* bz = s.bz.data();
  const double* g = s.gamma_over_4pi.data();
  const double* rc4 = s.rc4.data();
  const double* inv_l2 = s.inv_l2.data();
  double u = 0.0, v = 0.0, w = 0.0;
#pragma omp simd reduction(+ : u, v, w)
  for (std::size_t j = 0; j < m; ++j) {
    field::add_segment_velocity(px, py, pz, ax[j], ay[j], az[j], bx[j], by[j], bz[j], g[j],
                                rc4[j], inv_l2[j], u, v, w);
  }
  out[0] = u;
  out[1] = v;
  out[2] = w;
}

class DirectSumField final : public VelocityField {
 public:
  explicit DirectSumField(const field::VortexSegments& s) : s_(s) {}

  void induced_velocity(const double* points, std::size_t n, double* velocity) const override {
    field::direct_sum_scalar(s_, points, n, velocity);
  }

 private:
  const field::VortexSegments& s_;
};

}  // namespace

namespace field {

void direct_sum_scalar(const VortexSegments& s, const double* points, std::size_t n,
                       double* velocity) {
  // Points are independent and each sums its segments in a fixed order: the result does
  // not depend on the thread count.
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < static_cast<long long>(n); ++i) {
    sum_segments(points[3 * i], points[3 * i + 1], points[3 * i + 2], s, velocity + 3 * i);
  }
}

std::unique_ptr<VelocityField> make_reference_direct_field(const VortexSegments& segments) {
  return std::make_unique<DirectSumField>(segments);
}

}  // namespace field

std::unique_ptr<VelocityField> make_direct_sum_field(const field::VortexSegments& segments) {
  return std::make_unique<DirectSumField>(segments);
}

}  // namespace dustwake

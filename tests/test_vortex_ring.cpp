// A thin-core vortex ring under its own induction, moved by the ARKODE marker integrator:
// its speed against Kelvin's U = Gamma/(4 pi R) (ln(8R/a) - beta), and a ring approaching
// the ground (method of images).
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "dustwake/velocity_field.hpp"
#include "field/segment_kernel.hpp"
#include "field/vortex_segments.hpp"
#include "wake/marker_integrator.hpp"

using dustwake::field::kPi;
using dustwake::field::Vec3;

namespace {

struct RingRun {
  double speed;       // mean axial speed, m/s
  double min_z;       // lowest marker height reached, m
  double max_radius;  // largest mean radius reached, m
};

// A ring of n markers, radius R, centre height z0, circulation gamma (positive: moves
// toward -z), core radius a; integrated over `duration` seconds.
RingRun run_ring(int n, double radius, double z0, double gamma, double a, double duration,
                 bool images, int samples = 1) {
  std::vector<double> y;
  for (int i = 0; i < n; ++i) {
    const double th = 2 * kPi * i / n;
    y.insert(y.end(), {radius * std::cos(th), radius * std::sin(th), z0});
  }
  dustwake::field::VortexSegments segs;
  const dustwake::wake::MarkerIntegrator::Rhs rhs = [&](double, const double* p, double* dp,
                                                        std::size_t len) {
    segs.clear();
    const int m = int(len / 3);
    for (int i = 0; i < m; ++i) {
      const int j = (i + 1) % m;
      // Segment direction i -> j is counter-clockwise seen from above: with gamma > 0 the
      // ring's self-induced motion is toward -z.
      segs.add_with_image(Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]),
                          Vec3(p[3 * j], p[3 * j + 1], p[3 * j + 2]), -gamma, a, images);
    }
    dustwake::make_direct_sum_field(segs)->induced_velocity(p, len / 3, dp);
  };
  dustwake::wake::MarkerIntegrator integrator(1e-8, 1e-10);
  RingRun out{0.0, z0, radius};
  double t = 0.0;
  for (int s = 0; s < samples; ++s) {
    integrator.advance(y, t, t + duration / samples, rhs);
    t += duration / samples;
    double r_mean = 0.0;
    for (int i = 0; i < n; ++i) {
      out.min_z = std::min(out.min_z, y[3 * i + 2]);
      r_mean += std::hypot(y[3 * i], y[3 * i + 1]) / n;
    }
    out.max_radius = std::max(out.max_radius, r_mean);
  }
  double z_mean = 0.0;
  for (int i = 0; i < n; ++i) z_mean += y[3 * i + 2] / n;
  out.speed = (z0 - z_mean) / duration;
  return out;
}

}  // namespace

TEST_CASE("vortex ring: Kelvin's speed through the SUNDIALS path, converging with segments") {
  const double radius = 1.0, gamma = 1.0, a = 0.05 * radius;
  // beta of this kernel's core model. The segment kernel becomes, for segments short
  // against the core, the point kernel q(r) = r^2/sqrt(r^4 + a^4) times Biot-Savart. The ring
  // speed of a point kernel is Gamma/(4 pi R)(ln(8R/a) - 1 + int_0^inf (q - q_RM) dx/x) with
  // q_RM = x^3/(1 + x^2)^(3/2) the Rosenhead-Moore kernel (beta = 1; Saffman, Vortex
  // Dynamics, sec. 11.2). The integral is 1 - ln(2)/2 in closed form, so beta = ln(2)/2.
  const double beta = std::log(2.0) / 2.0;
  const double kelvin = gamma / (4 * kPi * radius) * (std::log(8 * radius / a) - beta);
  const double kelvin_energy = gamma / (4 * kPi * radius) * (std::log(8 * radius / a) - 0.5);
  const double duration = 0.2 * radius / kelvin;  // moves 0.2 R
  double previous_error = 1e9;
  for (int n : {64, 128, 256, 512, 1024, 2048}) {
    const double u = run_ring(n, radius, 0.0, gamma, a, duration, false).speed;
    const double error = std::abs(u / kelvin - 1.0);
    MESSAGE("N = " << n << ": U = " << u << " m/s, Kelvin (beta = ln2/2) " << kelvin
                   << ", error " << 100 * error << "%; against beta = 1/2: "
                   << 100 * (u / kelvin_energy - 1.0) << "%");
    CHECK(error < previous_error);  // converges as the segment count grows
    previous_error = error;
  }
  CHECK(previous_error < 0.03);
}

TEST_CASE("vortex ring approaching the ground: slows, expands, never crosses z = 0") {
  const double radius = 1.0, gamma = 1.0, a = 0.05;
  const double kelvin = gamma / (4 * kPi * radius) * (std::log(8 * radius / a) - 0.35);
  const double free = run_ring(128, radius, 1.5, gamma, a, 0.5 / kelvin, false).speed;
  const RingRun ground = run_ring(128, radius, 1.5, gamma, a, 0.5 / kelvin, true);
  MESSAGE("speed free " << free << ", toward the ground " << ground.speed);
  CHECK(ground.speed < free);
  const RingRun landing = run_ring(128, radius, 1.0, gamma, a, 6.0 / kelvin, true, 12);
  MESSAGE("landing ring: lowest marker z = " << landing.min_z << ", largest radius "
                                             << landing.max_radius);
  CHECK(landing.max_radius > 1.5 * radius);  // spreads radially along the ground
  CHECK(landing.min_z > 0.0);
}

TEST_CASE("markers a step carried below the image plane go back to their mirror points") {
  std::vector<double> y{1.0, 2.0, -0.01, -3.0, 0.5, 0.3, 0.0, 0.0, 0.0};
  dustwake::wake::mirror_markers_above_ground(y);
  const std::vector<double> mirrored{1.0, 2.0, 0.01, -3.0, 0.5, 0.3, 0.0, 0.0, 0.0};
  CHECK(y == mirrored);
}

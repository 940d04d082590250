// The near-ground coupling's stages of DustCloud::step ([dust.coupling]; grain_borne_stress.hpp):
// the reduced u* a cluster feels, the per-slot drag momentum gains of the parallel transport,
// their sum per cell in id order, and the step's close. Also the surface u* the run reports
// and lift-off's n_held per class (lift_off_rate.hpp).
#include <cmath>

#include "dust/dust_cloud_impl.hpp"
#include "dust/grain_physics.hpp"
#include "dust/id_order.hpp"
#include "dust/lift_off_rate.hpp"

namespace dustwake {

using dust::Vec3;

void DustCloud::Impl::set_up_coupling() {
  const DustSettings& d = *c.dust;
  if (d.coupling && d.bed)
    stress = dust::GrainBorneStress(*d.coupling, cloud.centre[0], cloud.centre[1], d.bed->size_m);
  track_surface_ustar = d.coupling.has_value() || c.rotors.empty();
  // A resting cluster's share holds the top layer (unit weights) or the erodible column.
  const BedSettings bed = d.bed ? *d.bed : BedSettings{};
  for (std::size_t k = 0; k < cloud.classes.size(); ++k) {
    const double dk = cloud.classes[k].diameter_m;
    const double f = k < d.bins.size() ? d.bins[k].mass_fraction : 1.0;
    const double layer = bed.weights == BedWeights::mass ? bed.depth_m : dk;
    lift_off_held.push_back(dust::grains_held_per_m2(f, bed.packing, layer, dk));
  }
}

// u*_eff / u* at the cluster's cell, from the undisturbed tau = rho u*^2 (SPEC 2's log law).
double DustCloud::Impl::coupling_scale(std::size_t i, const double* U, double u_delta) const {
  const ClusterStore& s = cloud.store;
  const double u_star = dust::friction_velocity(u_delta, delta, s.diameter[i]);
  const double tau = c.air.density_kg_m3 * u_star * u_star;
  return stress->speed_scale(stress->cell_at(s.x[i], s.y[i]), U[0], U[1], tau);
}

// The kernel's part: m w (V_after - V_before) in x and y of a cluster that started the step
// below delta + the saltation height, by drag alone (gravity is vertical, the ground's
// impulse comes after). Written per slot; sum_grain_stress adds them up in id order.
void DustCloud::Impl::record_drag_gain(std::size_t i, const Vec3& V, double x0, double y0,
                                       double z0) {
  if (!stress || !(z0 < delta + c.dust->coupling->saltation_height_m)) return;
  const ClusterStore& s = cloud.store;
  const double m = s.mass(i);
  gain_cell[i] = stress->cell_at(x0, y0);
  gain_x[i] = m * (s.vx[i] - V[0]);
  gain_y[i] = m * (s.vy[i] - V[1]);
}

// A flight after an impact (serial, in event order): the same gain from where it left.
void DustCloud::Impl::add_flight_gain(std::size_t j, double x0, double y0, double z0,
                                      const Vec3& v0) {
  if (!stress || !(z0 < delta + c.dust->coupling->saltation_height_m)) return;
  const long cell = stress->cell_at(x0, y0);
  if (cell < 0) return;
  const ClusterStore& s = cloud.store;
  const double m = s.mass(j);
  stress->add(cell, m * (s.vx[j] - v0[0]), m * (s.vy[j] - v0[1]));
}

// In id order (id_order.hpp), so that the sums depend on neither the thread count nor the
// order of the slots.
void DustCloud::Impl::sum_grain_stress() {
  if (!stress && !track_surface_ustar) return;
  double sum = 0.0;
  std::size_t n = 0;
  dust::for_each_by_id(cloud.store, [&](std::size_t i) {
    if (stress && gain_cell[i] >= 0) stress->add(gain_cell[i], gain_x[i], gain_y[i]);
    if (track_surface_ustar && !std::isnan(ustar_seen[i])) {
      sum += ustar_seen[i];
      ++n;
    }
  });
  if (!track_surface_ustar) return;
  surface_ustar = n > 0 ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
}

void DustCloud::Impl::close_grain_stress(double dt) {
  if (stress) stress->close_step(dt);
}

}  // namespace dustwake

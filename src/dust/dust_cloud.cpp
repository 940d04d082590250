// DustCloud: construction, the state's transfer, the public accessors and the step as a
// sequence of stages (dust_cloud_impl.hpp lists them; the sequence is in dust_cloud.hpp).
#include "dustwake/dust_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "dust/cluster_merge.hpp"
#include "dust/dust_cloud_impl.hpp"
#include "dust/id_order.hpp"
#include "core/state_archive.hpp"

namespace dustwake {

using dust::CompensatedSum;

DustCloud::Impl::Impl(const Case& cs)
    : c(cs), cloud(dust::lay_out_cloud(cs)), delta(cs.bl_thickness_m()),
      surface(cs.dust->surface_height_m()) {
  first_mobilised.assign(cloud.classes.size(), -1.0);
  closest_lift_off.assign(cloud.classes.size(), -1.0);
  exited_weight.assign(cloud.classes.size(), 0.0);
  const DustSettings& d = *cs.dust;
  merge = d.merge;
  if (!merge && d.bombardment && d.bombardment->mode == BombardmentMode::cluster)
    merge = MergeSettings{};
  if (d.bombardment && d.bed) {
    // The erodible column below the bed's surface sample (unit weights); with mass weights
    // the bed clusters carry it already (ground_reservoir.hpp).
    std::vector<double> kg_per_m2(cloud.classes.size(), 0.0);
    if (d.bed->weights == BedWeights::unit)
      for (std::size_t k = 0; k < d.bins.size(); ++k)
        kg_per_m2[k] = d.bins[k].mass_fraction * d.density_kg_m3 * d.bed->packing * d.bed->depth_m;
    reservoir = dust::GroundReservoir(cloud.centre[0], cloud.centre[1], d.bed->size_m,
                                      d.bombardment->bed_cell_m, kg_per_m2);
  }
  CompensatedSum initial;
  for (std::size_t i = 0; i < cloud.store.size(); ++i) initial.add(cloud.store.mass(i));
  initial.add(reservoir.total_kg());
  initial_kg = initial.value();
  initial_cell_kg = cell_masses();
  set_up_coupling();
  // A plane gate is as wide as the bed (without a bed, the domain box).
  const double plane_width = d.bed ? d.bed->size_m : 2.0 * cloud.half_width_m;
  gates = dust::FluxGateCounter(d.flux_gates, cloud.centre, plane_width);
}

// Everything a step changes (dustwake/state.hpp); the layout, classes and settings come
// from the case. The random draws are keyed by the seed, ids and step (keyed_random.hpp), so
// they hold no state of their own.
template <class Archive>
void DustCloud::Impl::transfer_state(Archive& a) {
  a.tag("DUST");
  std::uint64_t classes = cloud.classes.size();
  a(classes);
  if (classes != cloud.classes.size())
    throw StateError("dust state: it has " + std::to_string(classes) + " size classes, this case " +
                     std::to_string(cloud.classes.size()));
  a(t, step_index, counters.entrainments, counters.depositions, counters.exits, counters.impacts,
    counters.rebounds, counters.ejections, counters.returned_to_bed, counters.merges,
    counters.merged_away, exited_kg, exited_weight, first_mobilised, closest_lift_off);
  const std::size_t cells = reservoir.cells_times_classes();
  a.tag("BED_");
  a(reservoir);
  a.tag("CLUS");
  a(cloud.store);
  if (stress) {  // [dust.coupling] only, so a state without it keeps its bytes
    a.tag("CPL_");
    a(*stress);
  }
  if constexpr (!Archive::saving) {
    for (const auto* v : {&exited_weight, &first_mobilised, &closest_lift_off})
      if (v->size() != cloud.classes.size())
        throw StateError("dust state: a per-class list does not match the case's size classes");
    if (reservoir.cells_times_classes() != cells)
      throw StateError("dust state: the bed's cells do not match the case's bed");
    const ClusterStore& s = cloud.store;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.size_class[i] < 0 || std::size_t(s.size_class[i]) >= cloud.classes.size() ||
          s.site[i] >= std::int32_t(cloud.sites.size()))
        throw StateError("dust state: cluster slot " + std::to_string(i) + " is damaged");
    events.clear();
    resting_by_cell.clear();
    resting_index_built = false;
  }
}
DustCloud::DustCloud(const Case& c) {
  if (!c.dust) throw CaseError("DustCloud needs a case with a [dust] table");
  impl_ = std::make_unique<Impl>(c);
}

DustCloud::~DustCloud() = default;

double DustCloud::time() const { return impl_->t; }

std::string DustCloud::save_state() const {
  core::StateWriter w;
  impl_->transfer_state(w);
  return w.take();
}

void DustCloud::load_state(const std::string& bytes) {
  core::load_all_or_nothing(*impl_, bytes, save_state(), "dust state");
}
const ClusterStore& DustCloud::clusters() const { return impl_->cloud.store; }

void DustCloud::permute_slots(std::uint64_t seed) {
  ClusterStore& s = impl_->cloud.store;
  std::vector<std::size_t> from(s.size());
  std::iota(from.begin(), from.end(), std::size_t(0));
  std::shuffle(from.begin(), from.end(), std::mt19937_64(seed));
  s.reorder(from);
  impl_->resting_index_built = false;
}
const std::vector<SizeClass>& DustCloud::size_classes() const { return impl_->cloud.classes; }
const DustCounters& DustCloud::counters() const { return impl_->counters; }
double DustCloud::bl_thickness_m() const { return impl_->delta; }
const std::vector<std::uint64_t>& DustCloud::tracer_ids() const { return impl_->cloud.tracer_ids; }
double DustCloud::surface_friction_velocity_mps() const { return impl_->surface_ustar; }

GrainStressMap DustCloud::grain_borne_stress() const {
  GrainStressMap g;
  if (!impl_->stress) return g;
  const dust::GrainBorneStress& st = *impl_->stress;
  g.x0_m = st.x0_m();
  g.y0_m = st.y0_m();
  g.cell_m = st.cell_m();
  g.cells_per_side = st.cells_per_side();
  for (long k = 0; k < g.cells_per_side * g.cells_per_side; ++k) {
    g.tau_p_x.push_back(st.tau_p_x(k));
    g.tau_p_y.push_back(st.tau_p_y(k));
    g.relaxed_x.push_back(st.relaxed_x(k));
    g.relaxed_y.push_back(st.relaxed_y(k));
  }
  return g;
}
const std::vector<double>& DustCloud::flux_gate_step_kg() const { return impl_->gates.step_kg(); }
const std::vector<double>& DustCloud::flux_gate_widths_m() const { return impl_->gates.widths_m(); }

std::size_t DustCloud::add_event_callback(EventMask mask, EventCallback callback) {
  impl_->callbacks.emplace_back(mask, std::move(callback));
  impl_->wanted |= mask;
  return impl_->callbacks.size() - 1;
}

void DustCloud::set_event_callback_mask(std::size_t callback, EventMask mask) {
  Impl& m = *impl_;
  m.callbacks.at(callback).first = mask;
  m.wanted = 0;
  for (const auto& c : m.callbacks) m.wanted |= c.first;
}

// One step (dust_cloud.hpp): the carrier's velocity, the turbulence, every cluster's
// transport, then in serial the lift-offs and impacts in time order, the exits, merging and
// the step's events.
void DustCloud::step(double dt, const AirVelocity& air) {
  Impl& m = *impl_;
  m.events.clear();
  m.resting_index_built = false;
  m.sample_air(air);
  m.draw_turbulence();
  m.gates.begin_step(m.cloud.store);
  m.transport(dt);
  m.sum_grain_stress();
  dust::ImpactQueue queue = m.record_lift_offs();
  m.process_impacts(queue, dt);
  m.gates.end_step(m.cloud.store);
  m.remove_exits(dt);
  m.close_grain_stress(dt);
  m.t += dt;
  ++m.step_index;
  m.slump_bed();
  m.merge_to_budget();
  m.deliver_events();
}

namespace {
// Lift-off leaves x and y unchanged in its step (no horizontal speed yet).
double radius_from(const dust::InitialCloud& cloud, double x, double y) {
  return std::hypot(x - cloud.centre[0], y - cloud.centre[1]);
}
}  // namespace

// The transport's lift-offs (counted, in slot order) and its impacts (queued by time).
dust::ImpactQueue DustCloud::Impl::record_lift_offs() {
  ClusterStore& s = cloud.store;
  dust::ImpactQueue queue;
  for (std::size_t i = 0; i < outcome.size(); ++i) {
    if (outcome[i] == dust::unchanged) continue;
    if (outcome[i] & dust::lifted) {
      ++counters.entrainments;
      if (s.origin[i] == ClusterOrigin::bed) s.origin[i] = ClusterOrigin::entrained;
      double& first = first_mobilised[std::size_t(s.size_class[i])];
      if (first < 0.0) first = t;
      const double r = radius_from(cloud, s.x[i], s.y[i]);
      double& closest = closest_lift_off[std::size_t(s.size_class[i])];
      if (closest < 0.0 || r < closest) closest = r;
      emit(EventKind::entrainment, t, i);
    }
    if (outcome[i] & dust::impacted)
      queue.push(dust::PendingImpact{impact_s[i], s.id[i], i, 0, impact_flow[i], false});
  }
  return queue;
}

// In time order; the flux gates count each path to its impact point, where what it makes is
// born (dust_impacts.cpp adds clusters only there).
void DustCloud::Impl::process_impacts(dust::ImpactQueue& queue, double dt) {
  const ClusterStore& s = cloud.store;
  while (!queue.empty()) {
    const dust::PendingImpact hit = queue.top();
    queue.pop();
    const double px = s.x[hit.slot], py = s.y[hit.slot];
    gates.reach(hit.slot, px, py, s.mass(hit.slot));
    process_impact(hit, dt, queue);
    gates.born(s, px, py);
  }
}

// Exits, at the step's end, over every cluster (those born this step included), and the
// clusters emptied into the bed; the ledger's sums in id order (id_order.hpp).
void DustCloud::Impl::remove_exits(double dt) {
  ClusterStore& s = cloud.store;
  std::vector<char> keep(s.size(), 1);
  bool any_exit = !absorbed.empty();
  for (std::size_t i : absorbed) keep[i] = 0;  // their grains are in the bed's store now
  absorbed.clear();
  dust::for_each_by_id(s, [&](std::size_t i) {
    if (!keep[i] || !outside(s.x[i], s.y[i], s.z[i])) return;
    ++counters.exits;
    emit(EventKind::exit, t + dt, i);
    exited_kg.add(s.mass(i));
    exited_weight[std::size_t(s.size_class[i])] += s.weight[i];
    keep[i] = 0;
    any_exit = true;
  });
  if (any_exit) s.compact(keep);
}

// Merging to the budget (SPEC 6), one event per call that merged anything: other_id is the
// number of groups merged, weight the clusters removed.
void DustCloud::Impl::merge_to_budget() {
  if (!merge) return;
  const dust::MergeStatistics ms =
      dust::merge_clusters(cloud.store, *merge, t, dust::MergeDraws{c.run.seed, step_index}, surface);
  if (ms.groups == 0) return;
  counters.merges += ms.groups;
  counters.merged_away += ms.clusters_before - ms.clusters_after;
  if (!(wanted & event_bit(EventKind::merge))) return;
  DustEvent e;
  e.kind = EventKind::merge;
  e.time_s = t;
  e.other_id = std::uint64_t(ms.groups);
  e.weight = double(ms.clusters_before - ms.clusters_after);
  events.push_back(e);
}

void DustCloud::Impl::deliver_events() {
  if (events.empty()) return;
  std::stable_sort(events.begin(), events.end(),
                   [](const DustEvent& a, const DustEvent& b) { return a.time_s < b.time_s; });
  for (const auto& [mask, callback] : callbacks)
    for (const DustEvent& e : events)
      if (mask & event_bit(e.kind)) callback(e);
}

}  // namespace dustwake

// The C API's event records (dustwake.h, Event records): the dust's own events of the last
// internal step, one record each, as events.csv has them.
//
// The records come from the engine's event path (DustCloud::add_event_callback, the one that
// feeds events.csv): the handle registers one callback the first time records are asked for
// and sets its kinds with DustCloud::set_event_callback_mask(), 0 when they are off, so that
// the engine makes no event that nobody reads. internal_step() (dustwake.cpp) empties the
// records before each internal step, and the callback appends that step's, in time order.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "capi_internal.hpp"
#include "dustwake/dust_events.hpp"

namespace dustwake::capi {
namespace {

using dustwake::DustEvent;
using dustwake::EventKind;
using dustwake::EventMask;

EventMask engine_mask(unsigned mask) {
  EventMask m = 0;
  for (const auto& [bit, kind] : kApiEventKinds)
    if (mask & unsigned(bit)) m |= dustwake::event_bit(kind);
  return m;
}

int kind_bit(EventKind kind) {
  for (const auto& [bit, k] : kApiEventKinds)
    if (k == kind) return int(bit);
  return 0;  // not reached: every engine kind has a bit
}

// One engine event as its record (dustwake.h, dw_event_record): ids that do not apply are -1
// (events.csv writes 0 there).
dw_event_record to_record(const DustEvent& e) {
  dw_event_record r{};
  r.kind = kind_bit(e.kind);
  const bool merge = e.kind == EventKind::merge;
  r.cluster_id = merge ? -1 : std::int64_t(e.cluster_id);
  r.other_id = merge || e.kind == EventKind::ejection ? std::int64_t(e.other_id) : -1;
  r.time_s = e.time_s;
  for (int k = 0; k < 3; ++k) {
    r.position_m[k] = e.position_m[std::size_t(k)];
    r.velocity_mps[k] = e.velocity_mps[std::size_t(k)];
  }
  r.weight = e.weight;
  r.mass_kg = e.mass_kg;
  r.ejected_grains = e.ejected_grains;
  r.crater_volume_m3 = e.crater_volume_m3;
  return r;
}

}  // namespace

void set_record_mask(dw_sim& s, unsigned mask) {
  s.records.clear();
  s.record_mask = mask;
  DustCloud* dust = s.dust();
  if (!dust) return;
  if (!s.records_callback) {
    if (mask == 0) return;  // never asked for: nothing registered, nothing made
    dw_sim* const handle = &s;  // the cloud lives in the handle, so the pointer outlives it
    s.records_callback = dust->add_event_callback(
        0, [handle](const DustEvent& e) { handle->records.push_back(to_record(e)); });
  }
  dust->set_event_callback_mask(*s.records_callback, engine_mask(mask));
}

}  // namespace dustwake::capi

using namespace dustwake::capi;

extern "C" {

dw_status dw_sim_set_event_records(dw_sim* sim, unsigned mask) {
  return guard(sim, "dw_sim_set_event_records", Access::write, [&] {
    if (mask & ~unsigned(DW_EVENT_ALL))
      fail(DW_ERR_ARGUMENT, "mask = " + std::to_string(mask) +
                                " has bits outside DW_EVENT_ALL (" + std::to_string(DW_EVENT_ALL) + ")");
    set_record_mask(*sim, mask);
  });
}

dw_status dw_sim_event_record_count(const dw_sim* sim, size_t* count) {
  return guard(sim, "dw_sim_event_record_count", Access::read, [&] {
    require_pointer(count, "count");
    *count = sim->records.size();
  });
}

dw_status dw_sim_event_records(const dw_sim* sim, size_t first, size_t capacity,
                               dw_event_record* out, size_t* written) {
  return guard(sim, "dw_sim_event_records", Access::read, [&] {
    require_pointer(written, "written");
    const std::size_t n = sim->records.size();
    if (first > n)
      fail(DW_ERR_ARGUMENT, "first = " + std::to_string(first) + " is beyond the " +
                                std::to_string(n) + " records (dw_sim_event_record_count)");
    if (capacity > 0) require_pointer(out, "out");
    const std::size_t k = std::min(capacity, n - first);
    std::copy(sim->records.begin() + long(first), sim->records.begin() + long(first + k), out);
    *written = k;
  });
}

}  // extern "C"

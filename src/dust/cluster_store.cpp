// ClusterStore: appending, compacting and reordering the structure of arrays.
#include "dustwake/cluster_store.hpp"

#include "dust/grain_physics.hpp"
#include "dustwake/state.hpp"

#include <cmath>
#include <string>

namespace dustwake {
namespace {

template <typename T>
void keep_only(std::vector<T>& v, const std::vector<char>& keep) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (keep[i]) v[out++] = v[i];
  v.resize(out);
}

template <typename T>
void take_from(std::vector<T>& v, const std::vector<std::size_t>& from) {
  std::vector<T> out;
  out.reserve(v.size());
  for (std::size_t i : from) out.push_back(v[i]);
  v.swap(out);
}

}  // namespace

template <class F>
void ClusterStore::for_each_array(F&& f) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &vx1, &vy1, &vz1, &vx2, &vy2, &vz2, &tu, &tv, &tw,
                  &flight_s, &flight_m, &relift_vx, &relift_vy, &diameter, &density, &weight, &birth_time})
    f(*v);
  f(history);
  f(state);
  f(origin);
  f(id);
  f(size_class);
  f(site);
}

std::size_t ClusterStore::add(double px, double py, double pz, double diameter_m,
                              double density_kg_m3, double w, ClusterState s, ClusterOrigin o,
                              double t, int cls, std::int32_t bed_site) {
  x.push_back(px);
  y.push_back(py);
  z.push_back(pz);
  for (auto* v : {&vx, &vy, &vz, &vx1, &vy1, &vz1, &vx2, &vy2, &vz2, &tu, &tv, &tw, &flight_s,
                  &flight_m, &relift_vx, &relift_vy})
    v->push_back(0.0);
  history.push_back(0);
  diameter.push_back(diameter_m);
  density.push_back(density_kg_m3);
  weight.push_back(w);
  state.push_back(s);
  origin.push_back(o);
  birth_time.push_back(t);
  id.push_back(next_id_++);
  size_class.push_back(cls);
  site.push_back(bed_site);
  return x.size() - 1;
}

void ClusterStore::check_lengths() const {
  const std::size_t n = x.size();
  for (std::size_t len : {y.size(), z.size(), vx.size(), vy.size(), vz.size(), vx1.size(),
                          vy1.size(), vz1.size(), vx2.size(), vy2.size(), vz2.size(),
                          history.size(), tu.size(), tv.size(), tw.size(), flight_s.size(),
                          flight_m.size(), relift_vx.size(), relift_vy.size(), diameter.size(), density.size(), weight.size(),
                          state.size(), origin.size(), birth_time.size(), id.size(),
                          size_class.size(), site.size()})
    if (len != n)
      throw StateError("cluster state: the arrays have different lengths (" + std::to_string(n) +
                       " and " + std::to_string(len) + ")");
  // Values the step would index or divide by must be sane; a damaged position or speed would
  // make a cell index from a NaN.
  auto finite = [](double v) { return std::isfinite(v); };
  for (std::size_t i = 0; i < n; ++i)
    if (id[i] >= next_id_ || std::uint8_t(state[i]) > 3 || std::uint8_t(origin[i]) > 5 ||
        history[i] > 2 || site[i] < -1 || !finite(x[i]) || !finite(y[i]) || !finite(z[i]) ||
        !finite(vx[i]) || !finite(vy[i]) || !finite(vz[i]) || !finite(vx1[i]) ||
        !finite(vy1[i]) || !finite(vz1[i]) || !finite(vx2[i]) || !finite(vy2[i]) ||
        !finite(vz2[i]) || !finite(tu[i]) || !finite(tv[i]) || !finite(tw[i]) ||
        !(flight_s[i] >= 0.0) || !(flight_m[i] >= 0.0) || !finite(relift_vx[i]) ||
        !finite(relift_vy[i]) || !(diameter[i] > 0.0) || !(density[i] > 0.0) ||
        !(weight[i] >= 0.0) || !finite(weight[i]) || !finite(birth_time[i]))
      throw StateError("cluster state: cluster slot " + std::to_string(i) + " is damaged");
}

void ClusterStore::compact(const std::vector<char>& keep) {
  for_each_array([&](auto& v) { keep_only(v, keep); });
}

void ClusterStore::reorder(const std::vector<std::size_t>& from) {
  for_each_array([&](auto& v) { take_from(v, from); });
}

double ClusterStore::mass(std::size_t i) const {
  const double d = diameter[i];
  return weight[i] * density[i] * dust::kPi * d * d * d / 6.0;
}

}  // namespace dustwake

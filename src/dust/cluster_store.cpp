// ClusterStore: appending and compacting the structure of arrays.
#include "dustwake/cluster_store.hpp"

#include "dust/grain_physics.hpp"

namespace dustwake {
namespace {

template <typename T>
void keep_only(std::vector<T>& v, const std::vector<char>& keep) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (keep[i]) v[out++] = v[i];
  v.resize(out);
}

}  // namespace

std::size_t ClusterStore::add(double px, double py, double pz, double diameter_m,
                              double density_kg_m3, double w, ClusterState s, ClusterOrigin o,
                              double t, int cls, std::int32_t bed_site) {
  x.push_back(px);
  y.push_back(py);
  z.push_back(pz);
  for (auto* v : {&vx, &vy, &vz, &vx1, &vy1, &vz1, &vx2, &vy2, &vz2}) v->push_back(0.0);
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

void ClusterStore::compact(const std::vector<char>& keep) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &vx1, &vy1, &vz1, &vx2, &vy2, &vz2, &diameter,
                  &density, &weight, &birth_time})
    keep_only(*v, keep);
  keep_only(history, keep);
  keep_only(state, keep);
  keep_only(origin, keep);
  keep_only(id, keep);
  keep_only(size_class, keep);
  keep_only(site, keep);
}

double ClusterStore::mass(std::size_t i) const {
  const double d = diameter[i];
  return weight[i] * density[i] * dust::kPi * d * d * d / 6.0;
}

}  // namespace dustwake

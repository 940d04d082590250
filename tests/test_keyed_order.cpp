// Keyed random streams (random_streams.hpp): every draw of the dust is a function of the run
// seed, the stream, a cluster id, the step and an event, and every sum over clusters that
// feeds back runs in id order, so a run whose cluster slots are shuffled before every step
// (DustCloud::permute_slots, a testing aid) gives the same clusters, sorted by id, to the last
// bit, and the same ledger and counters. The cases bombard a bed in cluster mode with merging
// to a budget, with the paper's turbulence and with the Langevin model (mass-weighted bed and
// [dust.coupling] there, so that the resting clusters' share of a crater and the grain-borne
// stress are summed too).
#include <doctest/doctest.h>

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "dust_test_support.hpp"

using dust_test::make_cloud;
using dust_test::uniform_air;
using dustwake::ClusterStore;
using dustwake::DustCloud;

namespace {

// 2000 bed clusters of 100 um in a 20 m/s wind blowing down 2 m/s (test_bombardment.cpp's
// bed run): everything lifts, then impacts and ejects; the budget makes merging run.
std::string bombarded_bed(const std::string& turbulence_model, const std::string& weights,
                          bool coupling) {
  std::string t = "[run]\nseed = 23\n[dust]\ndiameter_um = 100\nturbulence = true\n"
                  "turbulence_model = \"" + turbulence_model + "\"\n"
                  "[dust.bed]\nparticles = 2000\nsize_m = 4.0\ncenter_m = [0, 0]\nweights = \"" +
                  weights + "\"\n"
                  "[dust.bombardment]\nmode = \"cluster\"\nspawning = \"sampled\"\nbed_cell_m = 1.0\n"
                  "[dust.merge]\nbudget = 1500\ncell_size_m = 0.5\nvelocity_bin_mps = 1.0\n";
  if (coupling) t += "[dust.coupling]\ncell_m = 1.0\n";
  return t;
}

// Steps the cloud; with `shuffle`, its slots are permuted (by a seed that changes every step)
// before each step.
std::unique_ptr<DustCloud> run(const std::string& toml, int steps, bool shuffle) {
  auto cloud = make_cloud(toml);
  const dustwake::AirVelocity wind = uniform_air(20.0, 0.0, -2.0);
  for (int n = 0; n < steps; ++n) {
    if (shuffle) cloud->permute_slots(1000 + std::uint64_t(n));
    cloud->step(0.005, wind);
  }
  return cloud;
}

std::vector<std::size_t> slots_by_id(const ClusterStore& s) {
  std::vector<std::size_t> order(s.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });
  return order;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The clusters that differ between a and b, matched by id (all of them when the ids differ).
long differing_clusters(const ClusterStore& a, const ClusterStore& b) {
  if (a.size() != b.size()) return long(std::max(a.size(), b.size()));
  const std::vector<std::size_t> ia = slots_by_id(a), ib = slots_by_id(b);
  long differ = 0;
  for (std::size_t k = 0; k < ia.size(); ++k) {
    const std::size_t i = ia[k], j = ib[k];
    const bool same =
        a.id[i] == b.id[j] && same_bits(a.x[i], b.x[j]) && same_bits(a.y[i], b.y[j]) &&
        same_bits(a.z[i], b.z[j]) && same_bits(a.vx[i], b.vx[j]) && same_bits(a.vy[i], b.vy[j]) &&
        same_bits(a.vz[i], b.vz[j]) && same_bits(a.vx1[i], b.vx1[j]) &&
        same_bits(a.vy1[i], b.vy1[j]) && same_bits(a.vz1[i], b.vz1[j]) &&
        same_bits(a.tu[i], b.tu[j]) && same_bits(a.tv[i], b.tv[j]) && same_bits(a.tw[i], b.tw[j]) &&
        same_bits(a.weight[i], b.weight[j]) && same_bits(a.flight_s[i], b.flight_s[j]) &&
        same_bits(a.flight_m[i], b.flight_m[j]) && a.state[i] == b.state[j] &&
        a.origin[i] == b.origin[j] && a.history[i] == b.history[j] &&
        same_bits(a.birth_time[i], b.birth_time[j]);
    differ += same ? 0 : 1;
  }
  return differ;
}

void check_same_run(const DustCloud& a, const DustCloud& b) {
  CHECK(differing_clusters(a.clusters(), b.clusters()) == 0);
  const dustwake::MassLedger la = a.ledger(), lb = b.ledger();
  CHECK(same_bits(la.exited_kg, lb.exited_kg));
  CHECK(same_bits(la.mobilised_kg, lb.mobilised_kg));
  CHECK(same_bits(la.bed_kg, lb.bed_kg));
  CHECK(same_bits(la.deposited_kg, lb.deposited_kg));
  CHECK(same_bits(la.resting_kg, lb.resting_kg));
  const dustwake::DustCounters &ca = a.counters(), &cb = b.counters();
  CHECK(ca.entrainments == cb.entrainments);
  CHECK(ca.impacts == cb.impacts);
  CHECK(ca.rebounds == cb.rebounds);
  CHECK(ca.ejections == cb.ejections);
  CHECK(ca.returned_to_bed == cb.returned_to_bed);
  CHECK(ca.merges == cb.merges);
  CHECK(ca.merged_away == cb.merged_away);
  CHECK(ca.exits == cb.exits);
  const dustwake::GrainStressMap ga = a.grain_borne_stress(), gb = b.grain_borne_stress();
  CHECK(ga.relaxed_x.size() == gb.relaxed_x.size());
  bool same_stress = true;
  for (std::size_t k = 0; k < ga.relaxed_x.size() && k < gb.relaxed_x.size(); ++k)
    same_stress = same_stress && same_bits(ga.relaxed_x[k], gb.relaxed_x[k]) &&
                  same_bits(ga.relaxed_y[k], gb.relaxed_y[k]);
  CHECK(same_stress);
}

}  // namespace

TEST_CASE("keyed streams: shuffling the cluster slots before every step gives the same dust to the last bit") {
  struct Setup {
    const char* what;
    std::string toml;
  };
  const Setup setups[] = {
      {"paper turbulence, unit bed", bombarded_bed("paper", "unit", false)},
      {"langevin turbulence, mass bed, coupling", bombarded_bed("langevin", "mass", true)},
  };
  const int steps = 30;
  for (const Setup& st : setups) {
    SUBCASE(st.what) {
      const auto plain = run(st.toml, steps, false);
      const auto shuffled = run(st.toml, steps, true);
      const dustwake::DustCounters& c = plain->counters();
      // The run did what the test is about: impacts that ejected, and merging.
      CHECK(c.impacts > 0);
      CHECK(c.ejections > 0);
      CHECK(c.merges > 0);
      MESSAGE(std::string(st.what) << ": " << plain->clusters().size() << " clusters, " << c.impacts
                      << " impacts, " << c.ejections << " ejections, " << c.merges << " merges");
      check_same_run(*plain, *shuffled);
    }
  }
}

TEST_CASE("keyed streams: one and two threads give the same bombarded, merged dust to the last bit") {
  const std::string toml = bombarded_bed("paper", "unit", false);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = run(toml, 30, false);
  omp_set_num_threads(2);
  const auto two = run(toml, 30, false);
  omp_set_num_threads(saved);
  CHECK(one->counters().ejections > 0);
  check_same_run(*one, *two);
}

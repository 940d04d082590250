// direct_entrainment_statements(): SPEC 8.2's mobilisation, height and speed statements judged
// on one run. Tolerances where the paper gives only "about" are stated in each row.
#include "cli/spec_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace dustwake::cli {
namespace {

constexpr double kMicro = 1e-6;
const double kPaperOrder[] = {100, 50, 500, 1000, 10};  // um, first mobilised first (Fig. 20)

std::string percent(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f%%", 100.0 * f);
  return b;
}

std::string number(double x, const char* unit) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3g %s", x, unit);
  return b;
}

std::string diameter_name(double d_m) {
  char b[32];
  std::snprintf(b, sizeof b, "%g um", d_m / kMicro);
  return b;
}

class Judge {
 public:
  Judge(const Case& c, const DustResult& d) : c_(c), d_(d) {}

  /// The class of diameter `um` micrometres, or -1.
  int cls(double um) const {
    for (std::size_t k = 0; k < d_.classes.size(); ++k)
      if (std::abs(d_.classes[k].size_class.diameter_m - um * kMicro) <= 1e-6 * um * kMicro)
        return int(k);
    return -1;
  }

  /// History value `column` of class k in the row nearest time t; nan if the run is shorter.
  double history(int k, const std::string& column, double t) const {
    const NumberTable& h = d_.history;
    const auto col = std::find(h.columns.begin(), h.columns.end(),
                               "class" + std::to_string(k) + "_" + column);
    if (col == h.columns.end() || h.rows.empty()) return NAN;
    const std::size_t j = std::size_t(col - h.columns.begin());
    const std::vector<double>* best = nullptr;
    for (const auto& row : h.rows)
      if (!best || std::abs(row[0] - t) < std::abs((*best)[0] - t)) best = &row;
    const double step = h.rows.size() > 1 ? h.rows[1][0] - h.rows[0][0] : 0.0;
    if (std::abs((*best)[0] - t) > step) return NAN;  // the run did not reach t
    return (*best)[j];
  }

  /// The histogram of class k at time t, or nullptr.
  const DustHistogram* histogram(const std::vector<DustHistogram>& hs, int k, double t) const {
    const double step = d_.history.rows.size() > 1
                            ? d_.history.rows[1][0] - d_.history.rows[0][0] : 1e-6;
    for (const DustHistogram& h : hs)
      if (h.size_class == k && std::abs(h.time_s - t) <= step) return &h;
    return nullptr;
  }

  /// Fraction of the class's mobilised grains in bins within [lo, hi).
  static double band(const DustHistogram& h, double lo, double hi) {
    double f = 0.0;
    for (std::size_t b = 0; b < h.fraction.size(); ++b) {
      const double a = double(b) * h.bin_width, e = a + h.bin_width;
      if (a >= lo - 1e-9 && e <= hi + 1e-9) f += h.fraction[b];
    }
    return f;
  }

  double radius() const { return c_.rotors.empty() ? NAN : c_.rotors.front().radius_m; }
  const DustResult& dust() const { return d_; }

 private:
  const Case& c_;
  const DustResult& d_;
};

const char* verdict(bool ok) { return ok ? "pass" : "miss"; }

/// The "dustwake" cell of a statement about time t that a shorter run cannot judge (its
/// verdict is "n/a", not "miss": nothing was measured to disagree with the paper).
std::string shorter_than(double t) {
  char b[48];
  std::snprintf(b, sizeof b, "run shorter than %g s", t);
  return b;
}

using Rows = std::vector<SpecStatement>;

void add_na(Rows& rows, std::string statement, std::string paper) {
  rows.push_back({std::move(statement), std::move(paper), "not in this run", "n/a"});
}

// Mobilisation (Figs. 14, 16): 1 um never.
void one_micron_row(const Judge& j, Rows& rows) {
  const int k = j.cls(1);
  if (k < 0) return add_na(rows, "1 um: nothing mobilised at 2 s and 3 s", "0");
  const double f2 = j.history(k, "mobilised_fraction", 2.0);
  const double f3 = j.history(k, "mobilised_fraction", 3.0);
  const bool have = std::isfinite(f2) && std::isfinite(f3);
  rows.push_back({"1 um: nothing mobilised at 2 s and 3 s", "0",
                  have ? percent(f2) + ", " + percent(f3) : shorter_than(3.0),
                  have ? verdict(f2 == 0.0 && f3 == 0.0) : "n/a"});
}

// 10 um lifted, except under the hub.
void ten_micron_row(const Judge& j, Rows& rows) {
  const char* what = "10 um: lifted and suspended, except under the hub (none within 0.25 R)";
  const int k = j.cls(10);
  // No 10 um class, or no rotor: "under the hub" has no hub to be under.
  if (k < 0 || !std::isfinite(j.radius())) return add_na(rows, what, "lifted; none under the hub");
  const double f3 = j.history(k, "mobilised_fraction", 3.0);
  if (!std::isfinite(f3))  // the run ended before 3 s: nothing to judge, not a miss
    return rows.push_back({what, "lifted; none under the hub", shorter_than(3.0), "n/a"});
  const double closest = j.dust().classes[std::size_t(k)].final.closest_lift_off_m;
  const double rmin = closest >= 0.0 ? closest / j.radius() : NAN;
  std::ostringstream ours;
  ours << percent(f3) << " mobilised; closest lift-off at r/R = " << rmin;
  rows.push_back({what, "lifted; none under the hub", ours.str(),
                  verdict(f3 > 0.0 && rmin > 0.25)});
}

// 100 um the largest fraction, at 2 s and 3 s. Fig. 16 does not say whether "mobilised" means
// moving now or lifted at least once: both.
void largest_fraction_rows(const Judge& j, Rows& rows) {
  const DustResult& d = j.dust();
  const std::pair<const char*, const char*> definitions[] = {
      {"mobilised_fraction", "moving now"}, {"ever_mobilised_fraction", "lifted at least once"}};
  for (const auto& [column, meaning] : definitions)
    for (double t : {2.0, 3.0}) {
      int best = -1;
      double best_f = -1.0;
      bool complete = true;
      for (std::size_t k = 0; k < d.classes.size(); ++k) {
        const double f = j.history(int(k), column, t);
        if (!std::isfinite(f)) complete = false;
        if (f > best_f) {
          best_f = f;
          best = int(k);
        }
      }
      const std::string what = std::string("100 um: the largest mobilised fraction (") +
                               meaning + ") at " + number(t, "s");
      if (j.cls(100) < 0 || d.classes.size() < 2) {
        add_na(rows, what, "100 um");
      } else if (!complete) {  // the classes are there, the run ended before t
        rows.push_back({what, "100 um", shorter_than(t), "n/a"});
      } else {
        rows.push_back({what, "100 um",
                        diameter_name(d.classes[std::size_t(best)].size_class.diameter_m) +
                            " (" + percent(best_f) + ")",
                        verdict(best == j.cls(100))});
      }
    }
}

// First mobilisation order (Fig. 20).
void first_mobilised_row(const Judge& j, Rows& rows) {
  const std::string what = "First mobilised in the order 100, 50, 500, 1000, 10 um";
  std::vector<std::pair<double, double>> firsts;  // (time, um) of the paper's five
  for (double um : kPaperOrder) {
    const int k = j.cls(um);
    if (k < 0) return add_na(rows, what, "100, 50, 500, 1000, 10");
    const double t = j.dust().classes[std::size_t(k)].final.first_mobilised_s;
    firsts.push_back({t < 0.0 ? INFINITY : t, um});
  }
  std::stable_sort(firsts.begin(), firsts.end());
  std::ostringstream ours;
  bool same = true;
  for (std::size_t i = 0; i < firsts.size(); ++i) {
    ours << (i ? ", " : "") << firsts[i].second;
    if (std::isfinite(firsts[i].first)) ours << " (" << firsts[i].first << " s)";
    else ours << " (never)";
    same = same && firsts[i].second == kPaperOrder[i] &&
           (i == 0 || firsts[i].first > firsts[i - 1].first);
  }
  rows.push_back({what, "100, 50, 500, 1000, 10", ours.str(), verdict(same)});
}

// Heights at 3 s (Figs. 17, 18): larger particles stay lower.
void height_order_row(const Judge& j, Rows& rows) {
  std::ostringstream ours;
  bool falling = true, reached = true;
  int classes = 0;
  double previous = INFINITY;
  for (double um : {10.0, 50.0, 100.0, 500.0, 1000.0}) {
    const int k = j.cls(um);
    if (k < 0) continue;
    const double h = j.history(k, "mean_height_m", 3.0);
    ours << (classes ? ", " : "") << um << " um: " << number(h, "m");
    reached = reached && std::isfinite(h);
    falling = falling && h < previous;
    previous = h;
    ++classes;
  }
  const char* what = "Larger particles stay lower (mean height of the mobilised at 3 s falls "
                     "with diameter from 10 um up)";
  // An ordering needs two diameters at least: one alone "falls" trivially.
  if (classes < 2) add_na(rows, "Larger particles stay lower at 3 s", "falls");
  else if (!reached) rows.push_back({what, "falls", shorter_than(3.0), "n/a"});
  else rows.push_back({what, "falls", ours.str(), verdict(falling)});
}

struct Band {
  double um, lo, hi;
  const char* what;
  const char* paper;
  double target;  // the paper's fraction
  int rule;       // 0: below target, 1: within a factor 3, 2: at least target
};

// The height bands at 3 s (Fig. 17).
void height_band_rows(const Judge& j, Rows& rows) {
  const Band heights[] = {
      {10, 3.0, 4.0, "10 um between 3 and 4 m at 3 s (under 5%)", "< 5%", 0.05, 0},
      {10, 4.5, 5.0, "10 um between 4.5 and 5 m at 3 s (0.55%; pass within a factor 3)",
       "0.55%", 0.0055, 1},
      {100, 0.0, 0.5, "100 um concentrated within 0.5 m at 3 s (pass: at least 75%)",
       "concentrated", 0.75, 2},
      {1000, 0.0, 0.25, "1000 um within 0.25 m at 3 s (pass: at least 90%)", "within 0.25 m",
       0.90, 2},
  };
  for (const Band& b : heights) {
    const int k = j.cls(b.um);
    const DustHistogram* h = k >= 0 ? j.histogram(j.dust().height_histograms, k, 3.0) : nullptr;
    if (!h) {
      add_na(rows, b.what, b.paper);
      continue;
    }
    const double f = Judge::band(*h, b.lo, b.hi);
    const bool ok = b.rule == 0   ? f < b.target
                    : b.rule == 1 ? f > b.target / 3.0 && f < 3.0 * b.target
                                  : f >= b.target;
    rows.push_back({b.what, b.paper, percent(f), verdict(ok)});
  }
}

// Speeds at 3 s (Fig. 19): the paper's "average velocities reached", so each row is judged on
// the time-averaged speed (flight_m / flight_s of each grain mobilised at 3 s,
// dust_mean_speed_histogram.csv) and shows the instantaneous |V| (dust_speed_histogram.csv)
// beside it. "About" is read as within 10 percentage points.
void speed_band_rows(const Judge& j, Rows& rows) {
  const Band speeds[] = {
      {10, 10.0, 14.0,
       "10 um between 10 and 14 m/s at 3 s, time-averaged speed (about 23%; pass within 10 "
       "points)",
       "23%", 0.23, 3},
      {100, 10.0, 14.0,
       "100 um between 10 and 14 m/s at 3 s, time-averaged speed (about 35%; pass within 10 "
       "points)",
       "35%", 0.35, 3},
  };
  for (const Band& b : speeds) {
    const int k = j.cls(b.um);
    const DustHistogram* now = k >= 0 ? j.histogram(j.dust().speed_histograms, k, 3.0) : nullptr;
    const DustHistogram* avg =
        k >= 0 ? j.histogram(j.dust().mean_speed_histograms, k, 3.0) : nullptr;
    if (!now && !avg) {
      add_na(rows, b.what, b.paper);
      continue;
    }
    const std::string instantaneous =
        "instantaneous " + (now ? percent(Judge::band(*now, b.lo, b.hi)) : std::string("n/a"));
    if (!avg) {
      rows.push_back({b.what, b.paper, "no time-averaged speeds (" + instantaneous + ")", "n/a"});
      continue;
    }
    const double f = Judge::band(*avg, b.lo, b.hi);
    rows.push_back({b.what, b.paper, percent(f) + " time-averaged (" + instantaneous + ")",
                    verdict(std::abs(f - b.target) <= 0.10)});
  }
}

// The most populated 2 m/s bin of a histogram, as "lo-hi m/s (share)"; its index in `mode`.
std::string modal_bin(const DustHistogram& h, std::size_t& mode) {
  mode = std::size_t(std::max_element(h.fraction.begin(), h.fraction.end()) -
                     h.fraction.begin());
  std::ostringstream o;
  o << mode * 2 << "-" << mode * 2 + 2 << " m/s (" << percent(h.fraction[mode]) << ")";
  return o.str();
}

// 1000 um mostly at 2-4 m/s (Fig. 19), on the time-averaged speed.
void heavy_speed_row(const Judge& j, Rows& rows) {
  const int k = j.cls(1000);
  const DustHistogram* now = k >= 0 ? j.histogram(j.dust().speed_histograms, k, 3.0) : nullptr;
  const DustHistogram* avg =
      k >= 0 ? j.histogram(j.dust().mean_speed_histograms, k, 3.0) : nullptr;
  const char* what = "1000 um mostly between 2 and 4 m/s at 3 s, time-averaged speed (the most "
                     "populated 2 m/s bin)";
  const bool have_now = now && !now->fraction.empty();
  const bool have_avg = avg && !avg->fraction.empty();
  std::size_t mode_now = 0, mode_avg = 0;
  const std::string instantaneous =
      "instantaneous " + (have_now ? modal_bin(*now, mode_now) : std::string("n/a"));
  if (!have_now && !have_avg) return add_na(rows, what, "2-4 m/s");
  if (!have_avg)
    return rows.push_back(
        {what, "2-4 m/s", "no time-averaged speeds (" + instantaneous + ")", "n/a"});
  const std::string averaged = modal_bin(*avg, mode_avg);
  rows.push_back({what, "2-4 m/s", averaged + " time-averaged (" + instantaneous + ")",
                  verdict(mode_avg == 1)});
}

}  // namespace

std::vector<SpecStatement> direct_entrainment_statements(const Case& c, const DustResult& d) {
  const Judge j(c, d);
  Rows rows;
  one_micron_row(j, rows);
  ten_micron_row(j, rows);
  largest_fraction_rows(j, rows);
  first_mobilised_row(j, rows);
  height_order_row(j, rows);
  height_band_rows(j, rows);
  speed_band_rows(j, rows);
  heavy_speed_row(j, rows);
  return rows;
}

std::string spec_table_markdown(const Case& c, const std::vector<SpecStatement>& rows) {
  std::ostringstream md;
  md << "# SPEC 8.2 direct-entrainment statements: " << c.source << "\n\n"
     << "| statement | paper | dustwake | verdict |\n|---|---|---|---|\n";
  for (const SpecStatement& r : rows)
    md << "| " << r.statement << " | " << r.paper << " | " << r.ours << " | " << r.verdict
       << " |\n";
  return md.str();
}

}  // namespace dustwake::cli

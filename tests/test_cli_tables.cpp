// Tests of the command line's own layer (src/cli/): the progress reporter and the SPEC 8.2
// table (spec_8_2.md) that `dustwake run` writes beside a run's outputs.
#include <doctest/doctest.h>

#include <chrono>
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/progress.hpp"
#include "cli/spec_table.hpp"

using namespace dustwake::cli;

namespace {

std::size_t count_of(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------- progress

namespace {

/// A hand-driven clock for Progress, so the tests need not sleep.
struct FakeClock {
  Progress::Clock::time_point t{};
  void advance(double s) {
    t += std::chrono::duration_cast<Progress::Clock::duration>(std::chrono::duration<double>(s));
  }
  Progress::Now fn() {
    return [this] { return t; };
  }
};

}  // namespace

TEST_CASE("Progress: plain mode prints sparse lines with percentage and ETA") {
  std::ostringstream os;
  FakeClock clock;
  Progress p(os, false, 3.0, clock.fn());
  // 300 small steps, 0.05 s of wall time each (15 s in all): the 10 % rule dominates.
  for (int i = 1; i <= 300; ++i) {
    clock.advance(0.05);
    p.update(0.01 * i);
  }
  p.finish();
  const auto lines = lines_of(os.str());
  CHECK(os.str().find('\r') == std::string::npos);
  REQUIRE(lines.size() >= 10);
  CHECK(lines.size() <= 12);
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    CHECK(lines[i].rfind("progress ", 0) == 0);
    CHECK(lines[i].find('%') != std::string::npos);
    CHECK(lines[i].find("ETA") != std::string::npos);
  }
  CHECK(lines.front().find("progress 10% t=0.30/3.00 s") == 0);
  CHECK(lines.back().find("100%") != std::string::npos);
}

TEST_CASE("Progress: plain mode ETA and the 10 s rule") {
  std::ostringstream os;
  FakeClock clock;
  Progress p(os, false, 3.0, clock.fn());
  clock.advance(1.0);
  p.update(0.03);  // 1 %, 1 s: nothing yet
  CHECK(os.str().empty());
  clock.advance(11.0);
  p.update(1.2, "dust 0.4 kg");  // 10 s passed
  CHECK(os.str() == "progress 40% t=1.20/3.00 s elapsed 12 s ETA 18 s dust 0.4 kg\n");
  clock.advance(1.0);
  p.update(1.5);  // 50 %: 10 % since the last line, so printed
  CHECK(lines_of(os.str()).size() == 2);
  clock.advance(1.0);
  p.update(1.6);  // 3 % and 1 s since the last line: quiet
  CHECK(lines_of(os.str()).size() == 2);
  clock.advance(10.0);
  p.update(1.61);  // 10 s since the last line: printed despite little progress
  CHECK(lines_of(os.str()).size() == 3);
}

TEST_CASE("Progress: terminal mode redraws one line with carriage returns") {
  std::ostringstream os;
  FakeClock clock;
  {
    Progress p(os, true, 3.0, clock.fn());
    clock.advance(24.0);
    p.update(1.26);
    const std::string first = os.str();
    CHECK(first.rfind('\r', 0) == 0);
    CHECK(first.find("] 42%  t=1.26/3.00 s  ETA 0:33") != std::string::npos);
    CHECK(first.find('[') != std::string::npos);
    CHECK(first.find('\n') == std::string::npos);
    for (int i = 0; i < 50; ++i) {
      clock.advance(0.5);
      p.update(1.3 + 0.02 * i);
    }
    p.finish();
    p.finish();  // idempotent
  }
  const std::string out = os.str();
  CHECK(count_of(out, "\r") > 5);
  CHECK(count_of(out, "\n") == 1);
  CHECK(out.back() == '\n');
  CHECK(out.find("100%") != std::string::npos);
}

TEST_CASE("Progress: an unfinished terminal line is ended on destruction") {
  std::ostringstream os;
  {
    Progress p(os, true, 1.0);
    p.update(0.5);
  }
  CHECK(os.str().back() == '\n');
  CHECK_THROWS_AS(Progress(os, false, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(Progress(os, false, std::nan("")), std::invalid_argument);
}

namespace {

/// A dust result of classes `diameters_um` whose history (every 0.5 s up to end_s) holds, per
/// class, the constant mobilised fraction `fraction[k]` and mean height `height[k]`: the
/// statements' numbers are then known without a simulation.
dustwake::DustResult synthetic_dust(const std::vector<double>& diameters_um,
                                    const std::vector<double>& fraction,
                                    const std::vector<double>& height, double end_s) {
  dustwake::DustResult d;
  d.history.columns = {"t_s"};
  for (std::size_t k = 0; k < diameters_um.size(); ++k) {
    dustwake::DustClassResult c;
    c.size_class.diameter_m = diameters_um[k] * 1e-6;
    d.classes.push_back(c);
    for (const char* col : {"_mobilised_fraction", "_ever_mobilised_fraction", "_mean_height_m"})
      d.history.columns.push_back("class" + std::to_string(k) + col);
  }
  for (double t = 0.5; t <= end_s + 1e-9; t += 0.5) {
    std::vector<double> row{t};
    for (std::size_t k = 0; k < diameters_um.size(); ++k)
      row.insert(row.end(), {fraction[k], fraction[k], height[k]});
    d.history.rows.push_back(row);
  }
  return d;
}

const SpecStatement& row_starting(const std::vector<SpecStatement>& rows, const std::string& s) {
  for (const SpecStatement& r : rows)
    if (r.statement.rfind(s, 0) == 0) return r;
  FAIL("no statement starts with " << s);
  return rows.front();
}

}  // namespace

TEST_CASE("spec table: a run shorter than a statement's time says so, n/a, never nan or miss") {
  dustwake::Case c;
  c.source = "synthetic";
  c.rotors.emplace_back();  // the Bo105's R = 4.912 m
  // 1, 10, 50, 100 um; the run ends at 2 s: the 2 s rows are judged, the 3 s ones cannot be.
  dustwake::DustResult d =
      synthetic_dust({1, 10, 50, 100}, {0.0, 0.2, 0.4, 0.5}, {0.0, 3.5, 1.2, 0.4}, 2.0);
  d.classes[1].final.closest_lift_off_m = 0.3 * 4.912;
  const auto rows = direct_entrainment_statements(c, d);
  const std::string md = spec_table_markdown(c, rows);
  CHECK(md.find("nan") == std::string::npos);
  CHECK(md.find("| miss |") == std::string::npos);
  for (const char* s : {"1 um:", "10 um: lifted", "Larger particles stay lower",
                        "100 um: the largest mobilised fraction (moving now) at 3 s",
                        "100 um: the largest mobilised fraction (lifted at least once) at 3 s"}) {
    const SpecStatement& r = row_starting(rows, s);
    CHECK_MESSAGE(r.ours == "run shorter than 3 s", s);
    CHECK_MESSAGE(r.verdict == "n/a", s);
  }
  // At 2 s, reached: 100 um (50%) beats 50 um (40%).
  const SpecStatement& at2 =
      row_starting(rows, "100 um: the largest mobilised fraction (moving now) at 2 s");
  CHECK(at2.ours == "100 um (50.00%)");
  CHECK(at2.verdict == "pass");
}

TEST_CASE("spec table: one diameter cannot show larger particles staying lower: n/a") {
  dustwake::Case c;
  c.source = "synthetic";
  c.rotors.emplace_back();
  // 100 um alone, as in the default case: its one height "falls" trivially.
  const dustwake::DustResult d = synthetic_dust({100}, {0.5}, {0.4}, 3.0);
  const auto rows = direct_entrainment_statements(c, d);
  CHECK(row_starting(rows, "Larger particles stay lower").verdict == "n/a");
  // Two diameters can: 0.4 m at 100 um over 0.05 m at 500 um falls.
  const auto two = direct_entrainment_statements(c, synthetic_dust({100, 500}, {0.5, 0.1}, {0.4, 0.05}, 3.0));
  CHECK(row_starting(two, "Larger particles stay lower").verdict == "pass");
}

TEST_CASE("spec table: the same statements judged once the run reaches 3 s") {
  dustwake::Case c;
  c.source = "synthetic";
  c.rotors.emplace_back();
  dustwake::DustResult d =
      synthetic_dust({1, 10, 50, 100}, {0.0, 0.2, 0.4, 0.5}, {0.0, 3.5, 1.2, 0.4}, 3.0);
  d.classes[1].final.closest_lift_off_m = 0.3 * 4.912;  // r/R = 0.3, outside 0.25
  auto rows = direct_entrainment_statements(c, d);
  CHECK(row_starting(rows, "1 um:").ours == "0.00%, 0.00%");
  CHECK(row_starting(rows, "1 um:").verdict == "pass");
  CHECK(row_starting(rows, "10 um: lifted").ours ==
        "20.00% mobilised; closest lift-off at r/R = 0.3");
  CHECK(row_starting(rows, "10 um: lifted").verdict == "pass");
  CHECK(row_starting(rows, "Larger particles stay lower").ours ==
        "10 um: 3.5 m, 50 um: 1.2 m, 100 um: 0.4 m");
  CHECK(row_starting(rows, "Larger particles stay lower").verdict == "pass");
  // 50 um below 100 um: heights no longer fall with diameter; 10 um lifted under the hub.
  d = synthetic_dust({1, 10, 50, 100}, {0.0, 0.2, 0.4, 0.5}, {0.0, 3.5, 0.3, 0.4}, 3.0);
  d.classes[1].final.closest_lift_off_m = 0.1 * 4.912;
  rows = direct_entrainment_statements(c, d);
  CHECK(row_starting(rows, "Larger particles stay lower").verdict == "miss");
  CHECK(row_starting(rows, "10 um: lifted").verdict == "miss");
  // Without a rotor there is no hub to be under: n/a, as the report's judge has it.
  c.rotors.clear();
  rows = direct_entrainment_statements(c, d);
  CHECK(row_starting(rows, "10 um: lifted").verdict == "n/a");
}

namespace {

// A 2 m/s speed histogram of class k at t with these fractions per bin.
dustwake::DustHistogram speed_histogram(int k, double t, std::vector<double> fraction) {
  dustwake::DustHistogram h;
  h.time_s = t;
  h.size_class = k;
  h.bin_width = 2.0;
  h.weight = fraction;
  h.fraction = std::move(fraction);
  return h;
}

}  // namespace

TEST_CASE("spec table: the speed statements are judged on the time-averaged speed") {
  dustwake::Case c;
  c.source = "synthetic";
  c.rotors.emplace_back();
  // 10, 100 and 1000 um at 3 s. Instantaneous: 10 um has 50% in [10, 14), 100 um 0%, 1000 um
  // its mode at 0-2 m/s; time-averaged: 25%, 30% and 2-4 m/s, all the paper's.
  dustwake::DustResult d = synthetic_dust({10, 100, 1000}, {0.2, 0.5, 0.1}, {3.0, 0.4, 0.1}, 3.0);
  d.speed_histograms = {speed_histogram(0, 3.0, {0.5, 0.0, 0.0, 0.0, 0.0, 0.3, 0.2}),
                        speed_histogram(1, 3.0, {1.0}),
                        speed_histogram(2, 3.0, {0.6, 0.4})};
  d.mean_speed_histograms = {speed_histogram(0, 3.0, {0.75, 0.0, 0.0, 0.0, 0.0, 0.25}),
                             speed_histogram(1, 3.0, {0.5, 0.2, 0.0, 0.0, 0.0, 0.1, 0.2}),
                             speed_histogram(2, 3.0, {0.3, 0.7})};
  auto rows = direct_entrainment_statements(c, d);
  const SpecStatement& ten = row_starting(rows, "10 um between 10 and 14 m/s");
  CHECK(ten.statement.find("time-averaged speed") != std::string::npos);
  CHECK(ten.ours == "25.00% time-averaged (instantaneous 50.00%)");
  CHECK(ten.verdict == "pass");
  const SpecStatement& hundred = row_starting(rows, "100 um between 10 and 14 m/s");
  CHECK(hundred.statement.find("time-averaged speed") != std::string::npos);
  CHECK(hundred.ours == "30.00% time-averaged (instantaneous 0.00%)");
  CHECK(hundred.verdict == "pass");
  const SpecStatement& big = row_starting(rows, "1000 um mostly between 2 and 4 m/s");
  CHECK(big.statement.find("time-averaged speed") != std::string::npos);
  CHECK(big.ours == "2-4 m/s (70.00%) time-averaged (instantaneous 0-2 m/s (60.00%))");
  CHECK(big.verdict == "pass");
  // Swapped, the instantaneous shares would pass and the time-averaged ones miss: the verdict
  // follows the time-averaged measure.
  std::swap(d.speed_histograms, d.mean_speed_histograms);
  rows = direct_entrainment_statements(c, d);
  CHECK(row_starting(rows, "10 um between 10 and 14 m/s").verdict == "miss");
  CHECK(row_starting(rows, "1000 um mostly between 2 and 4 m/s").verdict == "miss");
  // A result without time-averaged histograms cannot judge them: n/a, the instantaneous shown.
  d.mean_speed_histograms.clear();
  rows = direct_entrainment_statements(c, d);
  CHECK(row_starting(rows, "10 um between 10 and 14 m/s").ours ==
        "no time-averaged speeds (instantaneous 25.00%)");
  CHECK(row_starting(rows, "10 um between 10 and 14 m/s").verdict == "n/a");
  CHECK(row_starting(rows, "1000 um mostly between 2 and 4 m/s").ours ==
        "no time-averaged speeds (instantaneous 2-4 m/s (70.00%))");
  CHECK(row_starting(rows, "1000 um mostly between 2 and 4 m/s").verdict == "n/a");
}

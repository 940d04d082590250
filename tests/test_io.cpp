// Tests of the output layer (src/io/): JSON, CSV, VTP, atomic file writes, progress, the
// SPEC 8.2 table (spec_8_2.md).
#include <doctest/doctest.h>

#include "scratch_dir.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/progress.hpp"
#include "io/run_writer.hpp"
#include "io/spec_table.hpp"
#include "io/vtp_writer.hpp"

namespace fs = std::filesystem;
using namespace dustwake::io;

namespace {

using dustwake::testing::read_all;
using dustwake::testing::ScratchDir;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

bool has_temp_file(const fs::path& dir) {
  for (const auto& name : entries(dir)) {
    if (name.find(".tmp.") != std::string::npos) return true;
  }
  return false;
}

/// The whitespace-separated integers of the DataArray named `name` inside element `block`
/// (e.g. "Lines") of a .vtp document.
std::vector<long long> vtp_ints(const std::string& doc, const std::string& block,
                                const std::string& name) {
  const auto b = doc.find("<" + block + ">");
  REQUIRE(b != std::string::npos);
  const auto e = doc.find("</" + block + ">", b);
  REQUIRE(e != std::string::npos);
  const auto a = doc.find("Name=\"" + name + "\"", b);
  REQUIRE(a < e);
  const auto start = doc.find('>', a) + 1;
  const auto stop = doc.find("</DataArray>", start);
  std::istringstream in(doc.substr(start, stop - start));
  std::vector<long long> v;
  long long x = 0;
  while (in >> x) v.push_back(x);
  return v;
}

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

// ---------------------------------------------------------------------------------- JSON
// summary.json's text (summary_text): what its readers rely on.

TEST_CASE("summary_text: non-finite numbers are null, integers stay integers") {
  const nlohmann::ordered_json s = {{"nan", std::nan("")},
                                    {"inf", std::numeric_limits<double>::infinity()},
                                    {"minus_inf", -std::numeric_limits<double>::infinity()},
                                    {"steps", 3L},
                                    {"seed", std::numeric_limits<std::uint64_t>::max()},
                                    {"low", std::numeric_limits<std::int64_t>::min()},
                                    {"thrust_N", 3.0}};
  CHECK(summary_text(s) ==
        "{\n"
        "  \"nan\": null,\n"
        "  \"inf\": null,\n"
        "  \"minus_inf\": null,\n"
        "  \"steps\": 3,\n"
        "  \"seed\": 18446744073709551615,\n"
        "  \"low\": -9223372036854775808,\n"
        "  \"thrust_N\": 3.0\n"  // stays a float for readers that tell the two apart
        "}\n");
}

TEST_CASE("summary_text: keys in the order written, nested objects and arrays") {
  nlohmann::ordered_json s;
  s["version"] = "0.1.0";
  s["rotors"] = nlohmann::ordered_json::array();
  s["rotors"].push_back({{"name", "bo105"}, {"CT", 0.25}});
  s["case"] = "case.toml";
  s["version"] = "changed";  // replaced in place
  s["times_s"] = std::vector<double>{0.0, 0.5};
  s["empty"] = nlohmann::ordered_json::object();
  CHECK(summary_text(s) ==
        "{\n"
        "  \"version\": \"changed\",\n"
        "  \"rotors\": [\n"
        "    {\n"
        "      \"name\": \"bo105\",\n"
        "      \"CT\": 0.25\n"
        "    }\n"
        "  ],\n"
        "  \"case\": \"case.toml\",\n"
        "  \"times_s\": [\n"
        "    0.0,\n"
        "    0.5\n"
        "  ],\n"
        "  \"empty\": {}\n"
        "}\n");
}

TEST_CASE("summary_text: doubles read back exactly") {
  for (double v : {0.1 + 0.2, 1.0 / 3.0, -2.718281828459045, 6.02214076e23, 1e-7, 5e-324,
                   1.7976931348623157e308}) {
    const std::string t = summary_text(nlohmann::ordered_json(v));
    CHECK_MESSAGE(std::strtod(t.c_str(), nullptr) == v, t);
  }
}

TEST_CASE("summary_text: strings escaped, bytes that are not UTF-8 become U+FFFD") {
  const nlohmann::ordered_json s = {
      {"case", std::string("say \"hi\"\n\x01 a\xff" "b \xc2\xb0" "C")}};
  CHECK(summary_text(s) ==
        "{\n  \"case\": \"say \\\"hi\\\"\\n\\u0001 a\xef\xbf\xbd" "b \xc2\xb0" "C\"\n}\n");
}

// ----------------------------------------------------------------------------------- CSV

TEST_CASE("CsvTable: header and rows") {
  CsvTable t({"t_s", "thrust_N", "mass_kg"});
  t.add_row({0.0, 21400.123456789, 1e-12});
  t.add_row({0.5, -3.25, 100.0});
  CHECK(t.rows() == 2);
  CHECK(t.str() ==
        "t_s,thrust_N,mass_kg\n"
        "0,21400.1235,1e-12\n"
        "0.5,-3.25,100\n");
  // Same digits as %.9g.
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", 1.0 / 3.0);
  CsvTable one({"x"});
  one.add_row({1.0 / 3.0});
  CHECK(one.str() == "x\n" + std::string(buf) + "\n");
}

TEST_CASE("CsvTable: wrong row length throws naming both counts") {
  CsvTable t({"a", "b"});
  CHECK_THROWS_AS(t.add_row({1.0, 2.0, 3.0}), std::invalid_argument);
  try {
    t.add_row({1.0});
    FAIL("expected std::invalid_argument");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    CHECK(msg.find("expected 2") != std::string::npos);
    CHECK(msg.find("got 1") != std::string::npos);
  }
  CHECK(t.rows() == 0);
  CHECK(t.str() == "a,b\n");
  CHECK_THROWS_AS(CsvTable({}), std::invalid_argument);
}

TEST_CASE("CsvTable: special column names are quoted, non-finite values spelled out") {
  CsvTable t({"plain", "with,comma", "say \"x\""});
  t.add_row({std::nan(""), std::numeric_limits<double>::infinity(),
             -std::numeric_limits<double>::infinity()});
  CHECK(t.str() == "plain,\"with,comma\",\"say \"\"x\"\"\"\nnan,inf,-inf\n");
}

// ----------------------------------------------------------------------------------- VTP

TEST_CASE("to_vtp: two polylines") {
  PolyData pd;
  pd.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0.5}, {1, 1, 0.5}};
  pd.lines = {{0, 1, 2}, {3, 4}};
  pd.point_data.push_back({"age_s", {0.0, 0.1, 0.2, 0.0, 0.1}});
  pd.cell_data.push_back({"gamma_m2ps", {45.0, -45.0}});
  const std::string doc = to_vtp(pd);

  CHECK(doc.rfind("<?xml version=\"1.0\"?>", 0) == 0);
  CHECK(doc.find("<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">") !=
        std::string::npos);
  CHECK(doc.find("NumberOfPoints=\"5\"") != std::string::npos);
  CHECK(doc.find("NumberOfLines=\"2\"") != std::string::npos);
  CHECK(doc.find("NumberOfVerts=\"0\"") != std::string::npos);
  CHECK(doc.find("<Verts>") == std::string::npos);
  CHECK(vtp_ints(doc, "Lines", "connectivity") == std::vector<long long>{0, 1, 2, 3, 4});
  CHECK(vtp_ints(doc, "Lines", "offsets") == std::vector<long long>{3, 5});
  CHECK(doc.find("Name=\"age_s\"") != std::string::npos);
  CHECK(doc.find("Name=\"gamma_m2ps\"") != std::string::npos);
  CHECK(doc.find("<PointData Scalars=\"age_s\">") != std::string::npos);
  CHECK(doc.find("0.5") != std::string::npos);
  CHECK(count_of(doc, "<DataArray") == count_of(doc, "</DataArray>"));
  CHECK(doc.substr(doc.size() - 11) == "</VTKFile>\n");
}

TEST_CASE("to_vtp: vertex-only point cloud") {
  PolyData pd;
  pd.points = {{0.25, 0, 0}, {1, 2, 3}, {-1, 0, 0.125}};
  pd.verts = {{0}, {1}, {2}};
  pd.point_data.push_back({"diameter_m", {1e-4, 2e-4, 3e-4}});
  pd.cell_data.push_back({"cluster", {0, 1, 2}});
  const std::string doc = to_vtp(pd);
  CHECK(doc.find("NumberOfPoints=\"3\"") != std::string::npos);
  CHECK(doc.find("NumberOfVerts=\"3\"") != std::string::npos);
  CHECK(doc.find("NumberOfLines=\"0\"") != std::string::npos);
  CHECK(doc.find("<Lines>") == std::string::npos);
  CHECK(vtp_ints(doc, "Verts", "connectivity") == std::vector<long long>{0, 1, 2});
  CHECK(vtp_ints(doc, "Verts", "offsets") == std::vector<long long>{1, 2, 3});
}

TEST_CASE("to_vtp: validation") {
  PolyData pd;
  pd.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  pd.lines = {{0, 1, 2}};
  CHECK_NOTHROW(to_vtp(pd));

  SUBCASE("point-data array of the wrong size") {
    pd.point_data.push_back({"strength", {1.0, 2.0}});
    try {
      (void)to_vtp(pd);
      FAIL("expected std::invalid_argument");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find("strength") != std::string::npos);
    }
  }
  SUBCASE("cell-data array of the wrong size") {
    pd.cell_data.push_back({"gamma", {1.0, 2.0}});
    CHECK_THROWS_WITH_AS(to_vtp(pd), doctest::Contains("gamma"), std::invalid_argument);
  }
  SUBCASE("index out of range") {
    pd.lines.push_back({2, 3});
    CHECK_THROWS_AS(to_vtp(pd), std::invalid_argument);
  }
  SUBCASE("line with one point") {
    pd.lines.push_back({1});
    CHECK_THROWS_AS(to_vtp(pd), std::invalid_argument);
  }
  SUBCASE("non-finite coordinate") {
    pd.points[1][2] = std::nan("");
    CHECK_THROWS_AS(to_vtp(pd), std::invalid_argument);
  }
  SUBCASE("duplicate array name") {
    pd.point_data.push_back({"a", {1, 2, 3}});
    pd.point_data.push_back({"a", {1, 2, 3}});
    CHECK_THROWS_WITH_AS(to_vtp(pd), doctest::Contains("'a'"), std::invalid_argument);
  }
}

// ------------------------------------------------------------------------------ atomic

TEST_CASE("write_file_atomically: content, no temp file left, overwrite") {
  ScratchDir dir;
  const fs::path target = dir.path / "summary.json";
  write_file_atomically(target, "{\"a\": 1}\n");
  CHECK(read_all(target) == "{\"a\": 1}\n");
  CHECK(entries(dir.path) == std::vector<std::string>{"summary.json"});

  write_file_atomically(target, "second, shorter");
  CHECK(read_all(target) == "second, shorter");
  CHECK(entries(dir.path) == std::vector<std::string>{"summary.json"});

  const std::string binary("a\0b\r\n", 5);
  write_file_atomically(target, binary);
  CHECK(read_all(target) == binary);

  write_file_atomically(target, "");
  CHECK(fs::file_size(target) == 0);
}

TEST_CASE("write_file_atomically: creates parent directories") {
  ScratchDir dir;
  const fs::path target = dir.path / "out" / "vtp" / "wake_0001.vtp";
  write_file_atomically(target, "x");
  CHECK(read_all(target) == "x");
  CHECK_FALSE(has_temp_file(target.parent_path()));
}

TEST_CASE("write_file_atomically: failures throw, name the path, leave no temp file") {
  ScratchDir dir;

  SUBCASE("parent is a regular file") {
    write_file_atomically(dir.path / "plain", "x");
    const fs::path target = dir.path / "plain" / "summary.json";
    CHECK_THROWS_WITH_AS(write_file_atomically(target, "y"),
                         doctest::Contains(target.string().c_str()), std::runtime_error);
    CHECK(entries(dir.path) == std::vector<std::string>{"plain"});
  }

  SUBCASE("target is a non-empty directory (rename fails after the temp file was written)") {
    const fs::path target = dir.path / "summary.json";
    fs::create_directories(target / "inside");
    CHECK_THROWS_AS(write_file_atomically(target, "y"), std::runtime_error);
    CHECK_FALSE(has_temp_file(dir.path));
    CHECK(fs::is_directory(target / "inside"));
  }

  SUBCASE("directory without write permission") {
    const fs::path ro = dir.path / "readonly";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec, fs::perm_options::replace);
    // root (e.g. in a container) ignores permission bits; then this case cannot fail
    const bool enforced = !std::ofstream(ro / "probe").is_open();
    if (!enforced) {
      std::error_code ec;
      fs::remove(ro / "probe", ec);
      MESSAGE("permission bits not enforced for this user; read-only case skipped");
    } else {
      CHECK_THROWS_WITH_AS(write_file_atomically(ro / "summary.json", "y"),
                           doctest::Contains("summary.json"), std::runtime_error);
      fs::permissions(ro, fs::perms::owner_all, fs::perm_options::replace);
      CHECK(entries(ro).empty());
    }
    fs::permissions(ro, fs::perms::owner_all, fs::perm_options::replace);
  }
}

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

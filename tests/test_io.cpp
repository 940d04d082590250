// Tests of the output layer (src/io/): JSON, CSV, VTP, atomic file writes.
#include <doctest/doctest.h>

#include "scratch_dir.hpp"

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
#include "io/run_writer.hpp"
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

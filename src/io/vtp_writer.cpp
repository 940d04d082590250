// Implementation of to_vtp().
#include "io/vtp_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace dustwake::io {
namespace {

[[noreturn]] void invalid(const std::string& what) {
  throw std::invalid_argument("to_vtp: " + what);
}

std::string xml_attribute(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

void append_double(std::string& out, double v) {
  char buf[64];
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
#else
  const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
  out.append(buf, static_cast<std::size_t>(n));
#endif
}

void append_int(std::string& out, std::int64_t v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

void validate_arrays(const std::vector<DataArray>& arrays, std::size_t expected,
                     const char* kind, const char* per) {
  for (std::size_t a = 0; a < arrays.size(); ++a) {
    const DataArray& arr = arrays[a];
    if (arr.name.empty()) {
      invalid(std::string(kind) + " array #" + std::to_string(a) + " has no name");
    }
    // ParaView shows only one of two same-named arrays, silently.
    for (std::size_t b = 0; b < a; ++b) {
      if (arrays[b].name == arr.name) {
        invalid(std::string(kind) + " array name '" + arr.name + "' is used twice");
      }
    }
    if (arr.values.size() != expected) {
      invalid(std::string(kind) + " array '" + arr.name + "' has " +
              std::to_string(arr.values.size()) + " values, expected " +
              std::to_string(expected) + " (one per " + per + ")");
    }
    for (std::size_t i = 0; i < arr.values.size(); ++i) {
      if (!std::isfinite(arr.values[i])) {
        invalid(std::string(kind) + " array '" + arr.name + "' value " + std::to_string(i) +
                " is not finite");
      }
    }
  }
}

void validate_cells(const std::vector<std::vector<std::int64_t>>& cells, std::size_t n_points,
                    std::size_t min_size, const char* kind) {
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c].size() < min_size) {
      invalid(std::string(kind) + " " + std::to_string(c) + " has " +
              std::to_string(cells[c].size()) + " points, needs at least " +
              std::to_string(min_size));
    }
    for (const std::int64_t idx : cells[c]) {
      if (idx < 0 || static_cast<std::uint64_t>(idx) >= n_points) {
        invalid(std::string(kind) + " " + std::to_string(c) + " refers to point " +
                std::to_string(idx) + ", but there are " + std::to_string(n_points) + " points");
      }
    }
  }
}

constexpr std::size_t kValuesPerLine = 6;

void append_data_array(std::string& out, const DataArray& arr) {
  out += "        <DataArray type=\"Float64\" Name=\"" + xml_attribute(arr.name) +
         "\" NumberOfComponents=\"1\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < arr.values.size(); ++i) {
    out += (i % kValuesPerLine == 0) ? "          " : " ";
    append_double(out, arr.values[i]);
    if (i % kValuesPerLine == kValuesPerLine - 1 || i + 1 == arr.values.size()) out += '\n';
  }
  out += "        </DataArray>\n";
}

void append_attribute_block(std::string& out, const char* tag,
                            const std::vector<DataArray>& arrays) {
  if (arrays.empty()) return;
  // Marking the first array as the active scalars makes ParaView colour by it by default.
  out += std::string("      <") + tag + " Scalars=\"" + xml_attribute(arrays.front().name) +
         "\">\n";
  for (const auto& arr : arrays) append_data_array(out, arr);
  out += std::string("      </") + tag + ">\n";
}

void append_cells(std::string& out, const char* tag,
                  const std::vector<std::vector<std::int64_t>>& cells) {
  out += std::string("      <") + tag + ">\n";
  out += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& cell : cells) {
    out += "         ";
    for (const std::int64_t idx : cell) {
      out += ' ';
      append_int(out, idx);
    }
    out += '\n';
  }
  out += "        </DataArray>\n";
  out += "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  // offsets[i] is one past the last connectivity entry of cell i (VTK XML convention).
  std::int64_t offset = 0;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    offset += static_cast<std::int64_t>(cells[c].size());
    out += (c % kValuesPerLine == 0) ? "          " : " ";
    append_int(out, offset);
    if (c % kValuesPerLine == kValuesPerLine - 1 || c + 1 == cells.size()) out += '\n';
  }
  out += "        </DataArray>\n";
  out += std::string("      </") + tag + ">\n";
}

}  // namespace

std::string to_vtp(const PolyData& data) {
  const std::size_t n_points = data.points.size();
  const std::size_t n_cells = data.verts.size() + data.lines.size();

  for (std::size_t i = 0; i < n_points; ++i) {
    const auto& p = data.points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      invalid("point " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  validate_cells(data.verts, n_points, 1, "vertex cell");
  validate_cells(data.lines, n_points, 2, "line");
  validate_arrays(data.point_data, n_points, "point-data", "point");
  validate_arrays(data.cell_data, n_cells, "cell-data", "cell: verts then lines");

  std::string out;
  out.reserve(128 + n_points * 60);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <PolyData>\n";
  out += "    <Piece NumberOfPoints=\"" + std::to_string(n_points) + "\" NumberOfVerts=\"" +
         std::to_string(data.verts.size()) + "\" NumberOfLines=\"" +
         std::to_string(data.lines.size()) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";

  // Element order as VTK's own writer emits it: PointData, CellData, Points, then cells.
  append_attribute_block(out, "PointData", data.point_data);
  append_attribute_block(out, "CellData", data.cell_data);

  out += "      <Points>\n";
  out += "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\""
         " format=\"ascii\">\n";
  for (const auto& p : data.points) {
    out += "          ";
    append_double(out, p[0]);
    out += ' ';
    append_double(out, p[1]);
    out += ' ';
    append_double(out, p[2]);
    out += '\n';
  }
  out += "        </DataArray>\n";
  out += "      </Points>\n";

  if (!data.verts.empty()) append_cells(out, "Verts", data.verts);
  if (!data.lines.empty()) append_cells(out, "Lines", data.lines);

  out += "    </Piece>\n";
  out += "  </PolyData>\n";
  out += "</VTKFile>\n";
  return out;
}

}  // namespace dustwake::io

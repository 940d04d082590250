// VTK XML PolyData (.vtp) output for ParaView: wake filaments as polylines, dust clusters
// as vertex point clouds.
//
// ASCII format (version 0.1, byte_order LittleEndian) is chosen over binary because the
// files are small snapshots, must be diffable and inspectable, and need no base64/zlib
// code. Points and data arrays are Float64 written in shortest round-trip form.
//
//   PolyData pd;
//   pd.points = {{0,0,1}, {1,0,1}, {2,0,1}};
//   pd.lines = {{0, 1, 2}};
//   pd.point_data.push_back({"age_s", {0.0, 0.1, 0.2}});
//   pd.cell_data.push_back({"circulation_m2ps", {45.0}});
//   write_file_atomically("out/wake_0010.vtp", to_vtp(pd));
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dustwake::io {

/// One named scalar array (1 component, Float64 in the file).
struct DataArray {
  std::string name;
  std::vector<double> values;
};

struct PolyData {
  std::vector<std::array<double, 3>> points;
  /// Vertex cells (point clouds): each is a list of point indices (usually just one).
  std::vector<std::vector<std::int64_t>> verts;
  /// Polyline cells (filaments): each lists at least 2 point indices, in order along it.
  std::vector<std::vector<std::int64_t>> lines;
  /// One value per point.
  std::vector<DataArray> point_data;
  /// One value per cell. VTK numbers the cells of a PolyData verts first, then lines, so
  /// each array holds verts.size() + lines.size() values in that order (for a pure wake
  /// file that is simply one value per line).
  std::vector<DataArray> cell_data;
};

/// The .vtp document. Throws std::invalid_argument, naming the offending array or cell, if
/// a data array's size does not match, names are empty or repeated, a cell is empty (or a
/// line has fewer than 2 points), an index is outside [0, points.size()), or a coordinate
/// or value is not finite (VTK's ASCII reader cannot parse nan/inf and would reject the
/// whole file).
std::string to_vtp(const PolyData& data);

}  // namespace dustwake::io

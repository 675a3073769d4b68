#pragma once
#include "core/tet_mesh.hpp"

#include <Eigen/Core>
#include <filesystem>
#include <vector>

namespace beatfield::io {

// openCARP mesh from <base>.pts (points in um), <base>.elem ("Tt n0 n1 n2 n3 tag") and, when
// present, <base>.lon (fibre, or fibre and sheet, per element). Points are converted to mm with
// `mm_per_unit` (0.001 for openCARP's um). Fibres land in cell_data "fibre" and "sheet".
TetMesh read_opencarp(const std::filesystem::path& base, double mm_per_unit = 0.001);

// openCARP/CARP .igb time series: a 1024-byte text header (x:<nodes> y:1 z:1 t:<frames>
// type:float|double systeme:little_endian|big_endian org_t:<ms> inc_t:<ms> ...), then the
// values frame by frame. Throws FileError naming the file for a bad header or short data.
struct IgbSeries {
  std::vector<double> times_ms;
  Eigen::MatrixXd values; // nodes x frames
};
IgbSeries read_igb(const std::filesystem::path& file);
void write_igb(const std::filesystem::path& file, const IgbSeries& series);

} // namespace beatfield::io

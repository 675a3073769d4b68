#pragma once
#include "data/torso_shape.hpp"

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace beatfield::data {

struct NamedPoint {
  std::string name;
  Eigen::Vector3d position_mm;
};

// Electrodes RA, LA, LL, RL at Mason-Likar torso positions (infraclavicular fossae, left and
// right lower abdomen) and V1-V6 by the standard rules: V1/V2 fourth intercostal space at the
// right/left sternal border, V4 fifth space on the midclavicular line, V3 midway between V2 and
// V4, V5 and V6 at the level of V4 on the anterior and mid-axillary lines. All on the body
// surface of `torso`.
std::vector<NamedPoint> place_electrodes(const TorsoShape& torso);

// Named-point files: CSV with the header `name,x_mm,y_mm,z_mm`, one point per line.
void write_named_points(const std::filesystem::path& file, const std::vector<NamedPoint>& points);
// Throws FileError naming the line for a malformed row or a repeated name.
std::vector<NamedPoint> read_named_points(const std::filesystem::path& file);

} // namespace beatfield::data

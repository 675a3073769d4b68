#include "data/electrodes.hpp"

#include "core/error.hpp"

#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

namespace beatfield::data {

std::vector<NamedPoint> place_electrodes(const TorsoShape& torso) {
  const double sternal_border = torso.sternum_half_width_mm + 5;
  const double mcl = torso.midclavicular_x_mm();
  auto front = [&](double x, double z) {
    return Eigen::Vector3d(x, torso.anterior_surface_y(x, z), z);
  };
  auto horizontal = [&](const Eigen::Vector3d& p) { // project onto the surface from the axis
    return torso.surface_point(p.z(), p.x(), p.y());
  };
  const double z_v4 = torso.intercostal_space_z(5, mcl);
  const Eigen::Vector3d v2 = front(sternal_border, torso.intercostal_space_z(4, sternal_border));
  const Eigen::Vector3d v4 = front(mcl, z_v4);
  const double w = torso.half_width(z_v4), d = torso.half_depth(z_v4);
  const double clavicle_z = torso.sternal_notch_z_mm - 35;
  return {
      {"RA", front(-0.75 * torso.chest_half_width_mm, clavicle_z)},
      {"LA", front(0.75 * torso.chest_half_width_mm, clavicle_z)},
      {"LL", front(0.6 * torso.waist_half_width_mm, 50)},
      {"RL", front(-0.6 * torso.waist_half_width_mm, 50)},
      {"V1", front(-sternal_border, torso.intercostal_space_z(4, sternal_border))},
      {"V2", v2},
      {"V3", horizontal(0.5 * (v2 + v4))},
      {"V4", v4},
      // Anterior axillary line: the front of the axilla, about 60% of the way to the side;
      // mid-axillary line: the widest point of the section.
      {"V5", horizontal(Eigen::Vector3d(0.85 * w, -0.55 * d, z_v4))},
      {"V6", horizontal(Eigen::Vector3d(w, 0, z_v4))},
  };
}

void write_named_points(const std::filesystem::path& file, const std::vector<NamedPoint>& points) {
  std::ofstream out(file);
  if (!out) throw FileError(file, "cannot write");
  out << "name,x_mm,y_mm,z_mm\n" << std::setprecision(10);
  for (const auto& p : points)
    out << p.name << ',' << p.position_mm.x() << ',' << p.position_mm.y() << ','
        << p.position_mm.z() << '\n';
  if (!out) throw FileError(file, "write failed");
}

std::vector<NamedPoint> read_named_points(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw FileError(file, "cannot open named-point file");
  std::string line;
  if (!std::getline(in, line) || line.rfind("name,", 0) != 0)
    throw FileError(file, "line 1: expected the header name,x_mm,y_mm,z_mm");
  std::vector<NamedPoint> points;
  std::set<std::string> names;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream row(line);
    NamedPoint p;
    std::string field[4];
    for (auto& f : field) std::getline(row, f, ',');
    try {
      size_t used = 0;
      for (int k = 0; k < 3; ++k) {
        p.position_mm[k] = std::stod(field[k + 1], &used);
        if (used != field[k + 1].size() &&
            field[k + 1].find_first_not_of(" \r", used) != std::string::npos)
          throw std::invalid_argument("trailing characters");
      }
    } catch (const std::exception&) {
      throw FileError(file, "line " + std::to_string(number) + ": expected name,x,y,z in mm");
    }
    p.name = field[0];
    if (p.name.empty() || !names.insert(p.name).second)
      throw FileError(file, "line " + std::to_string(number) + ": empty or repeated name '" +
                                p.name + "'");
    points.push_back(p);
  }
  return points;
}

} // namespace beatfield::data

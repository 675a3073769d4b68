#include "data/torso_shape.hpp"

#include "data/model_labels.hpp"

#include <algorithm>
#include <cmath>

namespace beatfield::data {
namespace {

double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

constexpr double kRibSlope = 0.25; // mm of descent per mm from the midline, anterior chest

} // namespace

double TorsoShape::half_width(double z) const {
  return waist_half_width_mm +
         (chest_half_width_mm - waist_half_width_mm) * smoothstep(180, 380, z);
}

double TorsoShape::half_depth(double z) const {
  return waist_half_depth_mm +
         (chest_half_depth_mm - waist_half_depth_mm) * smoothstep(180, 380, z);
}

double TorsoShape::section_radius(const Eigen::Vector3d& p) const {
  const double u = std::abs(p.x()) / half_width(p.z());
  const double v = std::abs(p.y()) / half_depth(p.z());
  return std::pow(std::pow(u, exponent) + std::pow(v, exponent), 1.0 / exponent);
}

bool TorsoShape::inside(const Eigen::Vector3d& p) const {
  return p.z() > 0 && p.z() < height_mm && section_radius(p) < 1;
}

Eigen::AlignedBox3d TorsoShape::bounds() const {
  const double w = std::max(chest_half_width_mm, waist_half_width_mm) + 2;
  const double d = std::max(chest_half_depth_mm, waist_half_depth_mm) + 2;
  return {Eigen::Vector3d(-w, -d, -1), Eigen::Vector3d(w, d, height_mm + 1)};
}

Eigen::Vector3d TorsoShape::surface_point(double z, double dx, double dy) const {
  // The radius function is homogeneous of degree 1 in (x, y): scale the direction onto it.
  const Eigen::Vector3d d(dx, dy, 0);
  const double r = section_radius(Eigen::Vector3d(dx, dy, z));
  return Eigen::Vector3d(0, 0, z) + d / r;
}

double TorsoShape::anterior_surface_y(double x, double z) const {
  const double u = std::min(std::abs(x) / half_width(z), 1.0);
  return -half_depth(z) * std::pow(1 - std::pow(u, exponent), 1.0 / exponent);
}

double TorsoShape::intercostal_space_z(int space, double x_mm) const {
  // Costal cartilage k meets the sternum 25 mm below cartilage k - 1; the second is at the
  // sternal angle. Space k lies halfway between ribs k and k + 1.
  const double sternal_angle = sternal_notch_z_mm - 50;
  const double rib_z = sternal_angle - 25.0 * (space - 2);
  return rib_z - 12.5 - kRibSlope * std::abs(x_mm);
}

int TorsoShape::label(const Eigen::Vector3d& p) const {
  if (!inside(p)) return kOutside;
  const double front = anterior_surface_y(p.x(), p.z());
  if (std::abs(p.x()) < sternum_half_width_mm && p.y() < front + 4 + sternum_thickness_mm &&
      p.y() > front + 4 && p.z() < sternal_notch_z_mm &&
      p.z() > sternal_notch_z_mm - sternum_length_mm)
    return kSternum;
  const double spine_y = half_depth(p.z()) - spine_depth_mm;
  if (std::hypot(p.x(), p.y() - spine_y) < spine_radius_mm) return kSpine;
  if (left_lung.distance(p) < 0) return kLeftLung;
  if (right_lung.distance(p) < 0) return kRightLung;
  if (liver.distance(p) < 0) return kLiver;
  return kTorso;
}

} // namespace beatfield::data

#pragma once
#include "data/heart_shape.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace beatfield::data {

// Adult torso from the pelvis to the shoulders in patient coordinates (DICOM LPS, mm): x to the
// patient's left, y posterior, z superior; the midline is x = 0 and z = 0 the lower cut. Cross
// sections are superellipses whose half-width and half-depth vary with height.
struct TorsoShape {
  double height_mm = 580;
  double sternal_notch_z_mm = 560;  // suprasternal notch, top of the manubrium
  double chest_half_width_mm = 168; // lateral, at the axillae
  double chest_half_depth_mm = 112; // antero-posterior
  double waist_half_width_mm = 150;
  double waist_half_depth_mm = 118;
  double exponent = 2.4; // superellipse exponent (2: ellipse; larger: flatter front and sides)
  // Organs (ellipsoids in this frame, mm).
  Ellipsoid left_lung{{82, 12, 440}, {52, 72, 120}};
  Ellipsoid right_lung{{-82, 12, 445}, {58, 76, 125}};
  Ellipsoid liver{{-45, 5, 300}, {105, 80, 62}};
  double spine_radius_mm = 20, spine_depth_mm = 45; // vertebral bodies behind the heart
  double sternum_half_width_mm = 15, sternum_thickness_mm = 10, sternum_length_mm = 170;

  double half_width(double z) const;
  double half_depth(double z) const;
  // Superellipse radius function: < 1 inside the cross-section at height z.
  double section_radius(const Eigen::Vector3d& p) const;
  bool inside(const Eigen::Vector3d& p) const;
  Eigen::AlignedBox3d bounds() const; // a box holding the whole torso
  // Point of the body surface at height z in the horizontal direction (dx, dy) from the midline.
  Eigen::Vector3d surface_point(double z, double dx, double dy) const;
  double anterior_surface_y(double x, double z) const; // y of the front surface (y < 0)

  // Heights of the intercostal spaces from a 25 mm rib spacing below the sternal angle
  // (second costal cartilage, 50 mm under the notch); ribs slope down laterally by
  // `rib_slope` mm per mm of distance from the midline.
  double intercostal_space_z(int space, double x_mm) const;
  double midclavicular_x_mm() const { return 0.5 * chest_half_width_mm; }

  // Organ label (model_labels.hpp) of a point inside the torso, kOutside outside it.
  int label(const Eigen::Vector3d& p) const;
};

} // namespace beatfield::data

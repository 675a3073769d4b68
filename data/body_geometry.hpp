#pragma once
#include "data/heart_shape.hpp"
#include "data/torso_shape.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace beatfield::data {

// Orientation of the heart in the chest: the long axis (base to apex) points left, anterior and
// inferior. Azimuth: angle of its horizontal projection from the sagittal plane toward the left;
// elevation: angle below the transverse plane. Defaults are the typical adult values used when
// planning cardiac MRI views (about 45 deg and 30 deg); the apex sits at the fifth intercostal
// space on the midclavicular line, `apex_depth_mm` behind the chest surface.
struct HeartPlacement {
  double azimuth_deg = 45, elevation_deg = 30;
  double apex_depth_mm = 28;
  double apex_x_offset_mm = -8; // from the midclavicular line toward the midline
};

// Rigid map from the heart frame to the body frame (LPS, mm): x_body = R x_heart + t.
struct HeartPose {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  Eigen::Vector3d to_body(const Eigen::Vector3d& h) const { return rotation * h + translation; }
  Eigen::Vector3d to_heart(const Eigen::Vector3d& b) const {
    return rotation.transpose() * (b - translation);
  }
};
HeartPose place_heart(const HeartShape& heart, const TorsoShape& torso, const HeartPlacement& at);

// The whole heart-in-torso: heart, the pericardial layer around it (the gap that is remeshed
// when the heart moves), a shell of surrounding tissue whose inner surface is the fixed cavity
// wall, and the torso organs.
struct BodyGeometry {
  HeartShape heart;
  TorsoShape torso;
  HeartPose pose;
  double layer_mm = 3; // pericardial layer thickness
  double shell_mm = 8; // surrounding tissue thickness

  int label(const Eigen::Vector3d& body_point) const;
  // Heart and surrounding shell only (the mechanics domain, with blood pools): layer, torso and
  // organs are outside.
  int heart_label(const Eigen::Vector3d& body_point) const;
  // Estimated distance from the heart's outer surface (mm, negative inside the heart).
  double envelope_distance(const Eigen::Vector3d& body_point) const {
    return heart.envelope_distance(pose.to_heart(body_point));
  }
  Eigen::AlignedBox3d torso_bounds() const;
  Eigen::AlignedBox3d heart_bounds() const; // heart plus shell
};

} // namespace beatfield::data

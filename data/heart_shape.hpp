#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace beatfield::data {

// Ellipsoid with centre and semi-axes along the frame axes (mm).
struct Ellipsoid {
  Eigen::Vector3d centre, semi_axes;
  // Signed distance estimate (exact on the surface and at the centre, mm), negative inside.
  double distance(const Eigen::Vector3d& p) const;
  Ellipsoid grown(double t_mm) const { return {centre, semi_axes.array() + t_mm}; }
};

// Straight vessel stub: a tube with rounded, closed ends from `root` along `direction`, lumen and
// wall in mm.
struct VesselStub {
  std::string name;
  Eigen::Vector3d root, direction;
  double length_mm, lumen_radius_mm, wall_mm;
  int atrium = 0; // veins: the atrial blood label their lumen opens into; 0 for arteries
  Eigen::Vector3d end() const { return root + length_mm * direction; }
  double outer_distance(const Eigen::Vector3d& p) const; // rounded outer cylinder, < 0 inside
  double lumen_distance(const Eigen::Vector3d& p) const;
};

// Parametric four-chamber heart in its own frame (mm): z from apex to base, the ventricular base
// plane at z = 0, x from the LV toward the RV (septum normal), y = z cross x. End-diastatic size.
// LV: truncated prolate ellipsoidal shell; RV: ellipsoidal crescent outside the LV epicardium;
// valve plane: a passive slab 0 < z <= valve_mm over the footprint of all four chambers (closed
// valves, which separates atrial from ventricular tissue); atria: truncated ellipsoidal shells;
// vessel stubs; epicardial fat fills the grooves (smooth union of the chamber envelopes).
struct HeartShape {
  Ellipsoid lv_endo{{0, 0, -18}, {26, 26, 68}};
  double lv_wall_mm = 10;
  Ellipsoid rv_endo{{23, 0, -10}, {41, 44, 61}};
  double rv_wall_mm = 4;
  double valve_mm = 5;
  Ellipsoid la_endo{{-10, -10, 23}, {28, 26, 22}};
  Ellipsoid ra_endo{{42, -10, 25}, {24, 24, 26}};
  double atrial_wall_mm = 2.5;
  double groove_blend_mm = 6; // smooth-union radius that fills the grooves with fat
  std::vector<VesselStub> vessels = default_vessels();

  static std::vector<VesselStub> default_vessels();

  Ellipsoid lv_epi() const { return lv_endo.grown(lv_wall_mm); }
  Ellipsoid rv_epi() const { return rv_endo.grown(rv_wall_mm); }
  Ellipsoid la_epi() const { return la_endo.grown(atrial_wall_mm); }
  Ellipsoid ra_epi() const { return ra_endo.grown(atrial_wall_mm); }
  // Epicardial apex of the LV (the lowest point of the LV epicardium).
  Eigen::Vector3d apex() const;

  // Region label (data/model_labels.hpp) of a point in the heart frame; 0 outside the heart.
  int label(const Eigen::Vector3d& p) const;
  // Signed distance estimate to the outer surface of the heart (epicardium or fat), mm.
  double envelope_distance(const Eigen::Vector3d& p) const;
};

} // namespace beatfield::data

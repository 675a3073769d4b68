#include "data/heart_shape.hpp"

#include "data/model_labels.hpp"

#include <algorithm>
#include <cmath>

namespace beatfield::data {
namespace {

// Polynomial smooth minimum (Quilez): equals min(a, b) when |a - b| > k.
double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

// Inside the footprint of an ellipsoid cut by the plane z = z0 (the cross-section extruded).
bool in_footprint(const Ellipsoid& e, double z0, const Eigen::Vector3d& p) {
  Eigen::Vector3d q(p.x(), p.y(), z0);
  return e.distance(q) < 0;
}

} // namespace

double Ellipsoid::distance(const Eigen::Vector3d& p) const {
  // Distance bound of Quilez: k0 (k0 - 1) / k1 with k0 = |q / r|, k1 = |q / r^2|.
  const Eigen::Vector3d q = p - centre;
  const double k0 = (q.array() / semi_axes.array()).matrix().norm();
  const double k1 = (q.array() / semi_axes.array().square()).matrix().norm();
  if (k1 < 1e-12) return -semi_axes.minCoeff();
  return k0 * (k0 - 1) / k1;
}

namespace {
// Rounded cylinder from `root` along `d`: radius r, length l, edges rounded with radius rb (a
// rounded rectangle in the (radial, axial) half-plane), so the mesher meets no sharp rims.
double rounded_cylinder(const Eigen::Vector3d& p, const Eigen::Vector3d& root,
                        const Eigen::Vector3d& d, double start, double l, double r, double rb) {
  const Eigen::Vector3d q = p - root;
  const double along = q.dot(d);
  const double radial = (q - along * d).norm();
  const double qx = radial - r + rb, qy = std::abs(along - start - 0.5 * l) - 0.5 * l + rb;
  return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0) - rb;
}
} // namespace

double VesselStub::outer_distance(const Eigen::Vector3d& p) const {
  const double r = lumen_radius_mm + wall_mm;
  return rounded_cylinder(p, root, direction, 0, length_mm, r, 0.5 * r);
}

double VesselStub::lumen_distance(const Eigen::Vector3d& p) const {
  // The lumen stops one wall thickness before the end: the stub is closed.
  return rounded_cylinder(p, root, direction, -wall_mm, length_mm, lumen_radius_mm,
                          0.5 * lumen_radius_mm);
}

std::vector<VesselStub> HeartShape::default_vessels() {
  auto dir = [](double x, double y, double z) { return Eigen::Vector3d(x, y, z).normalized(); };
  // Arterial stubs start on the valve slab; veins start inside their atrium and leave it.
  return {
      {"aorta", {6, 20, 5}, dir(0, 0.5, 1), 32, 12, 2},
      {"pulmonary_trunk", {38, 26, 5}, dir(0, 0.7, 1), 30, 11, 1.5},
      {"superior_vena_cava", {42, -10, 25}, dir(0.1, 1, 0.35), 52, 10, 1.5, kRaBlood},
      {"inferior_vena_cava", {44, -10, 25}, dir(0.2, -1, -0.25), 50, 11, 1.5, kRaBlood},
      {"left_superior_pulmonary_vein", {-10, -10, 23}, dir(-0.8, 0.45, 0.6), 48, 6, 1, kLaBlood},
      {"left_inferior_pulmonary_vein", {-10, -10, 23}, dir(-0.8, -0.45, 0.6), 48, 6, 1, kLaBlood},
      {"right_superior_pulmonary_vein", {-10, -10, 23}, dir(-0.45, 0.3, 1), 46, 6, 1, kLaBlood},
      {"right_inferior_pulmonary_vein", {-10, -10, 23}, dir(-0.3, -0.7, 1), 46, 6, 1, kLaBlood},
  };
}

Eigen::Vector3d HeartShape::apex() const {
  const Ellipsoid e = lv_epi();
  return e.centre - Eigen::Vector3d(0, 0, e.semi_axes.z());
}

int HeartShape::label(const Eigen::Vector3d& p) const {
  const double z = p.z();
  if (z <= 0) { // ventricles
    const double lv_epi_d = lv_epi().distance(p);
    if (lv_endo.distance(p) < 0) return kLvBlood;
    if (lv_epi_d < 0) return kLvMyocardium;
    if (rv_endo.distance(p) < 0) return kRvBlood;
    if (rv_epi().distance(p) < 0) return kRvMyocardium;
  } else if (z <= valve_mm) {
    if (in_footprint(lv_epi(), 0, p) || in_footprint(rv_epi(), 0, p) ||
        in_footprint(la_epi(), valve_mm, p) || in_footprint(ra_epi(), valve_mm, p))
      return kValvePlane;
  } else { // atria and vessels
    const double la_d = la_endo.distance(p), ra_d = ra_endo.distance(p);
    const double la_epi_d = la_epi().distance(p), ra_epi_d = ra_epi().distance(p);
    if (la_d < 0) return kLaBlood;
    // The right atrial cavity keeps an interatrial septum of one wall thickness from the left.
    if (ra_d < 0 && la_d > atrial_wall_mm) return kRaBlood;
    for (const auto& v : vessels) // veins open into their atrium through its wall
      if (v.atrium != 0 && v.lumen_distance(p) < 0) {
        if (v.atrium == kLaBlood && la_epi_d < 0) return kLaBlood;
        if (v.atrium == kRaBlood && ra_epi_d < 0) return kRaBlood;
      }
    if (la_epi_d < 0) return kLaMyocardium;
    if (ra_epi_d < 0 || ra_d < 0) return kRaMyocardium;
    for (const auto& v : vessels)
      if (v.lumen_distance(p) < 0) return kVesselBlood;
    for (const auto& v : vessels)
      if (v.outer_distance(p) < 0) return kVesselWall;
  }
  return envelope_distance(p) < 0 ? kEpicardialFat : kOutside;
}

double HeartShape::envelope_distance(const Eigen::Vector3d& p) const {
  const double z = p.z();
  double d = std::max(lv_epi().distance(p), z);
  d = smooth_min(d, std::max(rv_epi().distance(p), z), groove_blend_mm);
  d = smooth_min(d, std::max(la_epi().distance(p), valve_mm - z), groove_blend_mm);
  d = smooth_min(d, std::max(ra_epi().distance(p), valve_mm - z), groove_blend_mm);
  // The valve slab: the ventricular and atrial footprints between z = 0 and z = valve_mm.
  double slab = std::max(
      {std::min({lv_epi().distance({p.x(), p.y(), 0}), rv_epi().distance({p.x(), p.y(), 0}),
                 la_epi().distance({p.x(), p.y(), valve_mm}),
                 ra_epi().distance({p.x(), p.y(), valve_mm})}),
       -z, z - valve_mm});
  d = smooth_min(d, slab, groove_blend_mm);
  for (const auto& v : vessels) d = smooth_min(d, v.outer_distance(p), 0.5 * groove_blend_mm);
  return d;
}

} // namespace beatfield::data

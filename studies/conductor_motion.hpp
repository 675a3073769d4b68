#pragma once
#include "core/tet_mesh.hpp"
#include "data/heart_model.hpp"
#include "mechanics/point_locator.hpp"
#include "studies/em_mapping.hpp"

#include <Eigen/Core>
#include <vector>

namespace beatfield {

// The conductor's heart moved with the solid: the myocardium by the displacement at the EP nodes
// through the P2 shape functions, fibre and sheet pushed forward with F there (the sheet is made
// orthogonal to the fibre where the conductivity tensors are built); the passive tissue the solid
// also solves (valve plane, the epicardial fat unless left out) by the P2 displacement where its
// conductor nodes lie in the solid. Input of MovingTorsoForward::move, the same for a dynamic frame
// and for a static variant's frame.
struct ConductorMotion {
  Eigen::Matrix3Xd displacement_mm; // 3 x conductor nodes (zero where not from_solid)
  std::vector<char> from_solid;     // per conductor node: displacement given by the solid
  FieldMap fibre_frame;             // "fibre", "sheet": 3 x conductor nodes
};

class ConductorMotionMap {
public:
  // solid: the reference P2 mesh of the solved tissue, the mechanics mesh of `mapping`. With
  // passive_from_solid false the valve plane and fat are left to the harmonic extension too.
  ConductorMotionMap(const data::HeartModel& model, const ElectromechanicalMapping& mapping,
                     const TetMesh& solid, bool passive_from_solid);
  // solid_displacement_mm: 3 x solid nodes.
  ConductorMotion motion(const Eigen::Matrix3Xd& solid_displacement_mm) const;
  int passive_nodes() const { return static_cast<int>(passive_nodes_.size()); }

private:
  const data::HeartModel& model_;
  const ElectromechanicalMapping& mapping_;
  const TetMesh& solid_;
  // Conductor nodes of valve-plane and fat cells off the myocardium, and where they lie in the
  // solid (the two meshes discretise the same regions).
  std::vector<int> passive_nodes_;
  std::vector<mechanics::PointLocation> passive_at_;
};

} // namespace beatfield

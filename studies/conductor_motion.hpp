#pragma once
#include "core/tet_mesh.hpp"
#include "data/heart_model.hpp"
#include "studies/em_mapping.hpp"

#include <Eigen/Core>

namespace beatfield {

// The conductor's myocardium moved with the solid: the displacement at the EP nodes through the
// P2 shape functions, fibre and sheet pushed forward with F there (the sheet is made orthogonal
// to the fibre where the conductivity tensors are built). Input of MovingTorsoForward::move, the
// same for a dynamic frame and for a static variant's frame.
struct ConductorMotion {
  Eigen::Matrix3Xd displacement_mm; // 3 x conductor nodes (zero off the myocardium)
  FieldMap fibre_frame;             // "fibre", "sheet": 3 x conductor nodes
};
ConductorMotion conductor_motion(const data::HeartModel& model,
                                 const ElectromechanicalMapping& mapping,
                                 const Eigen::Matrix3Xd& solid_displacement_mm);

} // namespace beatfield

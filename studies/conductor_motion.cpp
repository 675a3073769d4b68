#include "studies/conductor_motion.hpp"

namespace beatfield {

ConductorMotion conductor_motion(const data::HeartModel& model,
                                 const ElectromechanicalMapping& mapping,
                                 const Eigen::Matrix3Xd& solid_displacement_mm) {
  ConductorMotion m;
  m.displacement_mm = Eigen::Matrix3Xd::Zero(3, model.conductor.num_points());
  const Eigen::Matrix3Xd at_ep = mapping.displacement_at_ep(solid_displacement_mm);
  const std::vector<Eigen::Matrix3d> F = mapping.deformation_gradients(solid_displacement_mm);
  m.fibre_frame = {{"fibre", model.conductor.point_data.at("fibre")},
                   {"sheet", model.conductor.point_data.at("sheet")}};
  for (size_t i = 0; i < model.ep_to_conductor.size(); ++i) {
    const int c = model.ep_to_conductor[i];
    const auto e = static_cast<Eigen::Index>(i);
    m.displacement_mm.col(c) = at_ep.col(e);
    for (auto& [name, field] : m.fibre_frame)
      field.col(c) = (F[i] * model.ep.point_data.at(name).col(e)).normalized();
  }
  return m;
}

} // namespace beatfield

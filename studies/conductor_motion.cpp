#include "studies/conductor_motion.hpp"

#include "data/model_labels.hpp"

#include <set>

namespace beatfield {

namespace {
// A passive conductor node farther than this from the solid follows by harmonic extension.
constexpr double kPassiveSearch_mm = 3.0;
} // namespace

ConductorMotionMap::ConductorMotionMap(const data::HeartModel& model,
                                       const ElectromechanicalMapping& mapping,
                                       const TetMesh& solid, bool passive_from_solid)
    : model_(model), mapping_(mapping), solid_(solid) {
  if (!passive_from_solid) return;
  const TetMesh& c = model.conductor;
  std::vector<char> myocardium(c.num_points(), 0), passive(c.num_points(), 0);
  for (int i : model.ep_to_conductor) myocardium[i] = 1;
  // The passive tissue the solid holds (the fat may be left out of it).
  const std::set<int> solved(solid.labels.begin(), solid.labels.end());
  for (int e = 0; e < c.num_cells(); ++e)
    if ((c.labels[e] == data::kValvePlane || c.labels[e] == data::kEpicardialFat) &&
        solved.count(c.labels[e]))
      for (int k = 0; k < 4; ++k) passive[c.cells(k, e)] = 1;
  const mechanics::PointLocator locator(solid);
  for (int i = 0; i < c.num_points(); ++i) {
    if (!passive[i] || myocardium[i]) continue;
    const mechanics::PointLocation at = locator.locate(c.points.col(i), kPassiveSearch_mm);
    if (at.cell < 0) continue;
    passive_nodes_.push_back(i);
    passive_at_.push_back(at);
  }
}

ConductorMotion ConductorMotionMap::motion(const Eigen::Matrix3Xd& u) const {
  const TetMesh& c = model_.conductor;
  ConductorMotion m;
  m.displacement_mm = Eigen::Matrix3Xd::Zero(3, c.num_points());
  m.from_solid.assign(c.num_points(), 0);
  const Eigen::Matrix3Xd at_ep = mapping_.displacement_at_ep(u);
  const std::vector<Eigen::Matrix3d> F = mapping_.deformation_gradients(u);
  m.fibre_frame = {{"fibre", c.point_data.at("fibre")}, {"sheet", c.point_data.at("sheet")}};
  for (size_t i = 0; i < model_.ep_to_conductor.size(); ++i) {
    const int n = model_.ep_to_conductor[i];
    const auto e = static_cast<Eigen::Index>(i);
    m.displacement_mm.col(n) = at_ep.col(e);
    m.from_solid[n] = 1;
    for (auto& [name, field] : m.fibre_frame)
      field.col(n) = (F[i] * model_.ep.point_data.at(name).col(e)).normalized();
  }
  for (size_t k = 0; k < passive_nodes_.size(); ++k) {
    const mechanics::PointLocation& at = passive_at_[k];
    const Eigen::VectorXd N = mechanics::shape_values(solid_, at);
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (int a = 0; a < N.size(); ++a) d += N(a) * u.col(solid_.cells(a, at.cell));
    m.displacement_mm.col(passive_nodes_[k]) = d;
    m.from_solid[passive_nodes_[k]] = 1;
  }
  return m;
}

} // namespace beatfield

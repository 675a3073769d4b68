#include "studies/heart_mechanics.hpp"

#include "core/error.hpp"
#include "data/model_labels.hpp"
#include "mechanics/material.hpp"

namespace beatfield {

HeartSolid heart_solid(const data::HeartModel& model) {
  using C = mechanics::ClosedLoopCirculation;
  HeartSolid h;
  SolidProblem& p = h.problem;
  const TetMesh& mesh = model.mechanics;
  if (mesh.order() != 2) throw Error("heart mechanics: the model's mechanics mesh is not P2");
  p.mesh = mesh;
  const auto myocardium =
      std::shared_ptr<const HyperelasticLaw>(make_law("usyk", {}, "heart myocardium"));
  auto neo = [](double mu) {
    return std::shared_ptr<const HyperelasticLaw>(
        make_law("neo-hookean", {{"mu_kPa", mu}}, "heart passive tissue"));
  };
  for (int l : {data::kLvMyocardium, data::kRvMyocardium, data::kLaMyocardium, data::kRaMyocardium})
    p.materials[l] = {myocardium, 1000};
  p.materials[data::kValvePlane] = {neo(50), 1000};
  p.materials[data::kVesselWall] = {neo(50), 1000};
  p.materials[data::kEpicardialFat] = {neo(2), 1000};
  p.materials[data::kSurroundingTissue] = {neo(5), 1000};
  for (int c = 0; c < mesh.num_cells(); ++c)
    if (!p.materials.count(mesh.labels[c]))
      throw Error("heart mechanics: no material for label " + std::to_string(mesh.labels[c]) +
                  " (cell " + std::to_string(c) + ")");
  const Eigen::Matrix3Xd f = mesh.cell_data.at("fibre"), s = mesh.cell_data.at("sheet"),
                         n = mesh.cell_data.at("normal");
  p.frame = [f, s, n](int cell, const Eigen::Vector3d&) {
    Eigen::Matrix3d R;
    R.col(0) = f.col(cell).normalized(), R.col(1) = s.col(cell).normalized(),
    R.col(2) = n.col(cell).normalized();
    return R;
  };
  p.dirichlet.push_back({model.node_sets.at("dirichlet"), {true, true, true}});
  const std::pair<const char*, C::Chamber> names[] = {
      {"lv", C::LV}, {"rv", C::RV}, {"la", C::LA}, {"ra", C::RA}};
  for (const auto& [name, chamber] : names) {
    const data::Cavity& cavity = model.cavity(name);
    // The cavity wall points out of the blood; the load acts on the solid's endocardium.
    p.pressure_surfaces.push_back({reversed_triangles(cavity.wall), std::string(name)});
    h.chambers.push_back({chamber, close_cavity(cavity.wall, mesh.num_points(), cavity.lid_rims),
                          static_cast<int>(p.pressure_surfaces.size()) - 1});
  }
  return h;
}

} // namespace beatfield

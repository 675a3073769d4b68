#include "studies/em_mapping.hpp"

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "data/model_labels.hpp"
#include "mechanics/point_locator.hpp"

#include <Eigen/Geometry>
#include <string>

namespace beatfield {
namespace {

std::vector<int> myocardium_labels() {
  return {data::kLvMyocardium, data::kRvMyocardium, data::kLaMyocardium, data::kRaMyocardium};
}

} // namespace

ElectromechanicalMapping::ElectromechanicalMapping(const TetMesh& ep, const TetMesh& mech,
                                                   const Eigen::Matrix3Xd& gauss,
                                                   int gauss_per_cell)
    : mech_(mech) {
  if (mech.order() != 2) throw Error("EM mapping: the mechanics mesh must be quadratic (P2)");
  if (gauss.cols() != static_cast<Eigen::Index>(mech.num_cells()) * gauss_per_cell)
    throw Error("EM mapping: " + std::to_string(gauss.cols()) + " Gauss points for " +
                std::to_string(mech.num_cells()) + " cells of " + std::to_string(gauss_per_cell));
  // Search radius for points outside the other mesh: two of its mean edges.
  const double ep_search = 2 * mean_edge_mm(ep), mech_search = 2 * mean_edge_mm(mech);

  // Tension: EP (P1) at the Gauss points of myocardium cells.
  const mechanics::PointLocator in_ep(ep);
  std::vector<Eigen::Triplet<double>> w;
  for (Eigen::Index g = 0; g < gauss.cols(); ++g) {
    if (!data::is_myocardium(mech.labels[g / gauss_per_cell])) continue;
    const mechanics::PointLocation at = in_ep.locate(gauss.col(g), ep_search);
    if (at.cell < 0)
      throw Error("EM mapping: mechanics Gauss point " + std::to_string(g) + " of cell " +
                  std::to_string(g / gauss_per_cell) + " lies farther than " +
                  std::to_string(ep_search) + " mm from the EP mesh");
    gauss_outside_mm_ = std::max(gauss_outside_mm_, at.distance_mm);
    for (int k = 0; k < 4; ++k)
      w.emplace_back(static_cast<int>(g), ep.cells(k, at.cell), at.barycentric(k));
  }
  ep_to_gauss_.resize(static_cast<int>(gauss.cols()), ep.num_points());
  ep_to_gauss_.setFromTriplets(w.begin(), w.end());

  // Kinematics: mechanics (P2, myocardium cells) at the EP nodes.
  const mechanics::PointLocator in_mech(mech, myocardium_labels());
  w.clear();
  ep_cell_.resize(ep.num_points());
  ep_gradient_.resize(ep.num_points());
  for (int i = 0; i < ep.num_points(); ++i) {
    const mechanics::PointLocation at = in_mech.locate(ep.points.col(i), mech_search);
    if (at.cell < 0)
      throw Error("EM mapping: EP node " + std::to_string(i) + " lies farther than " +
                  std::to_string(mech_search) + " mm from the mechanics myocardium");
    ep_outside_mm_ = std::max(ep_outside_mm_, at.distance_mm);
    const Eigen::VectorXd n = mechanics::shape_values(mech, at);
    for (int k = 0; k < 10; ++k) w.emplace_back(i, mech.cells(k, at.cell), n(k));
    ep_cell_[i] = at.cell;
  }
  mech_to_ep_.resize(ep.num_points(), mech.num_points());
  mech_to_ep_.setFromTriplets(w.begin(), w.end());
  ep_fibre_ = ep.point_data.at("fibre");
  set_gradients();
}

void ElectromechanicalMapping::set_gradients() {
  // F is linear in a P2 tet: its value at the centroid is its mean over the cell. At a corner
  // of a distorted cell the extrapolated gradient gave fibre stretches of 0.44 and 1.92 in the
  // coarse heart's isovolumic contraction where no cell mean lay outside 0.64-1.40.
  mechanics::PointLocation centre;
  centre.barycentric.setConstant(0.25);
  for (size_t i = 0; i < ep_cell_.size(); ++i) {
    centre.cell = ep_cell_[i];
    ep_gradient_[i] = mechanics::shape_gradients(mech_, centre);
  }
}

ElectromechanicalMapping ElectromechanicalMapping::with_reference(const TetMesh& reference) const {
  if (reference.order() != 2 || reference.num_cells() != mech_.num_cells() ||
      reference.num_points() != mech_.num_points() || reference.cells != mech_.cells)
    throw Error("EM mapping: the reference configuration has other cells than the mesh located in");
  ElectromechanicalMapping m(*this, reference);
  m.set_gradients();
  return m;
}

Eigen::VectorXd ElectromechanicalMapping::tension_at_gauss_points(const Eigen::VectorXd& v) const {
  return ep_to_gauss_ * v;
}

Eigen::Matrix3Xd ElectromechanicalMapping::displacement_at_ep(const Eigen::Matrix3Xd& u) const {
  return (mech_to_ep_ * u.transpose()).transpose();
}

Eigen::Matrix3d ElectromechanicalMapping::gradient_at(int i, const Eigen::Matrix3Xd& field) const {
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 10; ++k) g += field.col(mech_.cells(k, ep_cell_[i])) * ep_gradient_[i].row(k);
  return g;
}

std::vector<Eigen::Matrix3d>
ElectromechanicalMapping::deformation_gradients(const Eigen::Matrix3Xd& u) const {
  const int n = static_cast<int>(ep_cell_.size());
  std::vector<Eigen::Matrix3d> F(n);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) F[i] = Eigen::Matrix3d::Identity() + gradient_at(i, u);
  return F;
}

void ElectromechanicalMapping::fibre_kinematics(const Eigen::Matrix3Xd& u,
                                                const Eigen::Matrix3Xd& v, Eigen::VectorXd& stretch,
                                                Eigen::VectorXd& rate) const {
  const int n = static_cast<int>(ep_cell_.size());
  stretch.resize(n), rate.resize(n);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d f0 = ep_fibre_.col(i).normalized();
    const Eigen::Vector3d f = f0 + gradient_at(i, u) * f0; // F f0
    stretch(i) = f.norm();
    rate(i) = f.dot(gradient_at(i, v) * f0) / stretch(i);
  }
}

} // namespace beatfield

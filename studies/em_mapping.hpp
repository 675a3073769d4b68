#pragma once
#include "core/assembly.hpp"
#include "core/tet_mesh.hpp"

#include <Eigen/Core>
#include <vector>

namespace beatfield {

// The maps between a model's EP mesh (P1, myocardium) and its mechanics mesh (P2), located once
// in the reference configuration (CGAL AABB trees over the cells):
// - active tension from EP nodes to the mechanics Gauss points of myocardium cells (P1
//   interpolation; Gauss points of other cells get none);
// - displacement from the mechanics solution to the EP nodes through the quadratic shape
//   functions; fibre stretch and stretch rate from the mean gradients of the node's mechanics
//   cell (F = I + grad u at the cell's centroid, lambda = |F f0| with the EP fibre f0,
//   d lambda/dt = (F f0).(grad v f0) / lambda).
// Both reproduce linear fields exactly (P2 also quadratic displacements) where the meshes cover
// the same domain; points outside the other mesh (curved surfaces discretised differently) take
// the nearest myocardium cell, and the largest such distance is reported.
class ElectromechanicalMapping {
public:
  // gauss_mm: reference positions of the mechanics Gauss points, cell-major, gauss_per_cell of
  // each mechanics cell; ep must have the point field "fibre".
  ElectromechanicalMapping(const TetMesh& ep, const TetMesh& mechanics,
                           const Eigen::Matrix3Xd& gauss_mm, int gauss_per_cell);

  Eigen::VectorXd tension_at_gauss_points(const Eigen::VectorXd& ep_values) const;
  Eigen::Matrix3Xd displacement_at_ep(const Eigen::Matrix3Xd& mech_displacement_mm) const;
  // Fibre stretch and its rate (1/ms) at the EP nodes from the mechanics displacement and
  // velocity (mm/ms), 3 x mechanics nodes each.
  // F = I + grad u at every EP node, from the mechanics displacement (3 x mechanics nodes).
  std::vector<Eigen::Matrix3d> deformation_gradients(const Eigen::Matrix3Xd& displacement_mm) const;
  void fibre_kinematics(const Eigen::Matrix3Xd& displacement_mm,
                        const Eigen::Matrix3Xd& velocity_mm_per_ms, Eigen::VectorXd& stretch,
                        Eigen::VectorXd& stretch_rate_per_ms) const;

  // The same maps with F taken against another configuration of the mechanics mesh (same cells):
  // located in the imaged geometry, strained from the unloaded reference the solid is built on.
  ElectromechanicalMapping with_reference(const TetMesh& reference) const;

  double max_ep_outside_mm() const { return ep_outside_mm_; }       // EP nodes outside mechanics
  double max_gauss_outside_mm() const { return gauss_outside_mm_; } // Gauss points outside EP

private:
  ElectromechanicalMapping(const ElectromechanicalMapping& located, const TetMesh& mech)
      : ep_to_gauss_(located.ep_to_gauss_), mech_to_ep_(located.mech_to_ep_),
        ep_cell_(located.ep_cell_), ep_gradient_(located.ep_gradient_),
        ep_fibre_(located.ep_fibre_), mech_(mech), ep_outside_mm_(located.ep_outside_mm_),
        gauss_outside_mm_(located.gauss_outside_mm_) {}
  void set_gradients(); // dN/dX of each EP node's cell at its centroid, from mech_
  Eigen::Matrix3d gradient_at(int ep_node, const Eigen::Matrix3Xd& field) const;
  SparseMatrix ep_to_gauss_, mech_to_ep_; // interpolation weights
  // Per EP node: its mechanics cell and dN/dX there (10 x 3), for F.
  std::vector<int> ep_cell_;
  std::vector<Eigen::Matrix<double, 10, 3>> ep_gradient_;
  Eigen::Matrix3Xd ep_fibre_;
  const TetMesh& mech_;
  double ep_outside_mm_ = 0, gauss_outside_mm_ = 0;
};

} // namespace beatfield

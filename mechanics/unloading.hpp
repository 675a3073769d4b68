#pragma once
#include "mechanics/solid_solver.hpp"

#include <functional>
#include <string>
#include <vector>

namespace beatfield {

struct UnloadingReport {
  bool converged = false;
  int iterations = 0;
  double max_error_mm = 0;           // |x(X) - x_image| at the last iteration, over all nodes
  double mean_error_mm = 0;          // the same, mean over the nodes
  double max_free_error_mm = 0;      // the largest over the nodes the last update moved freely
  std::vector<double> error_history; // largest error per iteration
  // Per update: Aitken's factor, and the nodes where it was halved so as not to invert a cell.
  std::vector<double> relaxation_history;
  std::vector<int> restrained_nodes;
  std::string failure;
};

// Loads the solid built on `reference` to the imaged state's pressures: true with its loaded
// positions (3 x nodes, mm), or false with the reason.
using LoadReference = std::function<bool(const SolidProblem& reference, Eigen::Matrix3Xd& loaded_mm,
                                         std::string& failure)>;

// Unloaded reference configuration by the backward-displacement fixed point of Sellier 2011
// (Appl Math Comput 218:4920): with the imaged (loaded) positions x_img as the first guess,
// repeat X <- X + omega (x_img - x(X)) with Aitken's dynamic relaxation factor omega, where x(X)
// = load(X) is the equilibrium of the solid built on X under the imaged state's loads, until the
// loaded geometry reproduces the image within tolerance_mm. Where the update would invert a cell
// it is halved at that cell's nodes (repeatedly, up to 2^-20). Converged when every node the last
// update moved in full is within tolerance_mm and the mean over all within a tenth of it;
// max_error_mm says how far the held ones are. On return
// problem.mesh.points holds the reference positions (when not converged, the last one loaded). With
// `movable` (per node, empty for all) only those nodes are moved and measured; the others keep
// their imaged positions as reference. Cells flagged in `straight_cells` (per cell, empty for none;
// soft passive tissue) keep straight edges: their mid-edge nodes take the mean update of the
// edge's vertices and are not measured, so that a reference cell cannot fold at a corner where
// its vertices' tet does not (the mismatch of a soft layer's mid-edge nodes curves it).
UnloadingReport unload_reference(SolidProblem& problem, const LoadReference& load,
                                 double tolerance_mm, int max_iterations,
                                 const std::vector<char>& movable = {},
                                 const std::vector<char>& straight_cells = {});
// The same with x(X) the static equilibrium under the pressures (kPa, one per pressure surface)
// applied in load_steps increments.
UnloadingReport unload_reference(SolidProblem& problem, const std::vector<double>& pressures_kPa,
                                 int load_steps, double tolerance_mm, int max_iterations,
                                 const NewtonOptions& newton = {});

} // namespace beatfield

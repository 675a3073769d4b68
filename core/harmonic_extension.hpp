#pragma once
#include "core/linear_solver.hpp"
#include "core/tet_mesh.hpp"

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace beatfield {

// Harmonic extension on a P1/P2 tet mesh: solves div(grad u) = 0 for each row of u (components x
// nodes) with u given at `fixed_nodes` (values: components x fixed_nodes.size()) and zero normal
// flux elsewhere. Nodes of a connected component that touches no fixed node keep the value 0.
// Used for Laplace coordinates (transmural, apico-basal) and to move blood pools with the wall.
// The operator is factorized once; apply() costs one solve per component. Further nodes can be
// held as well (hold()): a penalty on their diagonal keeps the sparsity, so a new set of held
// nodes costs one numeric factorization (no assembly, no ordering).
class HarmonicExtension {
public:
  HarmonicExtension(const TetMesh& mesh, std::vector<int> fixed_nodes);
  // From now on also hold these nodes (not fixed ones; none: the plain extension), at the values
  // given to apply(). Refactorizes unless they are the nodes held already.
  void hold(const std::vector<int>& held_nodes);
  // values: components x fixed nodes; held_values: components x held nodes.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& values,
                        const Eigen::MatrixXd& held_values = Eigen::MatrixXd()) const;
  const std::vector<int>& fixed_nodes() const { return fixed_nodes_; }

private:
  int num_nodes_;
  std::vector<int> fixed_nodes_, held_nodes_;
  std::vector<int> free_index_; // node -> unknown, -1 for fixed and unused nodes
  SparseMatrix operator_;       // K_ff, with the held nodes' penalties
  Eigen::VectorXd diagonal_;    // K_ff's assembled diagonal
  SparseMatrix coupling_;       // K_fc: free rows, node columns (fixed ones only non-zero)
  std::unique_ptr<LinearSolver> solver_;
};

// One-off use of HarmonicExtension.
Eigen::MatrixXd harmonic_extension(const TetMesh& mesh, const std::vector<int>& fixed_nodes,
                                   const Eigen::MatrixXd& values);

} // namespace beatfield

#pragma once
#include "core/tet_mesh.hpp"

#include <Eigen/Core>
#include <vector>

namespace beatfield {

// Harmonic extension on a P1/P2 tet mesh: solves div(grad u) = 0 for each row of u (components x
// nodes) with u given at `fixed_nodes` (values: components x fixed_nodes.size()) and zero normal
// flux elsewhere. Nodes of a connected component that touches no fixed node keep the value 0.
// Used for Laplace coordinates (transmural, apico-basal) and to move blood pools with the wall.
Eigen::MatrixXd harmonic_extension(const TetMesh& mesh, const std::vector<int>& fixed_nodes,
                                   const Eigen::MatrixXd& values);

} // namespace beatfield

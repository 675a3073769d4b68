#include "core/harmonic_extension.hpp"

#include "core/error.hpp"
#include "core/fe_operators.hpp"
#include "core/linear_solver.hpp"

namespace beatfield {

Eigen::MatrixXd harmonic_extension(const TetMesh& mesh, const std::vector<int>& fixed_nodes,
                                   const Eigen::MatrixXd& values) {
  const int n = mesh.num_points();
  if (values.cols() != static_cast<Eigen::Index>(fixed_nodes.size()))
    throw Error("harmonic_extension: values and fixed nodes differ in number");
  SparsityPattern pattern(mesh.cells, n);
  SparseMatrix K = pattern.zero_matrix();
  assemble_stiffness(
      mesh, pattern, [](int) { return Eigen::Matrix3d::Identity(); }, K);

  // Free unknowns: nodes that are not fixed and are used by some cell.
  std::vector<int> free_index(n, -1);
  std::vector<char> used(n, 0), fixed(n, 0);
  for (int c = 0; c < mesh.num_cells(); ++c)
    for (int k = 0; k < mesh.nodes_per_cell(); ++k) used[mesh.cells(k, c)] = 1;
  for (int f : fixed_nodes) fixed.at(f) = 1;
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(values.rows(), n);
  for (size_t i = 0; i < fixed_nodes.size(); ++i) u.col(fixed_nodes[i]) = values.col(i);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (used[i] && !fixed[i]) free_index[i] = m++;
  if (m == 0) return u;

  // K_ff u_f = -K_fc u_c; components without a fixed node get a tiny mass shift so that the
  // reduced matrix stays definite (their solution is then 0).
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, values.rows());
  for (int j = 0; j < n; ++j)
    for (SparseMatrix::InnerIterator it(K, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (free_index[i] < 0) continue;
      if (free_index[j] >= 0)
        triplets.emplace_back(free_index[i], free_index[j], it.value());
      else if (fixed[j])
        rhs.row(free_index[i]) -= it.value() * u.col(j).transpose();
    }
  double diag_scale = 0;
  for (const auto& t : triplets)
    if (t.row() == t.col()) diag_scale = std::max(diag_scale, t.value());
  for (int i = 0; i < m; ++i) triplets.emplace_back(i, i, 1e-12 * diag_scale);
  SparseMatrix A(m, m);
  A.setFromTriplets(triplets.begin(), triplets.end());
  auto solver = make_linear_solver({});
  solver->compute(A);
  Eigen::VectorXd x, b;
  for (int r = 0; r < values.rows(); ++r) {
    b = rhs.col(r);
    solver->solve(b, x);
    for (int i = 0; i < n; ++i)
      if (free_index[i] >= 0) u(r, i) = x[free_index[i]];
  }
  return u;
}

} // namespace beatfield

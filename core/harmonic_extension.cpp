#include "core/harmonic_extension.hpp"

#include "core/error.hpp"
#include "core/fe_operators.hpp"

namespace beatfield {
namespace {
// A held node's penalty in units of its own stiffness: held to 1e-8 of the neighbours'
// differences.
constexpr double kHoldPenalty = 1e8;
} // namespace

HarmonicExtension::HarmonicExtension(const TetMesh& mesh, std::vector<int> fixed_nodes)
    : num_nodes_(mesh.num_points()), fixed_nodes_(std::move(fixed_nodes)) {
  const int n = num_nodes_;
  SparsityPattern pattern(mesh.cells, n);
  SparseMatrix K = pattern.zero_matrix();
  assemble_stiffness(
      mesh, pattern, [](int) { return Eigen::Matrix3d::Identity(); }, K);

  // Free unknowns: nodes that are not fixed and are used by some cell.
  free_index_.assign(n, -1);
  std::vector<char> used(n, 0), fixed(n, 0);
  for (int c = 0; c < mesh.num_cells(); ++c)
    for (int k = 0; k < mesh.nodes_per_cell(); ++k) used[mesh.cells(k, c)] = 1;
  for (int f : fixed_nodes_) fixed.at(f) = 1;
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (used[i] && !fixed[i]) free_index_[i] = m++;
  if (m == 0) return;

  // K_ff u_f = -K_fc u_c; components without a fixed node get a tiny mass shift so that the
  // reduced matrix stays definite (their solution is then 0).
  std::vector<Eigen::Triplet<double>> ff, fc;
  for (int j = 0; j < n; ++j)
    for (SparseMatrix::InnerIterator it(K, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (free_index_[i] < 0) continue;
      if (free_index_[j] >= 0)
        ff.emplace_back(free_index_[i], free_index_[j], it.value());
      else if (fixed[j])
        fc.emplace_back(free_index_[i], j, it.value());
    }
  double diag_scale = 0;
  for (const auto& t : ff)
    if (t.row() == t.col()) diag_scale = std::max(diag_scale, t.value());
  for (int i = 0; i < m; ++i) ff.emplace_back(i, i, 1e-12 * diag_scale);
  operator_.resize(m, m);
  operator_.setFromTriplets(ff.begin(), ff.end());
  diagonal_ = operator_.diagonal();
  coupling_.resize(m, n);
  coupling_.setFromTriplets(fc.begin(), fc.end());
  solver_ = make_linear_solver({});
  solver_->compute(operator_);
}

void HarmonicExtension::hold(const std::vector<int>& held_nodes) {
  if (held_nodes == held_nodes_) return;
  for (int node : held_nodes)
    if (node < 0 || node >= num_nodes_ || free_index_[node] < 0)
      throw Error("harmonic_extension: node " + std::to_string(node) +
                  " is fixed or in no cell, so it cannot be held");
  // Each diagonal is set from the assembled one, so a set of held nodes factorizes to the same
  // bits whatever was held before.
  for (const int node : held_nodes_) {
    const int i = free_index_[node];
    operator_.coeffRef(i, i) = diagonal_[i];
  }
  for (const int node : held_nodes) {
    const int i = free_index_[node];
    operator_.coeffRef(i, i) = diagonal_[i] + kHoldPenalty * diagonal_[i];
  }
  held_nodes_ = held_nodes;
  solver_->factorize(operator_);
}

Eigen::MatrixXd HarmonicExtension::apply(const Eigen::MatrixXd& values,
                                         const Eigen::MatrixXd& held_values) const {
  if (values.cols() != static_cast<Eigen::Index>(fixed_nodes_.size()))
    throw Error("harmonic_extension: values and fixed nodes differ in number");
  if (held_values.cols() != static_cast<Eigen::Index>(held_nodes_.size()) ||
      (!held_nodes_.empty() && held_values.rows() != values.rows()))
    throw Error("harmonic_extension: " + std::to_string(held_values.cols()) + " values for " +
                std::to_string(held_nodes_.size()) + " held nodes");
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(values.rows(), num_nodes_);
  for (size_t i = 0; i < fixed_nodes_.size(); ++i) u.col(fixed_nodes_[i]) = values.col(i);
  if (!solver_) return u;
  Eigen::VectorXd x;
  for (int r = 0; r < values.rows(); ++r) {
    Eigen::VectorXd b = -(coupling_ * u.row(r).transpose());
    for (size_t k = 0; k < held_nodes_.size(); ++k) {
      const int i = free_index_[held_nodes_[k]];
      b[i] += kHoldPenalty * diagonal_[i] * held_values(r, static_cast<Eigen::Index>(k));
    }
    solver_->solve(b, x);
    for (int i = 0; i < num_nodes_; ++i)
      if (free_index_[i] >= 0) u(r, i) = x[free_index_[i]];
  }
  return u;
}

Eigen::MatrixXd harmonic_extension(const TetMesh& mesh, const std::vector<int>& fixed_nodes,
                                   const Eigen::MatrixXd& values) {
  return HarmonicExtension(mesh, fixed_nodes).apply(values);
}

} // namespace beatfield

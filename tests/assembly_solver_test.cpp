#include "core/fe_operators.hpp"
#include "core/linear_solver.hpp"
#include "test_helpers.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

using namespace beatfield;

namespace {

// Independent reference: the same operator through Eigen triplets (no pattern reuse).
SparseMatrix triplet_stiffness(const TetMesh& m, const Eigen::Matrix3d& D, int dofs) {
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixXd Ke;
  const int n = m.nodes_per_cell();
  for (int c = 0; c < m.num_cells(); ++c) {
    element_stiffness(m, c, D, Ke);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int d = 0; d < dofs; ++d)
          t.emplace_back(m.cells(i, c) * dofs + d, m.cells(j, c) * dofs + d, Ke(i, j));
  }
  SparseMatrix A(m.num_points() * dofs, m.num_points() * dofs);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

SparseMatrix spd_system(const TetMesh& m) {
  SparsityPattern p(m.cells, m.num_points());
  SparseMatrix K = p.zero_matrix(), M = p.zero_matrix();
  assemble_stiffness(
      m, p, [](int) -> Eigen::Matrix3d { return Eigen::Matrix3d::Identity(); }, K);
  assemble_mass(m, p, M);
  return M + 0.05 * K;
}

} // namespace

TEST(Assembly, PatternReuseMatchesFreshTripletAssembly) {
  for (int order : {1, 2}) {
    TetMesh m = test::perturbed_box(3, 0.2, 21);
    if (order == 2) m = make_quadratic(m);
    SparsityPattern pattern(m.cells, m.num_points());
    SparseMatrix K = pattern.zero_matrix();
    Eigen::Matrix3d D1 = Eigen::Matrix3d::Identity(), D2;
    D2 << 3, 0.5, 0, 0.5, 2, 0.1, 0, 0.1, 1;
    assemble_stiffness(
        m, pattern, [&](int) { return D1; }, K);
    assemble_stiffness(
        m, pattern, [&](int) { return D2; }, K); // refill: values replaced, not added
    EXPECT_LT((Eigen::MatrixXd(K) - Eigen::MatrixXd(triplet_stiffness(m, D2, 1))).norm(), 1e-12);
    // The constant is in the kernel of a stiffness matrix.
    EXPECT_LT((K * Eigen::VectorXd::Ones(m.num_points())).norm(), 1e-12);
  }
}

TEST(Assembly, VectorDofsAreInterleavedPerNode) {
  const TetMesh m = test::perturbed_box(2, 0.2, 22);
  SparsityPattern pattern(m.cells, m.num_points(), 3);
  SparseMatrix A = pattern.zero_matrix();
  EXPECT_EQ(A.rows(), 3 * m.num_points());
  pattern.assemble(A, [&](int c, Eigen::MatrixXd& block) {
    Eigen::MatrixXd Ke; // per call: the element callback runs on several threads at once
    element_stiffness(m, c, Eigen::Matrix3d::Identity(), Ke);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int d = 0; d < 3; ++d) block(3 * i + d, 3 * j + d) = Ke(i, j);
  });
  EXPECT_LT(
      (Eigen::MatrixXd(A) - Eigen::MatrixXd(triplet_stiffness(m, Eigen::Matrix3d::Identity(), 3)))
          .norm(),
      1e-12);
}

TEST(LinearSolvers, AllBackendsAgreeAndRefactorize) {
  const TetMesh m = make_quadratic(test::perturbed_box(4, 0.2, 23));
  const SparseMatrix A = spd_system(m);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1, 2);
  Eigen::VectorXd reference;
  for (const std::string kind : {"cholmod", "umfpack", "cg", "cg-ichol"}) {
    auto s = make_linear_solver({kind, 1e-12, 10000});
    EXPECT_EQ(s->name(), kind);
    s->compute(A);
    Eigen::VectorXd x;
    s->solve(b, x);
    EXPECT_LT((A * x - b).norm() / b.norm(), 1e-10) << kind;
    if (reference.size() == 0) reference = x;
    EXPECT_LT((x - reference).norm() / reference.norm(), 1e-9) << kind;
    // New values on the same pattern: factorize again without a new analysis.
    const SparseMatrix A2 = 2.0 * A;
    s->factorize(A2);
    s->solve(b, x);
    EXPECT_LT((x - 0.5 * reference).norm() / reference.norm(), 1e-9) << kind;
  }
}

TEST(LinearSolvers, ConjugateGradientWarmStartFromTheSolutionNeedsNoIterations) {
  const SparseMatrix A = spd_system(test::perturbed_box(4, 0.2, 24));
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  auto cg = make_linear_solver({"cg", 1e-10, 10000});
  cg->compute(A);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  cg->solve(b, x);
  const int cold = cg->last_iterations();
  EXPECT_GT(cold, 5);
  cg->solve(b, x);
  EXPECT_LE(cg->last_iterations(), 1);
}

namespace {
// The kept-factor solver of the two tests below: a budget of 8 CG iterations, 40 at most.
std::unique_ptr<LinearSolver> kept_cholmod() {
  LinearSolverOptions o;
  o.kind = "cholmod-kept", o.relative_tolerance = 1e-10, o.kept_factor_iterations = 8,
  o.max_iterations = 40;
  return make_linear_solver(o);
}
} // namespace

// A kept factorization preconditions CG on a nearby matrix: the direct solution of the new
// matrix within the energy-norm tolerance, in a few iterations; once a solve takes more than the
// budget (a matrix far from the factorized one) the next factorize() refactorizes.
TEST(LinearSolvers, KeptCholmodFactorPreconditionsNearbyMatricesAndRefreshesWhenTheyDrift) {
  const TetMesh m = test::perturbed_box(6, 0.2, 25);
  SparsityPattern p(m.cells, m.num_points());
  auto system = [&](double contrast) { // conductivity 1 + contrast in the cells with x < 0.5
    SparseMatrix K = p.zero_matrix(), M = p.zero_matrix();
    assemble_stiffness(
        m, p,
        [&](int c) -> Eigen::Matrix3d {
          const double x = m.points(0, m.cells(0, c));
          return (x < 0.5 ? 1 + contrast : 1.0) * Eigen::Matrix3d::Identity();
        },
        K);
    assemble_mass(m, p, M);
    return SparseMatrix(M + 0.05 * K);
  };
  auto kept = kept_cholmod(), direct = make_linear_solver({"cholmod"});
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.num_points(), -1, 2);
  Eigen::VectorXd x, reference;
  kept->compute(system(0));
  kept->solve(b, x);
  EXPECT_EQ(kept->last_iterations(), 1); // fresh: a direct solve
  const SparseMatrix near = system(0.05);
  kept->factorize(near);
  kept->solve(b, x);
  direct->compute(near);
  direct->solve(b, reference);
  EXPECT_GT(kept->last_iterations(), 1);
  EXPECT_LE(kept->last_iterations(), 8);
  EXPECT_LT((x - reference).norm() / reference.norm(), 1e-9);
  // Far from the factorized matrix: more iterations than the budget, then a fresh factorization.
  const SparseMatrix far = system(20);
  kept->factorize(far);
  kept->solve(b, x);
  EXPECT_GT(kept->last_iterations(), 8);
  direct->factorize(far);
  direct->solve(b, reference);
  EXPECT_LT((x - reference).norm() / reference.norm(), 1e-9);
  kept->factorize(far);
  kept->solve(b, x);
  EXPECT_EQ(kept->last_iterations(), 1);
  EXPECT_LT((x - reference).norm() / reference.norm(), 1e-12);
}

// A new pattern (a conductor whose layer was mended by flips): the kept factor still
// preconditions CG on it, and the refactorization that follows analyses the new pattern first
// (factorizing on the old analysis would drop the new entries). That analysis keeps the last
// ordering (here its fill is 9% over METIS's, under the 10% that would order anew), so the
// direct solve below also checks the analysis with a given ordering.
TEST(LinearSolvers, KeptCholmodFactorServesANewPatternUntilItsOwnAnalysis) {
  const TetMesh m = test::perturbed_box(6, 0.2, 25);
  SparsityPattern p(m.cells, m.num_points());
  SparseMatrix K = p.zero_matrix(), M = p.zero_matrix();
  assemble_stiffness(
      m, p, [](int) -> Eigen::Matrix3d { return Eigen::Matrix3d::Identity(); }, K);
  assemble_mass(m, p, M);
  // M + s K plus couplings between the first and last nodes, outside the mesh's pattern:
  // w (e_i - e_j)^2.
  auto system = [&](double s, double w) {
    std::vector<Eigen::Triplet<double>> t;
    const int i = 0, j = m.num_points() - 1;
    t.emplace_back(i, i, w), t.emplace_back(j, j, w), t.emplace_back(i, j, -w),
        t.emplace_back(j, i, -w);
    SparseMatrix E(M.rows(), M.cols());
    E.setFromTriplets(t.begin(), t.end());
    return SparseMatrix(M + s * K + E);
  };
  const SparseMatrix A = M + 0.05 * K;
  auto kept = kept_cholmod(), direct = make_linear_solver({"cholmod"});
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.num_points(), -1, 2);
  Eigen::VectorXd x, reference;
  kept->compute(A);
  kept->solve(b, x);
  const SparseMatrix near = system(0.05, 1e-3);
  ASSERT_GT(near.nonZeros(), A.nonZeros());
  kept->analyze(near);
  kept->factorize(near);
  kept->solve(b, x);
  direct->compute(near);
  direct->solve(b, reference);
  EXPECT_GT(kept->last_iterations(), 1);
  EXPECT_LT((x - reference).norm() / reference.norm(), 1e-9);
  // Far off: over the budget, then refactorized on the new analysis.
  const SparseMatrix far = system(5, 1);
  kept->factorize(far);
  kept->solve(b, x);
  EXPECT_GT(kept->last_iterations(), 8);
  kept->factorize(far);
  kept->solve(b, x);
  EXPECT_EQ(kept->last_iterations(), 1);
  direct->compute(far);
  direct->solve(b, reference);
  EXPECT_LT((x - reference).norm() / reference.norm(), 1e-12);
}

TEST(LinearSolvers, FailuresAreReported) {
  EXPECT_THROW(make_linear_solver({"petsc"}), std::runtime_error);
  SparseMatrix A(2, 2);
  A.insert(0, 0) = 1;
  A.insert(1, 1) = -1; // indefinite
  auto chol = make_linear_solver({"cholmod"});
  EXPECT_THROW(chol->compute(A), std::runtime_error);
}

// The OpenMP loops give the one-thread result on two threads. ctest runs every test on one thread
// (tests/CMakeLists.txt: two tests share the two cores), so these tests set two threads
// themselves: the threaded paths stay checked.
#include "ep/ionic_model.hpp"
#include "ep/monodomain.hpp"
#include "ep/tissue_conductivity.hpp"
#include "mechanics/solid_solver.hpp"
#include "test_helpers.hpp"

#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <omp.h>

namespace beatfield {
namespace {

// `f` on one thread and on two; the thread count restored after.
template <class T> std::pair<T, T> one_and_two_threads(const std::function<T()>& f) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  T one = f();
  omp_set_num_threads(2);
  int team = 0;
#pragma omp parallel
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  EXPECT_EQ(team, 2);
  T two = f();
  omp_set_num_threads(threads);
  return {one, two};
}

// Two threads split the cells and the nodes; the sums they scatter or reduce then add in
// another order, which changes the result by round-off only (1e-12 of the largest entry is a
// few thousand ulps over the tens of terms per entry).
TEST(Threads, SolidResidualAndTangentAgree) {
  SolidProblem p;
  p.mesh = make_quadratic(test::perturbed_box(8, 0.2, 5));
  p.materials[1] = {make_law("holzapfel-ogden", {}, "test"), 50};
  p.frame = [](int, const Eigen::Vector3d&) { return Eigen::Matrix3d::Identity(); };
  const auto [one, two] = one_and_two_threads<std::pair<Eigen::VectorXd, Eigen::VectorXd>>([&]() {
    SolidSolver solver(p);
    solver.set_active_tension(5.0);
    // A smooth state (mm, kPa): random nodal values would fold the small P2 cells.
    Eigen::VectorXd u(solver.num_dofs()), r;
    for (int n = 0; n < p.mesh.num_points(); ++n) {
      const Eigen::Vector3d X = p.mesh.points.col(n);
      for (int d = 0; d < 3; ++d)
        u[kSolidDofs * n + d] = 0.05 * std::sin(2 * X.x() + 3 * X.y() + X.z() + d);
      u[kSolidDofs * n + 3] = 0.3 * std::cos(X.x() - X.z());
    }
    SparseMatrix K;
    EXPECT_TRUE(solver.residual_and_tangent(u, r, &K));
    return std::make_pair(r,
                          Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(K.valuePtr(), K.nonZeros())));
  });
  EXPECT_LE((one.first - two.first).cwiseAbs().maxCoeff(), 1e-12 * one.first.cwiseAbs().maxCoeff());
  EXPECT_LE((one.second - two.second).cwiseAbs().maxCoeff(),
            1e-12 * one.second.cwiseAbs().maxCoeff());
}

// 30 ms of a wave along a slab (cell models, assembly, the diffusion solve): the potentials to
// 1e-9 mV, round-off carried through 600 steps of a stable scheme. 4961 nodes: the monodomain
// splits its cells over threads above 4096.
TEST(Threads, MonodomainWaveAgrees) {
  const TetMesh m = make_box_mesh(20, 2, 2, 40, 10, 10);
  const auto model = ep::make_ionic_model("tt2006-epi");
  const Eigen::Matrix3d sigma =
      ep::transversely_isotropic(Eigen::Vector3d::UnitX(), 0.1334, 0.0176);
  const auto [one, two] = one_and_two_threads<Eigen::VectorXd>([&]() {
    ep::MonodomainSettings s;
    s.dt_ms = 0.05;
    ep::MonodomainSolver solver(
        m, [&](int) { return sigma; }, *model, s);
    ep::Stimulus stim;
    stim.hi_mm = Eigen::Vector3d(1.0, 1, 1);
    solver.add_stimulus(stim);
    solver.advance_to(30);
    return Eigen::VectorXd(solver.potential_mV());
  });
  ASSERT_GT(one.maxCoeff(), 0); // the wave is in the slab
  EXPECT_LE((one - two).cwiseAbs().maxCoeff(), 1e-9);
}

} // namespace
} // namespace beatfield

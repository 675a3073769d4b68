// Unloaded reference by Sellier's backward-displacement fixed point on the Land et al. 2015
// ellipsoid: reloading the found reference reproduces the imaged (loaded) geometry, and the
// reference cavity is smaller than the imaged one.
#include "core/mesh_measures.hpp"
#include "mechanics/land_benchmark.hpp"
#include "mechanics/unloading.hpp"

#include <gtest/gtest.h>

namespace beatfield {
namespace {

TEST(Unloading, ReloadingTheReferenceReturnsTheImagedGeometry) {
  LandProblem lp = make_land_problem(2, 1, 1000);
  const Eigen::Matrix3Xd image = lp.solid.mesh.points;
  const double v_image = cavity_volume_mm3(lp.cavity, image);
  SolidProblem p = lp.solid;
  const double pressure = 2.0; // kPa (15 mmHg, about end-diastolic)
  const UnloadingReport rep = unload_reference(p, {pressure}, 4, 1e-4, 30);
  ASSERT_TRUE(rep.converged) << rep.failure;
  std::printf("unloading: %d iterations, errors", rep.iterations);
  for (double e : rep.error_history) std::printf(" %.2e", e);
  std::printf(" mm\n");
  // The relaxed fixed point converges faster than the plain one (15 iterations to 1e-4 mm).
  EXPECT_LT(rep.iterations, 12);
  // Independent check: a fresh solver on the reference, loaded in more steps, lands on the image.
  SolidSolver again(p);
  ASSERT_TRUE(
      again.solve_load_path([&](double s) { again.set_pressure(0, s * pressure); }, 8).completed);
  EXPECT_LT((again.current_points() - image).colwise().norm().maxCoeff(), 1e-3); // mm
  const double v_ref = cavity_volume_mm3(lp.cavity, p.mesh.points);
  std::printf("cavity: image %.1f mm^3, unloaded %.1f mm^3\n", v_image, v_ref);
  EXPECT_LT(v_ref, 0.95 * v_image);
  EXPECT_GT(v_ref, 0.3 * v_image);
}

// A solid that follows its reference by a uniform shift except at one vertex, whose loaded
// position is fixed (it cannot follow): the update there would invert its cells, so it is halved
// at their nodes only, and every node sharing no cell with that vertex reaches the exact
// reference X = x_img - shift.
TEST(Unloading, AnUpdateThatWouldInvertIsHeldBackOnlyWhereItWould) {
  SolidProblem p;
  p.mesh = make_quadratic(make_box_mesh(1, 1, 1, 3, 3, 3));
  p.mesh.labels.assign(p.mesh.num_cells(), 1);
  const Eigen::Matrix3Xd image = p.mesh.points;
  const Eigen::Vector3d shift(0.1, -0.05, 0.2), centre(1.0 / 3, 1.0 / 3, 1.0 / 3);
  Eigen::Index stuck = 0;
  (image.colwise() - centre).colwise().norm().minCoeff(&stuck); // an interior vertex
  auto load = [&](const SolidProblem& reference, Eigen::Matrix3Xd& loaded, std::string&) {
    loaded = reference.mesh.points.colwise() + shift;
    loaded.col(stuck) = image.col(stuck) + Eigen::Vector3d(0.5, 0, 0); // mm; a third is a cell
    return true;
  };
  const UnloadingReport rep = unload_reference(p, load, 1e-9, 6);
  EXPECT_FALSE(rep.converged); // the stuck vertex keeps the mean error at 0.5 mm / nodes
  EXPECT_EQ(rep.iterations, 6);
  EXPECT_NEAR(rep.max_error_mm, 0.5, 1e-12); // the stuck vertex, whatever its reference
  EXPECT_TRUE(mesh_quality(p.mesh).inverted_cells.empty());
  ASSERT_EQ(rep.restrained_nodes.size(), 5u);
  std::vector<char> near(p.mesh.num_points(), 0);
  for (int c = 0; c < p.mesh.num_cells(); ++c) {
    bool has = false;
    for (int a = 0; a < 10; ++a) has |= p.mesh.cells(a, c) == stuck;
    if (has)
      for (int a = 0; a < 10; ++a) near[p.mesh.cells(a, c)] = 1;
  }
  int far = 0;
  for (int i = 0; i < p.mesh.num_points(); ++i) {
    if (near[i]) continue;
    ++far;
    ASSERT_LT((p.mesh.points.col(i) - (image.col(i) - shift)).norm(), 1e-12) << i;
  }
  EXPECT_GT(far, p.mesh.num_points() / 2);
  for (int n : rep.restrained_nodes) {
    EXPECT_GT(n, 0);
    EXPECT_LT(n, p.mesh.num_points() / 2); // around the stuck vertex, not everywhere
  }
}

} // namespace
} // namespace beatfield

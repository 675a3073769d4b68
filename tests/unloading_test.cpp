// Unloaded reference by Sellier's backward-displacement fixed point on the Land et al. 2015
// ellipsoid: reloading the found reference reproduces the imaged (loaded) geometry, and the
// reference cavity is smaller than the imaged one.
#include "core/mesh_measures.hpp"
#include "core/shape_functions.hpp"
#include "mechanics/land_benchmark.hpp"
#include "mechanics/unloading.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>
#include <limits>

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

// Smallest det(dx/dxi) of a P2 cell at its four corners (where a curved cell folds first; the
// quadrature points lie inside).
double corner_jacobian(const TetMesh& m, int c) {
  const Eigen::Vector3d corners[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double lowest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& xi : corners) {
    const Eigen::MatrixXd dN = tet_shape_gradients(2, xi); // 10 x 3
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int a = 0; a < 10; ++a) J += m.points.col(m.cells(a, c)) * dN.row(a);
    lowest = std::min(lowest, J.determinant());
  }
  return lowest;
}

// A soft layer (half the box) whose loaded mid-edge nodes bulge by 0.2 mm, most of a 1/3 mm cell,
// beyond a uniform shift of the rest: the plain fixed point takes the bulge into the reference
// and folds cells at their corners, which the quadrature-point check does not see; with the
// layer's cells straight their mid-edge nodes follow the vertices (exactly the shifted
// midpoints), every corner stays as in the image, and the measured nodes reach X = x_img - shift.
TEST(Unloading, StraightCellsOfASoftLayerDoNotFoldAtTheirCorners) {
  SolidProblem p;
  p.mesh = make_quadratic(make_box_mesh(1, 1, 1, 3, 3, 3));
  p.mesh.labels.assign(p.mesh.num_cells(), 1);
  const Eigen::Matrix3Xd image = p.mesh.points;
  const Eigen::Vector3d shift(0.1, -0.05, 0.2), bulge(0.2, 0.15, -0.1);
  std::vector<char> soft(p.mesh.num_cells(), 0), bulging(p.mesh.num_points(), 0);
  for (int c = 0; c < p.mesh.num_cells(); ++c) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) centre += image.col(p.mesh.cells(a, c)) / 4;
    soft[c] = centre.x() < 0.5;
    if (soft[c])
      for (int a = 4; a < 10; ++a) bulging[p.mesh.cells(a, c)] = 1;
  }
  auto load = [&](const SolidProblem& reference, Eigen::Matrix3Xd& loaded, std::string&) {
    loaded = reference.mesh.points.colwise() + shift;
    for (int i = 0; i < loaded.cols(); ++i)
      if (bulging[i]) loaded.col(i) += bulge;
    return true;
  };
  double image_lowest = std::numeric_limits<double>::infinity();
  for (int c = 0; c < p.mesh.num_cells(); ++c)
    image_lowest = std::min(image_lowest, corner_jacobian(p.mesh, c));

  SolidProblem plain = p;
  unload_reference(plain, load, 1e-9, 8);
  double plain_lowest = std::numeric_limits<double>::infinity();
  for (int c = 0; c < plain.mesh.num_cells(); ++c)
    plain_lowest = std::min(plain_lowest, corner_jacobian(plain.mesh, c));
  EXPECT_LT(plain_lowest, 0.0);                                 // folded at a corner
  EXPECT_TRUE(mesh_quality(plain.mesh).inverted_cells.empty()); // unseen at quadrature points

  const UnloadingReport rep = unload_reference(p, load, 1e-9, 8, {}, soft);
  ASSERT_TRUE(rep.converged) << rep.failure;
  for (int c = 0; c < p.mesh.num_cells(); ++c)
    ASSERT_NEAR(corner_jacobian(p.mesh, c) / image_lowest, 1.0, 1e-9) << c; // a shifted image
  for (int i = 0; i < p.mesh.num_points(); ++i)
    ASSERT_LT((p.mesh.points.col(i) - (image.col(i) - shift)).norm(), 1e-9) << i;
}

} // namespace
} // namespace beatfield

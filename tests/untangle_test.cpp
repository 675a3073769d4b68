#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "core/untangle.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>
#include <numeric>

namespace beatfield {
namespace {

struct Sheared {
  TetMesh mesh = test::perturbed_box(6, 0.2, 7);
  Eigen::Matrix3d A;
  Eigen::Vector3d b{0.3, -0.2, 0.1};
  std::vector<int> cells;
  std::vector<char> movable;
  Eigen::Matrix3Xd u;
  int node = -1; // an interior node
  Sheared() {
    A << 0.1, 0.05, 0, -0.02, -0.08, 0.03, 0.04, 0, 0.12; // det(I + A) > 0
    cells.resize(mesh.num_cells());
    std::iota(cells.begin(), cells.end(), 0);
    movable.assign(mesh.num_points(), 1);
    u = (A * mesh.points).colwise() + b;
    const Eigen::Vector3d centre = mesh.points.rowwise().mean();
    double best = 1e300;
    for (int i = 0; i < mesh.num_points(); ++i)
      if ((mesh.points.col(i) - centre).norm() < best)
        best = (mesh.points.col(i) - centre).norm(), node = i;
  }
  int inverted() const {
    TetMesh moved = mesh;
    moved.points += u;
    return static_cast<int>(mesh_quality(moved).inverted_cells.size());
  }
};

TEST(Untangle, AnAffineMotionIsLeftAlone) {
  Sheared s;
  const Eigen::Matrix3Xd before = s.u;
  const UntangleReport r = untangle_displacement(s.mesh, s.cells, s.movable, s.u);
  EXPECT_EQ(r.nodes_changed, 0);
  EXPECT_EQ((s.u - before).norm(), 0.0);
}

// One node pushed through its neighbourhood (a spacing of the box) inverts its cells; the repair
// restores the affine value there (the fit is exact for affine neighbours) and touches no other
// node.
TEST(Untangle, AFlippedNeighbourhoodGetsTheAffineValueBack) {
  Sheared s;
  const Eigen::Vector3d exact = s.u.col(s.node);
  s.u.col(s.node) += Eigen::Vector3d(0.25, 0.2, -0.15); // box spacing 1/6
  ASSERT_GT(s.inverted(), 0);
  const UntangleReport r = untangle_displacement(s.mesh, s.cells, s.movable, s.u);
  EXPECT_EQ(s.inverted(), 0);
  EXPECT_EQ(r.nodes_changed, 1);
  EXPECT_NEAR((s.u.col(s.node) - exact).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.max_change_mm, Eigen::Vector3d(0.25, 0.2, -0.15).norm(), 1e-12);
}

TEST(Untangle, AFlippedCellWithoutMovableNodesIsAnError) {
  Sheared s;
  s.u.col(s.node) += Eigen::Vector3d(0.25, 0.2, -0.15);
  s.movable.assign(s.mesh.num_points(), 0);
  EXPECT_THROW(untangle_displacement(s.mesh, s.cells, s.movable, s.u), Error);
}

} // namespace
} // namespace beatfield

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "core/untangle.hpp"
#include "test_helpers.hpp"

#include <cstdio>
#include <gtest/gtest.h>
#include <numeric>
#include <set>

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

// A cell flattened to 1% of its volume with no movable node stays as it is: oriented, so left and
// counted rather than an error.
TEST(Untangle, AFlatButOrientedCellThatCannotBeRepairedIsLeftAndCounted) {
  Sheared s;
  int cell = -1;
  for (int c = 0; c < s.mesh.num_cells() && cell < 0; ++c)
    for (int v = 0; v < 4; ++v)
      if (s.mesh.cells(v, c) == s.node) cell = c;
  // Move the node towards the plane of the cell's other three corners, to 1% of its height.
  TetMesh moved = s.mesh;
  moved.points += s.u;
  int k = 0;
  while (s.mesh.cells(k, cell) != s.node) ++k;
  const Eigen::Vector3d a = moved.points.col(s.mesh.cells((k + 1) % 4, cell)),
                        b = moved.points.col(s.mesh.cells((k + 2) % 4, cell)),
                        c = moved.points.col(s.mesh.cells((k + 3) % 4, cell));
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const double h = (moved.points.col(s.node) - a).dot(n);
  s.u.col(s.node) -= 0.99 * h * n;
  s.movable.assign(s.mesh.num_points(), 0);
  UntangleReport r;
  ASSERT_NO_THROW(r = untangle_displacement(s.mesh, s.cells, s.movable, s.u));
  EXPECT_GE(r.flat_cells_left, 1);
  EXPECT_EQ(r.nodes_changed, 0);
  EXPECT_EQ(s.inverted(), 0);
}

// A flat cell across a kink of the motion: u_z = k |x| (det F = 1 on either side), the cell's
// corners a, c at x = -+0.5 and b, d on the kink, 0.05 above; the kink lifts a and c by 0.1 past b
// and d and turns the cell over. Each corner's own neighbours lie on one side only, so each
// corner already sits at its neighbours' affine fit and moving one corner cannot help; one
// affine fit over the whole cell's neighbourhood, applied to all four corners, does.
TEST(Untangle, AFlatCellAcrossAKinkGetsOneAffineMapForAllItsCorners) {
  const double h = 0.05, k = 0.2, s = 0.5;
  std::vector<Eigen::Vector3d> points = {{-0.5, 0, 0}, {0.5, 0, 0}, {0, 0.5, h}, {0, -0.5, h}};
  std::vector<Eigen::Vector4i> cells = {{0, 1, 2, 3}};
  auto add_point = [&](const Eigen::Vector3d& x) {
    points.push_back(x);
    return static_cast<int>(points.size()) - 1;
  };
  // Octant tets at each corner, on the corner's side of the kink (x <= 0 for a, x >= 0 else).
  for (int v = 0; v < 4; ++v) {
    const Eigen::Vector3d o = points[static_cast<size_t>(v)];
    const double sx = v == 0 ? -s : s;
    for (double sy : {-s, s})
      for (double sz : {-s, s}) {
        const int p = add_point(o + Eigen::Vector3d(sx, 0, 0));
        const int q = add_point(o + Eigen::Vector3d(0, sy, 0));
        const int r = add_point(o + Eigen::Vector3d(0, 0, sz));
        cells.push_back(sx * sy * sz > 0 ? Eigen::Vector4i(v, p, q, r)
                                         : Eigen::Vector4i(v, q, p, r));
      }
  }
  TetMesh mesh;
  mesh.points.resize(3, static_cast<Eigen::Index>(points.size()));
  for (size_t i = 0; i < points.size(); ++i)
    mesh.points.col(static_cast<Eigen::Index>(i)) = points[i];
  mesh.cells.resize(4, static_cast<Eigen::Index>(cells.size()));
  for (size_t c = 0; c < cells.size(); ++c) mesh.cells.col(static_cast<Eigen::Index>(c)) = cells[c];
  mesh.labels.assign(cells.size(), 1);
  for (int c = 0; c < mesh.num_cells(); ++c) ASSERT_GT(cell_volume(mesh, c), 0) << c;
  Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, mesh.num_points());
  for (int i = 0; i < mesh.num_points(); ++i) u(2, i) = k * std::abs(mesh.points(0, i));
  auto volume = [&](int c) {
    TetMesh moved = mesh;
    moved.points += u;
    return cell_volume(moved, c);
  };
  ASSERT_LT(volume(0), 0);
  std::vector<int> all(static_cast<size_t>(mesh.num_cells()));
  std::iota(all.begin(), all.end(), 0);
  const UntangleReport r =
      untangle_displacement(mesh, all, std::vector<char>(mesh.num_points(), 1), u);
  EXPECT_GT(volume(0), 0.02 * cell_volume(mesh, 0));
  for (int c = 1; c < mesh.num_cells(); ++c) EXPECT_GT(volume(c), 0) << c;
  EXPECT_EQ(r.nodes_changed, 4); // the cell's corners only
}

// A crumpled patch of the motion (random displacements up to the box's spacing, 0.1, within 0.35
// of its centre; the box's surface held): where the sweeps run out (here after 2, which leave 9
// of its 401 inverted cells; in the default preset's beat at 88 ms after 30) cells stay inverted;
// smoothing their neighbourhood and sweeping again mends them.
TEST(Untangle, ACrumpledPatchTheSweepsDoNotMendIsSmoothed) {
  const TetMesh mesh = test::perturbed_box(10, 0.2, 3);
  const Eigen::Vector3d centre(0.5, 0.5, 0.5);
  Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, mesh.num_points());
  std::vector<char> movable(mesh.num_points(), 0);
  std::srand(5);
  for (int i = 0; i < mesh.num_points(); ++i) {
    const Eigen::Vector3d d = mesh.points.col(i) - centre;
    if (d.norm() < 0.35) u.col(i) = 0.1 * Eigen::Vector3d::Random();
    movable[i] = d.cwiseAbs().maxCoeff() < 0.45;
  }
  std::vector<int> all(static_cast<size_t>(mesh.num_cells()));
  std::iota(all.begin(), all.end(), 0);
  auto inverted = [&](const Eigen::Matrix3Xd& v) {
    TetMesh moved = mesh;
    moved.points += v;
    return static_cast<int>(mesh_quality(moved).inverted_cells.size());
  };
  const int sweeps = 2;
  Eigen::Matrix3Xd swept = u;
  EXPECT_THROW(untangle_displacement(mesh, all, movable, swept, 0.02, sweeps), Error);
  std::printf("patch: %d cells inverted, %d after %d sweeps\n", inverted(u), inverted(swept),
              sweeps);
  UntangleReport r;
  ASSERT_NO_THROW(r = untangle_or_smooth(mesh, all, movable, u, 3, sweeps));
  std::printf("smoothed %d times, %d nodes, largest change %.3f\n", r.smoothings, r.nodes_changed,
              r.max_change_mm);
  EXPECT_EQ(inverted(u), 0);
  EXPECT_GE(r.smoothings, 1);
}

// The smoothing that unfolds a heart surface folded across the layer: an affine motion is its
// fixed point (each fit is exact); a node pushed off it is pulled back towards the affine value
// (the only fixed point with the affine values held outside the region), and nothing outside
// the region moves.
TEST(Untangle, SmoothingKeepsAnAffineMotionAndPullsAnOutlierBack) {
  Sheared s;
  const Eigen::Matrix3Xd exact = s.u;
  UntangleReport r = smooth_displacement(s.mesh, s.cells, s.movable, {s.node}, 2, s.u);
  EXPECT_LT((s.u - exact).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector3d push(0.25, 0.2, -0.15);
  s.u.col(s.node) += push;
  r = smooth_displacement(s.mesh, s.cells, s.movable, {s.node}, 2, s.u);
  std::printf("outlier of %.3f mm: %.4f mm left after %d sweeps\n", push.norm(),
              (s.u.col(s.node) - exact.col(s.node)).norm(), r.sweeps);
  EXPECT_LT((s.u - exact).colwise().norm().maxCoeff(), 0.05 * push.norm());
  EXPECT_GT(r.max_change_mm, 0.9 * push.norm());
  // Outside two rings of the node: untouched.
  std::set<int> region{s.node};
  for (int ring = 0; ring < 2; ++ring) {
    std::set<int> grown = region;
    for (int c = 0; c < s.mesh.num_cells(); ++c)
      for (int v = 0; v < 4; ++v)
        if (region.count(s.mesh.cells(v, c)))
          for (int w = 0; w < 4; ++w) grown.insert(s.mesh.cells(w, c));
    region.swap(grown);
  }
  for (int i = 0; i < s.mesh.num_points(); ++i)
    if (!region.count(i)) EXPECT_EQ(s.u.col(i), exact.col(i)) << "node " << i;
}

} // namespace
} // namespace beatfield

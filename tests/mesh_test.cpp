#include "core/mesh_measures.hpp"
#include "core/surface.hpp"
#include "test_helpers.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <set>

using namespace beatfield;

namespace {

TetMesh single_tet(const std::vector<Eigen::Vector3d>& p) {
  TetMesh m;
  m.points.resize(3, 4);
  for (int i = 0; i < 4; ++i) m.points.col(i) = p[i];
  m.cells.resize(4, 1);
  m.cells << 0, 1, 2, 3;
  m.labels = {1};
  return m;
}

std::vector<int> all_faces(const LabelledFaces& f) {
  std::vector<int> v(f.size());
  for (int i = 0; i < f.size(); ++i) v[i] = i;
  return v;
}

} // namespace

TEST(BoxMesh, ConformingPositiveAndClosed) {
  const double lx = 2, ly = 3, lz = 1.5;
  const TetMesh m = make_box_mesh(lx, ly, lz, 4, 5, 3);
  for (int c = 0; c < m.num_cells(); ++c) ASSERT_GT(cell_volume(m, c), 0) << c;
  EXPECT_NEAR(volume_per_label(m).at(1), lx * ly * lz, 1e-12);
  const LabelledFaces faces = extract_labelled_faces(m);
  const SurfaceMesh s = make_surface(m, faces, all_faces(faces));
  EXPECT_EQ(faces.size(), 2 * 2 * (4 * 5 + 5 * 3 + 4 * 3)); // two triangles per boundary square
  EXPECT_NEAR(surface_area(s), 2 * (lx * ly + ly * lz + lx * lz), 1e-12);
  // Outward orientation: the divergence theorem gives the enclosed volume with a + sign.
  EXPECT_NEAR(enclosed_volume(s), lx * ly * lz, 1e-12);
  // Closed genus-0 surface: V - E + F = 2.
  std::set<std::pair<int, int>> edges;
  for (int t = 0; t < s.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = s.triangles(k, t), b = s.triangles((k + 1) % 3, t);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  EXPECT_EQ(s.num_points() - static_cast<int>(edges.size()) + s.num_triangles(), 2);
}

TEST(Surfaces, InterfaceBetweenLabelsIsExtractedAndOrientedFromTheSmallerLabel) {
  TetMesh m = make_box_mesh(2, 1, 1, 4, 2, 2);
  for (int c = 0; c < m.num_cells(); ++c) {
    double cx = 0;
    for (int k = 0; k < 4; ++k) cx += m.points(0, m.cells(k, c)) / 4;
    m.labels[c] = cx < 1 ? 3 : 7;
  }
  const LabelledFaces faces = extract_labelled_faces(m);
  std::vector<int> interface;
  for (int f = 0; f < faces.size(); ++f)
    if (faces.neighbour_label[f] >= 0) interface.push_back(f);
  const SurfaceMesh s = make_surface(m, faces, interface);
  EXPECT_NEAR(surface_area(s), 1.0, 1e-12);
  for (int t = 0; t < s.num_triangles(); ++t) {
    EXPECT_EQ(faces.owner_label[interface[t]], 3);
    EXPECT_EQ(faces.neighbour_label[interface[t]], 7);
    const Eigen::Vector3d n =
        (s.points.col(s.triangles(1, t)) - s.points.col(s.triangles(0, t)))
            .cross(s.points.col(s.triangles(2, t)) - s.points.col(s.triangles(0, t)));
    EXPECT_GT(n(0), 0); // points from label 3 (x < 1) into label 7
    EXPECT_NEAR(s.points(0, s.triangles(0, t)), 1.0, 1e-14);
  }
  EXPECT_NEAR(volume_per_label(m).at(3), 1.0, 1e-12);
  EXPECT_NEAR(volume_per_label(m).at(7), 1.0, 1e-12);
}

TEST(QuadraticMesh, SharesMidpointsAndKeepsVolume) {
  const TetMesh p1 = test::perturbed_box(3, 0.2, 11);
  const TetMesh p2 = make_quadratic(p1);
  // Euler for a box of tets: each edge gets exactly one new node.
  std::set<std::pair<int, int>> edges;
  for (int c = 0; c < p1.num_cells(); ++c)
    for (auto e : kTetEdges) {
      int a = p1.cells(e[0], c), b = p1.cells(e[1], c);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  EXPECT_EQ(p2.num_points(), p1.num_points() + static_cast<int>(edges.size()));
  for (int c = 0; c < p2.num_cells(); ++c) {
    EXPECT_NEAR(cell_volume(p2, c), cell_volume(p1, c), 1e-15);
    for (int e = 0; e < 6; ++e)
      EXPECT_LT(
          (p2.points.col(p2.cells(4 + e, c)) - 0.5 * (p2.points.col(p2.cells(kTetEdges[e][0], c)) +
                                                      p2.points.col(p2.cells(kTetEdges[e][1], c))))
              .norm(),
          1e-15);
  }
  const LabelledFaces faces = extract_labelled_faces(p2);
  EXPECT_EQ(faces.triangles.rows(), 6);
  EXPECT_NEAR(enclosed_volume(make_surface(p2, faces, all_faces(faces))), 1.0, 1e-12);
}

TEST(QuadraticMesh, CurvedCellVolumeMatchesTheAnalyticValue) {
  // Unit corner tet, midpoint of edge (0,1) moved by -d along y: J = I - d e_y (grad N4)^T, so
  // dV = -d * int dN4/dy = -d * (flux of N4 through the boundary in y) = -d * (-int_{y=0} N4 dA)
  // and int_{y=0} N4 dA = (1/2 area) * (1/3 mean of 4 L0 L1) = 1/6: the volume grows by d/6.
  TetMesh m = make_quadratic(single_tet({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
  const double before = cell_volume(m, 0);
  const double d = 0.05;
  m.points(1, m.cells(4, 0)) -= d;
  EXPECT_NEAR(before, 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(cell_volume(m, 0) - before, d / 6.0, 1e-14);
}

TEST(Quality, RegularAndCornerTetrahedra) {
  const TetMesh regular = single_tet({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}});
  const CellQuality r = cell_quality(regular, 0);
  EXPECT_NEAR(r.min_dihedral_deg, std::acos(1.0 / 3.0) * 180 / std::numbers::pi, 1e-10);
  EXPECT_NEAR(r.radius_ratio, 1.0, 1e-12);
  const TetMesh corner = single_tet({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  const CellQuality q = cell_quality(corner, 0);
  EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / std::sqrt(3.0)) * 180 / std::numbers::pi, 1e-10);
  EXPECT_NEAR(q.radius_ratio, std::sqrt(3.0) - 1.0, 1e-12);
  const TetMesh sliver = single_tet({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.5, 1e-9}});
  EXPECT_LT(cell_quality(sliver, 0).min_dihedral_deg, 1e-3);
  EXPECT_LT(cell_quality(sliver, 0).radius_ratio, 1e-6);
  // The regular tet's 70.5 deg passes any bar below it; the corner tet's smallest, 54.7 deg,
  // fails a bar of 60 deg; the sliver fails the default 5 deg.
  EXPECT_TRUE(mesh_quality(regular, 60).slivers.empty());
  EXPECT_EQ(mesh_quality(corner, 60).slivers, std::vector<int>{0});
  EXPECT_TRUE(mesh_quality(corner).slivers.empty());
  EXPECT_EQ(mesh_quality(sliver).slivers, std::vector<int>{0});
}

TEST(Quality, InvertedCellsAreDetected) {
  TetMesh m = make_box_mesh(1, 1, 1, 2, 2, 2);
  std::swap(m.cells(0, 5), m.cells(1, 5));
  std::swap(m.cells(2, 17), m.cells(3, 17));
  const MeshQuality q = mesh_quality(m);
  EXPECT_EQ(q.inverted_cells, (std::vector<int>{5, 17}));
  EXPECT_LT(cell_volume(m, 5), 0);
  // A P2 cell whose midpoint is pulled through the opposite face inverts even with valid vertices.
  TetMesh p2 = make_quadratic(single_tet({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
  EXPECT_TRUE(mesh_quality(p2).inverted_cells.empty());
  p2.points.col(p2.cells(4, 0)) << 0.5, 0.9, 0.9;
  EXPECT_EQ(mesh_quality(p2).inverted_cells.size(), 1u);
}

TEST(Validation, BadIndicesAndSizesAreReported) {
  TetMesh m = make_box_mesh(1, 1, 1, 1, 1, 1);
  m.cells(2, 3) = 99;
  try {
    m.validate("mesh.vtu");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.vtu"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cell 3"), std::string::npos);
  }
}

// Remesher invariants on a sphere inside a sphere: an inner body (label 1) in a layer (20) inside
// a fixed shell (21). The body is moved and deformed by an affine map, under which a polyhedron's
// volume scales exactly by det A: the layer's volume has an exact reference.
#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "core/surface.hpp"
#include "torso/layer_remesher.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <gtest/gtest.h>
#include <numbers>
#include <set>
#include <sstream>

using namespace beatfield;

namespace {

TetMesh sphere_in_sphere() {
  return tetrahedralise({icosphere(70, 3), icosphere(50, 3), icosphere(30, 2)},
                        {{Eigen::Vector3d::Zero(), 1, 300.0},
                         {Eigen::Vector3d(40, 0, 0), 20, 200.0},
                         {Eigen::Vector3d(60, 0, 0), 21, 1000.0}},
                        {1.5, 0, true});
}

// Faces between `a` and `b`, as sorted triples of reference node ids.
std::set<std::array<int, 3>> interface(const TetMesh& m, int a, int b,
                                       const std::vector<int>& to_reference) {
  const LabelledFaces f = extract_labelled_faces(m);
  std::set<std::array<int, 3>> out;
  for (int k = 0; k < f.size(); ++k)
    if (f.owner_label[k] == a && f.neighbour_label[k] == b) {
      std::array<int, 3> t;
      for (int v = 0; v < 3; ++v) t[v] = to_reference[f.triangles(v, k)];
      std::sort(t.begin(), t.end());
      out.insert(t);
    }
  return out;
}

// Reference node positions with the inner body's nodes mapped by x -> A x + b.
Eigen::Matrix3Xd moved(const TetMesh& m, const Eigen::Matrix3d& A, const Eigen::Vector3d& b) {
  std::vector<char> inner(m.num_points(), 0);
  for (int c = 0; c < m.num_cells(); ++c)
    if (m.labels[c] == 1)
      for (int k = 0; k < 4; ++k) inner[m.cells(k, c)] = 1;
  Eigen::Matrix3Xd x = m.points;
  for (int i = 0; i < m.num_points(); ++i)
    if (inner[i]) x.col(i) = A * m.points.col(i) + b;
  return x;
}

} // namespace

TEST(LayerRemesher, MovedAndDeformedBodyKeepsBothSurfacesAndFillsTheLayerExactly) {
  const TetMesh ref = sphere_in_sphere();
  torso::LayerRemesher remesher(ref, 20);
  Eigen::Matrix3d A;
  A << 1.1, 0.05, 0, 0, 0.95, 0.02, 0.03, 0, 0.9;
  const Eigen::Vector3d b(3, -2, 1);
  torso::LayerRemeshReport report;
  const TetMesh m = remesher.remesh(moved(ref, A, b), &report);

  // Exact volumes: the layer is the wall polyhedron minus the mapped body polyhedron.
  const auto before = volume_per_label(ref), after = volume_per_label(m);
  const double wall = enclosed_volume(icosphere(50, 3));
  const double body = A.determinant() * enclosed_volume(icosphere(30, 2));
  EXPECT_NEAR(after.at(20), wall - body, 1e-9 * wall);
  EXPECT_NEAR(after.at(1), body, 1e-9 * body);
  EXPECT_NEAR(after.at(21), before.at(21), 1e-9 * before.at(21));
  EXPECT_NEAR(report.volume_mm3, wall - body, 1e-9 * wall);

  // No inverted tet anywhere; the layer's quality bound holds.
  EXPECT_TRUE(mesh_quality(m).inverted_cells.empty());
  EXPECT_GT(report.min_dihedral_deg, 5.0);
  EXPECT_GT(report.cells, 0);

  // Both surfaces unchanged: the same triangles between the same nodes, the wall's nodes where
  // they were.
  std::vector<int> to_reference(m.num_points(), -1);
  for (size_t i = 0; i < remesher.kept_nodes().size(); ++i)
    to_reference[i] = remesher.kept_nodes()[i];
  std::vector<int> identity(ref.num_points());
  for (int i = 0; i < ref.num_points(); ++i) identity[i] = i;
  EXPECT_EQ(interface(m, 1, 20, to_reference), interface(ref, 1, 20, identity));
  EXPECT_EQ(interface(m, 20, 21, to_reference), interface(ref, 20, 21, identity));
  for (size_t i = 0; i < remesher.kept_nodes().size(); ++i)
    if (ref.points.col(remesher.kept_nodes()[i]).norm() > 45)
      ASSERT_EQ(m.points.col(static_cast<int>(i)), ref.points.col(remesher.kept_nodes()[i]));
  // Steiner points lie strictly inside the layer.
  for (int i = static_cast<int>(remesher.kept_nodes().size()); i < m.num_points(); ++i)
    EXPECT_LT(m.points.col(i).norm(), 50.0);
}

TEST(LayerRemesher, BodyCrossingTheWallIsAClearError) {
  const TetMesh ref = sphere_in_sphere();
  torso::LayerRemesher remesher(ref, 20);
  try {
    remesher.remesh(moved(ref, Eigen::Matrix3d::Identity(), Eigen::Vector3d(25, 0, 0)));
    FAIL() << "the crossing was not detected";
  } catch (const Error& e) {
    const std::string what = e.what();
    ASSERT_NE(what.find("intersect"), std::string::npos) << what;
    // The error says where: the body (radius 30 about x = 25) meets the wall (radius 50) on the
    // circle x = 44.5; the triangles there are about 6 mm wide.
    const size_t at = what.find("within (");
    ASSERT_NE(at, std::string::npos) << what;
    std::istringstream in(what.substr(at + 8));
    double lo_x = 0, hi_x = 0, skip = 0;
    char sep = 0;
    in >> lo_x >> skip >> skip >> sep;
    in.ignore(5, '(');
    in >> hi_x;
    EXPECT_LT(lo_x, 44.5) << what;
    EXPECT_GT(hi_x, 44.5) << what;
    EXPECT_GT(lo_x, 30.0) << what;
    EXPECT_LT(hi_x, 56.0) << what;
  }
}

TEST(LayerRemesher, CarriedLayerFollowsASmallMotionExactlyAndGivesWayToARemeshForALargeOne) {
  const TetMesh ref = sphere_in_sphere();
  torso::LayerRemeshOptions options;
  options.tetgen.radius_edge_ratio = 1.2; // interior nodes in the 20 mm layer
  torso::LayerRemesher remesher(ref, 20, options);
  torso::LayerRemeshReport report;
  const TetMesh first = remesher.remesh(ref.points, &report);
  ASSERT_GT(report.steiner_points, 10);
  Eigen::Matrix3d A;
  A << 1.02, 0.01, 0, 0, 0.99, 0.005, 0.01, 0, 0.98;
  const Eigen::Vector3d b(1, -0.5, 0.3);
  const std::optional<TetMesh> carried = remesher.moved(first, moved(ref, A, b), &report);
  ASSERT_TRUE(carried.has_value()) << "min dihedral " << report.min_dihedral_deg;
  // The same cells; the layer's volume is exact (wall polyhedron minus the mapped body).
  EXPECT_EQ(carried->cells, first.cells);
  const double wall = enclosed_volume(icosphere(50, 3));
  const double body = A.determinant() * enclosed_volume(icosphere(30, 2));
  EXPECT_NEAR(volume_per_label(*carried).at(20), wall - body, 1e-9 * wall);
  EXPECT_NEAR(report.enclosed_mm3, wall - body, 1e-9 * wall);
  EXPECT_TRUE(mesh_quality(*carried).inverted_cells.empty());
  // Kept nodes where they were put; the interior nodes moved, and by less than the body.
  const int kept = static_cast<int>(remesher.kept_nodes().size());
  const Eigen::Matrix3Xd x = moved(ref, A, b);
  for (int i = 0; i < kept; ++i) ASSERT_EQ(carried->points.col(i), x.col(remesher.kept_nodes()[i]));
  double body_motion = 0, interior_motion = 0;
  for (int i = 0; i < kept; ++i)
    body_motion = std::max(
        body_motion,
        (x.col(remesher.kept_nodes()[i]) - ref.points.col(remesher.kept_nodes()[i])).norm());
  for (int i = kept; i < first.num_points(); ++i)
    interior_motion =
        std::max(interior_motion, (carried->points.col(i) - first.points.col(i)).norm());
  EXPECT_GT(interior_motion, 0.05);
  EXPECT_LT(interior_motion, body_motion);

  // The body turned by 60 deg about z: the carried tets between it and the wall shear over and
  // invert, so a remesh is due, and the remesh of the same positions is valid.
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(std::numbers::pi / 3, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Matrix3Xd far = moved(ref, turn, Eigen::Vector3d::Zero());
  EXPECT_FALSE(remesher.moved(first, far, &report).has_value());
  EXPECT_LT(report.min_dihedral_deg, 1.0);
  EXPECT_NO_THROW(remesher.remesh(far));
}

TEST(LayerRemesher, FlipsMendACarriedLayerThatTheBodyShearedAndKeepItsSurfaces) {
  // The body turned by 50 deg about a tilted axis: the carried layer's tets between the body and
  // the wall shear flat (smallest dihedral angle 0.008 deg without flips); flips of the layer's
  // interior faces and edges mend it (57 when written) with both surfaces triangle for triangle.
  const TetMesh ref = sphere_in_sphere();
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(50 * std::numbers::pi / 180, Eigen::Vector3d(0.3, 0.2, 1).normalized())
          .matrix();
  const Eigen::Matrix3Xd x = moved(ref, turn, Eigen::Vector3d::Zero());
  torso::LayerRemeshOptions no_flips;
  no_flips.max_flips = 0;
  torso::LayerRemeshReport report;
  {
    torso::LayerRemesher remesher(ref, 20, no_flips);
    EXPECT_FALSE(remesher.moved(remesher.remesh(ref.points), x, &report).has_value());
    EXPECT_LT(report.min_dihedral_deg, 0.1);
  }
  torso::LayerRemesher remesher(ref, 20);
  const TetMesh first = remesher.remesh(ref.points);
  const std::optional<TetMesh> carried = remesher.moved(first, x, &report);
  ASSERT_TRUE(carried.has_value())
      << report.flips << " flips, min dihedral " << report.min_dihedral_deg;
  EXPECT_GT(report.flips, 0);
  EXPECT_NE(carried->num_cells(), 0);
  EXPECT_GE(report.min_dihedral_deg, torso::LayerRemeshOptions{}.min_dihedral_deg);
  EXPECT_TRUE(mesh_quality(*carried).inverted_cells.empty());
  // A turn keeps the body's volume: the layer's is the wall's minus the body's, exactly.
  const double wall = enclosed_volume(icosphere(50, 3));
  const double body = enclosed_volume(icosphere(30, 2));
  EXPECT_NEAR(volume_per_label(*carried).at(20), wall - body, 1e-9 * wall);
  // The same nodes, the non-layer cells as they were, both surfaces unchanged.
  EXPECT_EQ(carried->num_points(), first.num_points());
  const int kept_cells = static_cast<int>(remesher.kept_cells().size());
  EXPECT_EQ(carried->cells.leftCols(kept_cells), first.cells.leftCols(kept_cells));
  const std::vector<int>& to_ref = remesher.kept_nodes();
  std::vector<int> to_reference(to_ref);
  to_reference.resize(static_cast<size_t>(first.num_points()), -1);
  ASSERT_FALSE(interface(first, 1, 20, to_reference).empty());
  EXPECT_EQ(interface(*carried, 1, 20, to_reference), interface(first, 1, 20, to_reference));
  EXPECT_EQ(interface(*carried, 20, 21, to_reference), interface(first, 20, 21, to_reference));
}

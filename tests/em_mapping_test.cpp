// Maps between the EP (P1) and mechanics (P2) meshes: linear fields cross exactly both ways,
// quadratic displacements too, and the fibre kinematics follow from F.
#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "core/quadrature.hpp"
#include "data/heart_model.hpp"
#include "mechanics/point_locator.hpp"
#include "studies/em_mapping.hpp"
#include "test_helpers.hpp"

#include <Eigen/Geometry>
#include <chrono>
#include <gtest/gtest.h>
#include <random>

namespace beatfield {
namespace {

struct Meshes {
  TetMesh ep, mech;
  Eigen::Matrix3Xd gauss;
  int per_cell = 4;
};

// A unit cube meshed twice: unstructured P1 (EP, 6 per side, myocardium) and coarse P2
// (mechanics, 3 per side), with four interior points per mechanics cell as its Gauss points.
Meshes unit_cube() {
  Meshes m;
  m.ep = test::perturbed_box(6, 0.25, 7);
  m.mech = make_quadratic(make_box_mesh(1, 1, 1, 3, 3, 3));
  m.ep.labels.assign(m.ep.num_cells(), 1);
  m.mech.labels.assign(m.mech.num_cells(), 1);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Eigen::Matrix3Xd fibre(3, m.ep.num_points());
  for (int i = 0; i < m.ep.num_points(); ++i)
    fibre.col(i) = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  m.ep.point_data["fibre"] = fibre;
  const double a = 0.5854102, b = 0.1381966; // degree-2 tet quadrature points
  m.gauss.resize(3, 4 * m.mech.num_cells());
  for (int c = 0; c < m.mech.num_cells(); ++c)
    for (int q = 0; q < 4; ++q) {
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int k = 0; k < 4; ++k) x += (k == q ? a : b) * m.mech.points.col(m.mech.cells(k, c));
      m.gauss.col(4 * c + q) = x;
    }
  return m;
}

TEST(EmMapping, LinearTensionReachesTheGaussPointsExactly) {
  const Meshes m = unit_cube();
  const ElectromechanicalMapping map(m.ep, m.mech, m.gauss, m.per_cell);
  const Eigen::Vector3d a(3, -2, 5);
  auto field = [&](const Eigen::Vector3d& x) { return 10 + a.dot(x); };
  Eigen::VectorXd ep_values(m.ep.num_points());
  for (int i = 0; i < m.ep.num_points(); ++i) ep_values(i) = field(m.ep.points.col(i));
  const Eigen::VectorXd at_gauss = map.tension_at_gauss_points(ep_values);
  for (Eigen::Index g = 0; g < m.gauss.cols(); ++g)
    ASSERT_NEAR(at_gauss(g), field(m.gauss.col(g)), 1e-12) << g;
  EXPECT_EQ(map.max_gauss_outside_mm(), 0.0);
}

TEST(EmMapping, QuadraticDisplacementReachesTheEpNodesExactlyAndFTheCellMean) {
  const Meshes m = unit_cube();
  const ElectromechanicalMapping map(m.ep, m.mech, m.gauss, m.per_cell);
  // u(X) = G X + c + q (X_0^2) e_2 (P2 holds it exactly), v(X) = H X.
  Eigen::Matrix3d G, H;
  G << 0.1, 0.02, -0.03, 0.0, -0.05, 0.04, 0.01, 0.02, 0.08;
  H << -0.01, 0.0, 0.002, 0.003, 0.01, 0.0, 0.0, -0.004, 0.005;
  const Eigen::Vector3d c(0.3, -0.1, 0.2);
  const double q = 0.07;
  auto u_of = [&](const Eigen::Vector3d& X) {
    return Eigen::Vector3d(G * X + c + q * X(0) * X(0) * Eigen::Vector3d::UnitZ());
  };
  Eigen::Matrix3Xd u(3, m.mech.num_points()), v(3, m.mech.num_points());
  for (int i = 0; i < m.mech.num_points(); ++i)
    u.col(i) = u_of(m.mech.points.col(i)), v.col(i) = H * m.mech.points.col(i);
  const Eigen::Matrix3Xd u_ep = map.displacement_at_ep(u);
  Eigen::VectorXd stretch, rate;
  map.fibre_kinematics(u, v, stretch, rate);
  const std::vector<Eigen::Matrix3d> F_ep = map.deformation_gradients(u);
  const auto& fibre = m.ep.point_data.at("fibre");
  // F at an EP node is the mean F of its mechanics cell: I + G plus the quadratic term at the
  // cell's centroid, 2 q X_c(0) in F(2, 0), so off the node's own value by at most 2 q times the
  // cells' width (1/3 here); everything else exact.
  double largest_quadratic_error = 0;
  for (int i = 0; i < m.ep.num_points(); ++i) {
    const Eigen::Vector3d X = m.ep.points.col(i), f0 = fibre.col(i);
    ASSERT_LT((u_ep.col(i) - u_of(X)).norm(), 1e-12) << i;
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity() + G;
    const double mean_term = F_ep[i](2, 0) - F(2, 0);
    F(2, 0) += 2 * q * X(0);
    Eigen::Matrix3d off = F_ep[i] - F;
    largest_quadratic_error = std::max(largest_quadratic_error, std::abs(off(2, 0)));
    off(2, 0) = 0;
    ASSERT_LT(off.norm(), 1e-12) << i;
    ASSERT_GE(mean_term, -1e-12) << i; // 2 q X_c(0) with the centroid inside the unit cube
    ASSERT_LE(mean_term, 2 * q + 1e-12) << i;
    const Eigen::Vector3d Ff = F_ep[i] * f0;
    ASSERT_NEAR(stretch(i), Ff.norm(), 1e-12) << i;
    ASSERT_NEAR(rate(i), Ff.dot(H * f0) / Ff.norm(), 1e-12) << i;
  }
  EXPECT_LT(largest_quadratic_error, 2 * q / 3.0 + 1e-12);
  EXPECT_GT(largest_quadratic_error, 0.0); // the cell mean, not the nodal value
  EXPECT_EQ(map.max_ep_outside_mm(), 0.0);
}

// An unloaded reference X = A^-1 x_img and a current state x = B x_img: the mapping located in
// the imaged geometry, rebased on the reference, gives F = dx/dX = B A (the fibre stretch the
// tension sees); the located one gives dx/dx_img = B (what pushes the conductor's fibres).
TEST(EmMapping, RebasedOnAReferenceItStrainsFromThatReference) {
  const Meshes m = unit_cube();
  const ElectromechanicalMapping located(m.ep, m.mech, m.gauss, m.per_cell);
  Eigen::Matrix3d A, B;
  A << 1.1, 0.05, 0.0, -0.02, 0.95, 0.03, 0.0, 0.04, 1.05;
  B << 0.9, 0.0, 0.06, 0.02, 1.12, 0.0, -0.03, 0.01, 0.97;
  TetMesh reference = m.mech;
  reference.points = A.inverse() * m.mech.points;
  const ElectromechanicalMapping strained = located.with_reference(reference);
  const Eigen::Matrix3Xd x = B * m.mech.points;
  const Eigen::Matrix3Xd zero = Eigen::Matrix3Xd::Zero(3, m.mech.num_points());
  Eigen::VectorXd from_reference, from_image, rate;
  strained.fibre_kinematics(x - reference.points, zero, from_reference, rate);
  located.fibre_kinematics(x - m.mech.points, zero, from_image, rate);
  const auto& fibre = m.ep.point_data.at("fibre");
  for (int i = 0; i < m.ep.num_points(); ++i) {
    const Eigen::Vector3d f0 = fibre.col(i);
    ASSERT_NEAR(from_reference(i), (B * A * f0).norm(), 1e-12) << i;
    ASSERT_NEAR(from_image(i), (B * f0).norm(), 1e-12) << i;
  }
  // Both interpolate displacements with the weights found in the imaged geometry.
  const Eigen::Matrix3Xd u = x - reference.points;
  EXPECT_LT((strained.displacement_at_ep(u) - located.displacement_at_ep(u)).norm(), 1e-12);
  TetMesh other = reference;
  other.cells.col(0).swap(other.cells.col(1));
  EXPECT_THROW(located.with_reference(other), Error);
}

TEST(EmMapping, PointsOutsideTakeTheNearestCellOrFailClearly) {
  const TetMesh box = make_box_mesh(1, 1, 1, 2, 2, 2);
  const mechanics::PointLocator locate(box);
  const mechanics::PointLocation in = locate.locate({0.3, 0.6, 0.2}, 0.1);
  ASSERT_GE(in.cell, 0);
  EXPECT_NEAR(in.barycentric.sum(), 1, 1e-12);
  EXPECT_GE(in.barycentric.minCoeff(), -1e-12);
  const mechanics::PointLocation near = locate.locate({1.05, 0.5, 0.5}, 0.1);
  ASSERT_GE(near.cell, 0);
  EXPECT_NEAR(near.distance_mm, 0.05, 1e-12);
  EXPECT_GE(near.barycentric.minCoeff(), 0.0);
  EXPECT_EQ(locate.locate({2, 2, 2}, 0.1).cell, -1);
  // A mechanics mesh that does not reach an EP node is an error naming the node.
  Meshes m = unit_cube();
  m.ep.points.col(0) += Eigen::Vector3d(-5, 0, 0);
  try {
    ElectromechanicalMapping(m.ep, m.mech, m.gauss, m.per_cell);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("EP node 0"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace beatfield

namespace beatfield {
namespace {

TEST(EmMapping, BuiltInCoarseModelMapsWithinASmallDistance) {
  const data::HeartModel& model = test::coarse_model();
  const QuadratureRule& rule = tet_quadrature(2);
  const TetMesh& mech = model.mechanics;
  Eigen::Matrix3Xd gauss(3, mech.num_cells() * rule.size());
  for (int c = 0; c < mech.num_cells(); ++c)
    for (int q = 0; q < rule.size(); ++q) {
      const Eigen::Vector3d& xi = rule.points[q];
      const Eigen::Vector3d p0 = mech.points.col(mech.cells(0, c));
      gauss.col(c * rule.size() + q) = p0 + xi(0) * (mech.points.col(mech.cells(1, c)) - p0) +
                                       xi(1) * (mech.points.col(mech.cells(2, c)) - p0) +
                                       xi(2) * (mech.points.col(mech.cells(3, c)) - p0);
    }
  const auto t0 = std::chrono::steady_clock::now();
  const ElectromechanicalMapping map(model.ep, mech, gauss, rule.size());
  std::printf(
      "EM mapping on the coarse model (%d EP nodes, %d P2 tets): %.2f s; EP nodes at most "
      "%.2f mm outside the mechanics myocardium, Gauss points %.2f mm outside the EP mesh\n",
      model.ep.num_points(), mech.num_cells(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
      map.max_ep_outside_mm(), map.max_gauss_outside_mm());
  Eigen::VectorXd stretch, rate;
  const Eigen::Matrix3Xd zero = Eigen::Matrix3Xd::Zero(3, mech.num_points());
  map.fibre_kinematics(zero, zero, stretch, rate);
  EXPECT_NEAR(stretch.minCoeff(), 1, 1e-12);
  EXPECT_NEAR(stretch.maxCoeff(), 1, 1e-12);
  // The two meshes discretise the same curved walls at different sizes: their surfaces differ
  // by a fraction of the coarser (mechanics) edge.
  const double edge = mean_edge_mm(mech);
  std::printf("mechanics mean edge %.2f mm\n", edge);
  EXPECT_LT(map.max_ep_outside_mm(), 0.6 * edge);
  EXPECT_LT(map.max_gauss_outside_mm(), 0.6 * edge);
}

} // namespace
} // namespace beatfield

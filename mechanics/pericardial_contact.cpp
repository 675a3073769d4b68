#include "mechanics/pericardial_contact.hpp"

#include "core/error.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace beatfield {
namespace {

using K3 = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<K3::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K3, Triangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<K3, Primitive>>;

K3::Point_3 point(const Eigen::Vector3d& v) {
  return {v(0), v(1), v(2)};
}

} // namespace

double smoothed_penetration_mm(double g, double eps) {
  if (g >= eps) return 0;
  if (g <= -eps) return -g;
  return (eps - g) * (eps - g) / (4 * eps);
}

double smoothed_penetration_slope(double g, double eps) {
  if (g >= eps) return 0;
  if (g <= -eps) return -1;
  return -(eps - g) / (2 * eps);
}

struct ContactObstacle::Tree {
  Triangles triangles;
  std::vector<Eigen::Vector3d> normals;
  AabbTree tree;
};

ContactObstacle::ContactObstacle(const ContactCondition& c, const Eigen::Matrix3Xd& reference_mm)
    : tree_(std::make_unique<Tree>()) {
  const auto& p = c.obstacle_points_mm;
  const IndexMatrix& t = c.obstacle_triangles;
  if (t.cols() == 0) throw Error("contact: the obstacle of '" + c.surface.name + "' is empty");
  for (Eigen::Index k = 0; k < t.cols(); ++k) {
    const Eigen::Vector3d a = p.col(t(0, k)), b = p.col(t(1, k)), cc = p.col(t(2, k));
    tree_->triangles.emplace_back(point(a), point(b), point(cc));
    tree_->normals.push_back((b - a).cross(cc - a).normalized());
  }
  tree_->tree.insert(tree_->triangles.cbegin(), tree_->triangles.cend());
  tree_->tree.build();
  tree_->tree.accelerate_distance_queries();
  const IndexMatrix& st = c.surface.triangles;
  for (Eigen::Index tri = 0; tri < st.cols(); ++tri) {
    Eigen::Matrix<double, 3, 6> xt;
    for (int a = 0; a < 6; ++a) xt.col(a) = reference_mm.col(st(a, tri));
    const std::vector<SurfacePointData> qs = surface_points(xt);
    points_ = static_cast<int>(qs.size());
    for (const SurfacePointData& q : qs) {
      const Eigen::Vector3d xs = xt * q.N;
      Eigen::Vector3d xm, n;
      closest(xs, xm, n);
      // Free of force at the reference: touching begins a smoothing width beyond it. Points less
      // than half the clearance from the obstacle there (at its edges and openings, where the
      // closest triangle and so the gap jump as the point moves) take no part.
      const double g = (xs - xm).dot(n);
      touch_gap_.push_back(c.clearance_mm > 0 && g < 0.5 * c.clearance_mm
                               ? -std::numeric_limits<double>::infinity()
                               : std::min(c.clearance_mm, g - c.smoothing_mm));
    }
  }
}

ContactObstacle::~ContactObstacle() = default;

void ContactObstacle::closest(const Eigen::Vector3d& x, Eigen::Vector3d& at,
                              Eigen::Vector3d& normal) const {
  const auto hit = tree_->tree.closest_point_and_primitive(point(x));
  at = Eigen::Vector3d(hit.first.x(), hit.first.y(), hit.first.z());
  normal = tree_->normals[hit.second - tree_->triangles.cbegin()];
}

ContactSummary add_contact_forces(const ContactCondition& c, const ContactObstacle& obstacle,
                                  const TriangleOwners& owners, const Eigen::Matrix3Xd& x,
                                  const SparsityPattern& pattern, Eigen::VectorXd& residual,
                                  SparseMatrix* K) {
  const double kappa = c.penalty_kPa_per_mm, eps = c.smoothing_mm;
  const IndexMatrix& st = c.surface.triangles;
  ContactSummary summary;
  summary.min_gap_mm = std::numeric_limits<double>::infinity();
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  Eigen::MatrixXd Ke;
  for (Eigen::Index t = 0; t < st.cols(); ++t) {
    Eigen::Matrix<double, 3, 6> xt;
    for (int a = 0; a < 6; ++a) xt.col(a) = x.col(st(a, t));
    Eigen::Matrix<double, 18, 18> Kt = Eigen::Matrix<double, 18, 18>::Zero();
    bool touched = false;
    const std::vector<SurfacePointData> qs = surface_points(xt);
    for (size_t iq = 0; iq < qs.size(); ++iq) {
      const SurfacePointData& q = qs[iq];
      const Eigen::Vector3d xs = xt * q.N;
      Eigen::Vector3d xm, n;
      obstacle.closest(xs, xm, n);
      const double gap = (xs - xm).dot(n) - obstacle.touch_gap_mm(t, static_cast<int>(iq));
      summary.min_gap_mm = std::min(summary.min_gap_mm, gap);
      const double phi = smoothed_penetration_mm(gap, eps);
      if (phi == 0) continue;
      const double area = q.normal_area.norm();
      const Eigen::Vector3d force = kappa * phi * area * n; // on the solid, mN
      total += force;
      for (int k = 0; k < 6; ++k) residual.segment<3>(kSolidDofs * st(k, t)) -= q.N[k] * force;
      if (!K) continue;
      const Eigen::Matrix3d nn =
          -kappa * smoothed_penetration_slope(gap, eps) * area * n * n.transpose();
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) Kt.block<3, 3>(3 * i, 3 * j) += q.N[i] * q.N[j] * nn;
      touched = true;
    }
    if (touched) {
      scatter_triangle_block(owners[t].second, Kt, Ke);
      pattern.add(*K, owners[t].first, Ke);
    }
  }
  summary.total_force_mN = total.norm();
  return summary;
}

} // namespace beatfield

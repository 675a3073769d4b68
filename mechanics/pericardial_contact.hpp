#pragma once
#include "core/assembly.hpp"
#include "mechanics/solid_problem.hpp"
#include "mechanics/surface_integrals.hpp"

#include <Eigen/Core>
#include <memory>

namespace beatfield {

// Smoothed penetration: phi(g) = max(-g, 0) with the kink replaced by a parabola over
// |g| < eps, so Newton sees a continuous stiffness at touch-down and the force is exactly zero
// once the gap is eps open (g > 0: open gap, mm).
double smoothed_penetration_mm(double gap_mm, double smoothing_mm);
double smoothed_penetration_slope(double gap_mm, double smoothing_mm); // d phi / d g

struct ContactSummary {
  double min_gap_mm = 0;     // over the quadrature points, from touching (negative: penetration)
  double total_force_mN = 0; // |sum of the contact forces on the solid|
};

// The obstacle of a contact condition in a CGAL AABB tree, built once.
class ContactObstacle {
public:
  // `reference_mm` (3 x nodes): the solid's reference positions, which set the gap at which
  // each surface quadrature point touches: min(clearance, reference gap - smoothing).
  ContactObstacle(const ContactCondition& contact, const Eigen::Matrix3Xd& reference_mm);
  ~ContactObstacle();
  // Closest obstacle point to x and the outward normal of its triangle.
  void closest(const Eigen::Vector3d& x, Eigen::Vector3d& point, Eigen::Vector3d& normal) const;
  // Gap (mm) of quadrature point q of surface triangle t at which contact begins.
  double touch_gap_mm(Eigen::Index t, int q) const { return touch_gap_[size_t(t) * points_ + q]; }

private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
  std::vector<double> touch_gap_;
  int points_ = 0; // quadrature points per triangle
};

// Frictionless penalty contact at the current positions x (3 x nodes): at each quadrature point
// of the surface the closest obstacle point gives the gap g along the obstacle's normal n, and
// the traction kappa phi(g) n pushes the solid back. residual += the contact forces (as f_int -
// f_ext) and, with K, their tangent kappa |phi'(g)| N_a N_b n n^T (exact on a flat obstacle;
// the turning of n along a curved one is left out).
ContactSummary add_contact_forces(const ContactCondition& contact, const ContactObstacle& obstacle,
                                  const TriangleOwners& owners, const Eigen::Matrix3Xd& x,
                                  const SparsityPattern& pattern, Eigen::VectorXd& residual,
                                  SparseMatrix* K);

} // namespace beatfield

#include "core/error.hpp"
#include "core/harmonic_extension.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

using namespace beatfield;

namespace {

bool on_boundary(const Eigen::Vector3d& x) {
  return (x.array() < 1e-12).any() || (x.array() > 1 - 1e-12).any();
}

// A linear field per component (exactly harmonic, so P1 reproduces it).
Eigen::Vector3d linear(const Eigen::Vector3d& x) {
  return {1 + 2 * x(0) - x(1), 0.5 * x(2) - 3 * x(0), x(0) + x(1) + x(2)};
}

} // namespace

// Held nodes by a penalty on their diagonal against the exact elimination of the same nodes as
// fixed ones: the penalty (1e8 times the node's stiffness) holds them to 1e-8 of the neighbours'
// differences, so both agree to 1e-6 of the field's range.
TEST(HarmonicExtension, HeldNodesMatchTheSameNodesFixed) {
  const TetMesh m = test::perturbed_box(6, 0.2, 7);
  std::vector<int> boundary, interior;
  for (int i = 0; i < m.num_points(); ++i)
    (on_boundary(m.points.col(i)) ? boundary : interior).push_back(i);
  Eigen::MatrixXd values(3, static_cast<Eigen::Index>(boundary.size()));
  for (size_t k = 0; k < boundary.size(); ++k) values.col(k) = linear(m.points.col(boundary[k]));
  HarmonicExtension extension(m, boundary);
  auto field_error = [&](const Eigen::MatrixXd& u) {
    double e = 0;
    for (int i = 0; i < m.num_points(); ++i)
      e = std::max(e, (u.col(i) - linear(m.points.col(i))).cwiseAbs().maxCoeff());
    return e;
  };
  const Eigen::MatrixXd plain = extension.apply(values);
  EXPECT_LT(field_error(plain), 1e-10); // the 1e-12 mass shift that keeps the operator definite

  // Every third interior node held off the linear field (a bump of 0.5 at the centre).
  std::vector<int> held;
  for (size_t k = 0; k < interior.size(); k += 3) held.push_back(interior[k]);
  Eigen::MatrixXd held_values(3, static_cast<Eigen::Index>(held.size()));
  for (size_t k = 0; k < held.size(); ++k) {
    const Eigen::Vector3d x = m.points.col(held[k]);
    held_values.col(k) = linear(x) + Eigen::Vector3d::Constant(0.5 - (x.array() - 0.5).abs().sum());
  }
  extension.hold(held);
  const Eigen::MatrixXd with_held = extension.apply(values, held_values);
  std::vector<int> all = boundary;
  all.insert(all.end(), held.begin(), held.end());
  Eigen::MatrixXd all_values(3, static_cast<Eigen::Index>(all.size()));
  all_values << values, held_values;
  const Eigen::MatrixXd exact = HarmonicExtension(m, all).apply(all_values);
  const double range = exact.maxCoeff() - exact.minCoeff();
  EXPECT_GT(field_error(exact), 0.1); // the held nodes do change the field
  EXPECT_LT((with_held - exact).cwiseAbs().maxCoeff(), 1e-6 * range);

  // Held at the field's own values, the field is unchanged; released, the plain extension again.
  for (size_t k = 0; k < held.size(); ++k) held_values.col(k) = linear(m.points.col(held[k]));
  EXPECT_LT(field_error(extension.apply(values, held_values)), 1e-6);
  extension.hold({});
  EXPECT_LT((extension.apply(values) - plain).cwiseAbs().maxCoeff(), 1e-14);

  EXPECT_THROW(extension.hold({boundary[0]}), Error);        // a fixed node cannot be held
  EXPECT_THROW(extension.apply(values, held_values), Error); // values for nodes not held
}

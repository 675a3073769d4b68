// Stress and tangent of every law (with the isochoric split) against central finite differences
// of its own strain energy and stress.
#include "mechanics/material.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace beatfield {
namespace {

using voigt::kCol;
using voigt::kRow;

Eigen::Matrix3d test_frame() {
  return Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
}

// A finite stretch with shear and volume change: F = rotation-free stretch plus shear.
Eigen::Matrix3d test_C(double scale) {
  Eigen::Matrix3d F;
  F << 1.12, 0.08, -0.05, 0.03, 0.94, 0.06, -0.04, 0.07, 1.03;
  F = Eigen::Matrix3d::Identity() + scale * (F - Eigen::Matrix3d::Identity());
  return F.transpose() * F;
}

// Symmetric perturbation of C in Voigt slot b by h (both off-diagonal entries for shears).
Eigen::Matrix3d bump(const Eigen::Matrix3d& C, int b, double h) {
  Eigen::Matrix3d D = C;
  D(kRow[b], kCol[b]) += h;
  if (b >= 3) D(kCol[b], kRow[b]) += h;
  return D;
}

class LawDerivatives : public ::testing::TestWithParam<std::string> {};

TEST_P(LawDerivatives, StressAndTangentMatchFiniteDifferences) {
  const auto law = make_law(GetParam(), {}, "test");
  const Eigen::Matrix3d R = test_frame();
  for (double scale : {0.5, 1.0}) {
    const Eigen::Matrix3d C = test_C(scale);
    const MaterialResponse r = isochoric_response(*law, C, R);
    const double h = 1e-6;
    for (int b = 0; b < 6; ++b) {
      const MaterialResponse p = isochoric_response(*law, bump(C, b, h), R);
      const MaterialResponse m = isochoric_response(*law, bump(C, b, -h), R);
      // dW = S : dE = S : dC / 2; a shear bump changes two entries of C.
      const double dW = (p.energy_kPa - m.energy_kPa) / (2 * h);
      const double expected_dW = (b < 3 ? 0.5 : 1.0) * r.S[b];
      EXPECT_NEAR(dW, expected_dW, 1e-6 * (1 + r.S.norm())) << GetParam() << " slot " << b;
      // dS = D dE_engineering, dE_eng = dC/2 (normal) or dC (shear slot).
      const voigt::Vector6 dS = (p.S - m.S) / (2 * h);
      const voigt::Vector6 expected = (b < 3 ? 0.5 : 1.0) * r.D.col(b);
      EXPECT_LT((dS - expected).norm(), 1e-5 * (1 + r.D.norm())) << GetParam() << " slot " << b;
    }
    // The tangent is symmetric (hyperelastic, major symmetry).
    EXPECT_LT((r.D - r.D.transpose()).norm(), 1e-9 * r.D.norm()) << GetParam();
    // The residual's evaluation without the tangent gives the same energy and stress.
    const MaterialResponse s = isochoric_response(*law, C, R, false);
    EXPECT_NEAR(s.energy_kPa, r.energy_kPa, 1e-14 * (1 + std::abs(r.energy_kPa))) << GetParam();
    EXPECT_LT((s.S - r.S).norm(), 1e-14 * (1 + r.S.norm())) << GetParam();
  }
}

TEST_P(LawDerivatives, IsochoricPartIgnoresVolumeChange) {
  const auto law = make_law(GetParam(), {}, "test");
  const Eigen::Matrix3d C = test_C(1.0), R = test_frame();
  const MaterialResponse r = isochoric_response(*law, C, R);
  const MaterialResponse s = isochoric_response(*law, 1.3 * C, R);
  EXPECT_NEAR(r.energy_kPa, s.energy_kPa, 1e-12 * std::abs(r.energy_kPa));
  // S : C = 0 for a purely isochoric stress (no pressure in it).
  EXPECT_NEAR(voigt::double_dot(r.S, voigt::from_tensor(C)), 0.0, 1e-10 * r.S.norm());
}

TEST_P(LawDerivatives, StressFreeAtTheReference) {
  const auto law = make_law(GetParam(), {}, "test");
  const MaterialResponse r = isochoric_response(*law, Eigen::Matrix3d::Identity(), test_frame());
  EXPECT_LT(r.S.norm(), 1e-12);
  EXPECT_NEAR(r.energy_kPa, 0.0, 1e-14);
}

INSTANTIATE_TEST_SUITE_P(AllLaws, LawDerivatives,
                         ::testing::Values("neo-hookean", "guccione", "usyk", "holzapfel-ogden"));

TEST(Material, UnknownLawAndParameterAreNamed) {
  try {
    make_law("mooney", {}, "mechanics.material");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("mooney"), std::string::npos);
  }
  try {
    make_law("guccione", {{"bx", 1}}, "mechanics.material");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bx"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mechanics.material"), std::string::npos);
  }
}

// Guccione in uniaxial fibre stretch: S_ff = C bf E_ff exp(bf E_ff^2) without the split, a closed
// form that pins the law itself (not only its derivatives).
TEST(Material, GuccioneFibreStressClosedForm) {
  const auto law = make_law("guccione", {{"C_kPa", 2}, {"bf", 8}, {"bt", 2}, {"bfs", 4}}, "test");
  const double lambda = 1.1, E = 0.5 * (lambda * lambda - 1);
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  C(0, 0) = lambda * lambda;
  const MaterialResponse r = law->evaluate(C, Eigen::Matrix3d::Identity(), true);
  EXPECT_NEAR(r.S[0], 2 * 8 * E * std::exp(8 * E * E), 1e-12);
  EXPECT_NEAR(r.energy_kPa, 0.5 * 2 * (std::exp(8 * E * E) - 1), 1e-12);
}

} // namespace
} // namespace beatfield

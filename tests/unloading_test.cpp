// Unloaded reference by Sellier's backward-displacement fixed point on the Land et al. 2015
// ellipsoid: reloading the found reference reproduces the imaged (loaded) geometry, and the
// reference cavity is smaller than the imaged one.
#include "mechanics/land_benchmark.hpp"
#include "mechanics/unloading.hpp"

#include <gtest/gtest.h>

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

} // namespace
} // namespace beatfield

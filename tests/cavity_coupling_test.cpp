// The finite-element LV (the Land et al. 2015 ellipsoid, enlarged to a human LV cavity) coupled
// to the closed-loop circulation: each step's pressure makes the FE cavity volume equal the 0D
// volume, so blood is conserved across the coupling, and passive filling raises volume and
// pressure together.
#include "core/error.hpp"
#include "mechanics/cavity_coupling.hpp"
#include "mechanics/land_benchmark.hpp"

#include <gtest/gtest.h>

namespace beatfield::mechanics {
namespace {

TEST(CavityCoupling, FeVolumeFollowsTheCirculationAndConservesBlood) {
  LandProblem lp = make_land_problem(2, 1, 1000);
  lp.solid.mesh.points *= 3.5; // endocardial radii 24.5 / 59.5 mm: a cavity of about 80 mL
  SolidSolver solid(lp.solid);
  solid.start_dynamics(NewmarkOptions{});
  const ClosedLoopCirculation loop;
  CavityCirculationCoupling coupled(solid, {{ClosedLoopCirculation::LV, lp.cavity, 0}}, loop);
  const double v0 = coupled.fe_volume_mL(0),
               blood0 = loop.blood_volume_mL(coupled.circulation_state().data());
  std::printf("FE LV cavity %.1f mL at rest\n", v0);
  EXPECT_GT(v0, 50);
  double filled = 0;
  int iterations = 0;
  for (int k = 0; k < 20; ++k) {
    const auto rep = coupled.step(1.0);
    ASSERT_TRUE(rep.converged) << "step " << k << ": " << rep.failure;
    iterations += rep.iterations;
    // The FE cavity holds what the circulation says the LV holds.
    const double v_fe = coupled.fe_volume_mL(0), v_0d = coupled.circulation_state()[1];
    ASSERT_NEAR(v_fe, v_0d, 1e-3) << "step " << k;
    filled = std::max(filled, coupled.sample().flows.mitral);
  }
  const HemodynamicSample s = coupled.sample();
  std::printf("after 20 ms: LV %.2f mL at %.2f mmHg (LA %.2f mmHg), peak mitral flow %.1f mL/s, "
              "%.1f Newton iterations per step\n",
              s.volume_mL[1], s.pressure_mmHg[1], s.pressure_mmHg[0], 1e3 * filled,
              iterations / 20.0);
  // Blood is conserved: the 0D invariant with the FE-held LV volume.
  EXPECT_NEAR(loop.blood_volume_mL(coupled.circulation_state().data()), blood0, 1e-6 * blood0);
  // Passive filling through the open mitral valve: volume and pressure rise together.
  EXPECT_GT(filled, 0.01); // mL/ms
  EXPECT_GT(s.volume_mL[1], v0 + 1);
  EXPECT_GT(s.pressure_mmHg[1], 0.1);
  EXPECT_LT(s.pressure_mmHg[1], s.pressure_mmHg[0] + 1); // still filling: LV below LA

  // A new 0D state (the coupled beat's start replacing a cached one) takes the compartments
  // and the elastance chambers as given, and the FE chamber keeps the FE cavity's volume.
  std::vector<double> y = loop.initial_state();
  y[ClosedLoopCirculation::PSysAr] = 95;
  coupled.set_circulation_state(y);
  EXPECT_EQ(coupled.circulation_state()[ClosedLoopCirculation::PSysAr], 95);
  EXPECT_EQ(coupled.circulation_state()[ClosedLoopCirculation::LA], y[ClosedLoopCirculation::LA]);
  EXPECT_EQ(coupled.circulation_state()[ClosedLoopCirculation::LV], coupled.fe_volume_mL(0));
  EXPECT_NE(y[ClosedLoopCirculation::LV], coupled.fe_volume_mL(0));
  EXPECT_THROW(coupled.set_circulation_state({1, 2}), Error);
}

// The volume-coupled Newmark step (displacement and cavity pressure in one Newton): asked for a
// fixed cavity volume 5 mL above the current one, the pressure it finds must make the ordinary
// step under that pressure reach the same volume.
TEST(VolumeCoupledStep, ThePressureFoundGivesThePlainStepTheTargetVolume) {
  LandProblem lp = make_land_problem(2, 1, 1000);
  lp.solid.mesh.points *= 3.5;
  SolidSolver solid(lp.solid);
  solid.start_dynamics(NewmarkOptions{});
  const double v0 = cavity_volume_mm3(lp.cavity, solid.current_points()), target = v0 + 5000;
  VolumeCoupling c;
  c.surfaces = {0}, c.cavities = {&lp.cavity}, c.tolerance_mm3 = 0.01;
  c.target = [&](const Eigen::VectorXd&, Eigen::VectorXd& v, Eigen::MatrixXd& dv_dp) {
    v = Eigen::VectorXd::Constant(1, target), dv_dp = Eigen::MatrixXd::Zero(1, 1);
  };
  const SolidSolver::DynamicState start = solid.dynamic_state();
  Eigen::VectorXd p = Eigen::VectorXd::Zero(1);
  const NewtonReport r = solid.advance_with_volumes(2.0, c, p);
  ASSERT_TRUE(r.converged) << r.failure;
  std::printf("coupled step: %d Newton iterations, p = %.4f kPa\n", r.iterations, p[0]);
  EXPECT_NEAR(cavity_volume_mm3(lp.cavity, solid.current_points()), target, 0.01);
  EXPECT_DOUBLE_EQ(solid.pressure(0), p[0]);
  solid.restore(start);
  solid.set_pressure(0, 0.0);
  ASSERT_TRUE(solid.advance(2.0).converged);
  const double v_unloaded = cavity_volume_mm3(lp.cavity, solid.current_points());
  solid.restore(start);
  solid.set_pressure(0, p[0]);
  ASSERT_TRUE(solid.advance(2.0).converged);
  // The plain step's volume agrees to the Newton tolerances, far below the 5 mL asked for.
  EXPECT_NEAR(cavity_volume_mm3(lp.cavity, solid.current_points()), target, 0.1);
  EXPECT_GT(std::abs(v_unloaded - target), 1000);
}

} // namespace
} // namespace beatfield::mechanics

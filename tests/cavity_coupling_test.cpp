// The finite-element LV (the Land et al. 2015 ellipsoid, enlarged to a human LV cavity) coupled
// to the closed-loop circulation: each step's pressure makes the FE cavity volume equal the 0D
// volume, so blood is conserved across the coupling, and passive filling raises volume and
// pressure together.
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
              "%.1f pressure iterations per step\n",
              s.volume_mL[1], s.pressure_mmHg[1], s.pressure_mmHg[0], 1e3 * filled,
              iterations / 20.0);
  // Blood is conserved: the 0D invariant with the FE-held LV volume.
  EXPECT_NEAR(loop.blood_volume_mL(coupled.circulation_state().data()), blood0, 1e-6 * blood0);
  // Passive filling through the open mitral valve: volume and pressure rise together.
  EXPECT_GT(filled, 0.01); // mL/ms
  EXPECT_GT(s.volume_mL[1], v0 + 1);
  EXPECT_GT(s.pressure_mmHg[1], 0.1);
  EXPECT_LT(s.pressure_mmHg[1], s.pressure_mmHg[0] + 1); // still filling: LV below LA
}

} // namespace
} // namespace beatfield::mechanics

// Frictionless penalty contact (the pericardium) between two blocks of one solid: no force while
// the gap is open, and a penetration bounded by the penalty when they are pressed together.
#include "core/surface.hpp"
#include "mechanics/material.hpp"
#include "mechanics/pericardial_contact.hpp"
#include "mechanics/solid_solver.hpp"

#include <cmath>
#include <gtest/gtest.h>

namespace beatfield {
namespace {

constexpr double kGap = 0.5; // mm between the block and the wall

// A 4 x 4 x 2 mm P2 block 0.5 mm above a fixed wall (the plane z = 0, a 6 x 6 mm square of two
// triangles, normal +z towards the block), its top moved down by prescribed displacements; the
// contact surface is its bottom face.
SolidProblem block_above_wall() {
  TetMesh box = make_box_mesh(4, 4, 2, 3, 3, 2);
  box.points.row(2).array() += kGap;
  box.labels.assign(box.num_cells(), 1);
  SolidProblem p;
  p.mesh = make_quadratic(box);
  p.materials[1] = {make_law("neo-hookean", {{"mu_kPa", 10}}, "test"), 1000};
  const Eigen::Matrix3Xd& X = p.mesh.points;
  const LabelledFaces faces = extract_labelled_faces(p.mesh);
  std::vector<int> keep;
  for (int f = 0; f < faces.size(); ++f) {
    bool on = faces.neighbour_label[f] < 0;
    for (int a = 0; a < 3; ++a) on = on && std::abs(X(2, faces.triangles(a, f)) - kGap) < 1e-9;
    if (on) keep.push_back(f);
  }
  IndexMatrix bottom_faces(6, keep.size());
  for (size_t k = 0; k < keep.size(); ++k) bottom_faces.col(k) = faces.triangles.col(keep[k]);
  ContactCondition wall{
      {bottom_faces, "block bottom"}, Eigen::Matrix3Xd(3, 4), IndexMatrix(3, 2), 200, 0.02};
  wall.obstacle_points_mm << -1, 5, 5, -1, -1, -1, 5, 5, 0, 0, 0, 0;
  wall.obstacle_triangles << 0, 0, 1, 2, 2, 3;
  p.contact.push_back(wall);
  DirichletCondition top;
  for (int n = 0; n < p.mesh.num_points(); ++n)
    if (X(2, n) > 2 + kGap - 1e-9) top.nodes.push_back(n);
  p.dirichlet = {top};
  return p;
}

// Moves the block's top down by `push_mm` in four load steps.
LoadPathReport push(SolidSolver& s, double push_mm) {
  const int n = static_cast<int>(s.problem().dirichlet[0].nodes.size());
  return s.solve_load_path(
      [&](double f) {
        Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, n);
        u.row(2).setConstant(-f * push_mm);
        s.set_prescribed_displacement(0, u);
      },
      4);
}

TEST(Contact, SmoothedPenetrationIsTheRampAwayFromTouchDown) {
  EXPECT_EQ(smoothed_penetration_mm(-1.0, 0.01), 1.0);
  EXPECT_EQ(smoothed_penetration_mm(0.01, 0.01), 0.0);
  EXPECT_NEAR(smoothed_penetration_mm(0.0, 0.01), 0.0025, 1e-15);
  // Continuous value and slope at both ends of the band; the slope is its derivative.
  for (double g : {-0.01, 0.01})
    EXPECT_NEAR(smoothed_penetration_mm(g - 1e-9, 0.01), smoothed_penetration_mm(g + 1e-9, 0.01),
                1e-8);
  for (double g : {-0.007, 0.0, 0.004}) {
    const double h = 1e-7;
    EXPECT_NEAR(smoothed_penetration_slope(g, 0.01),
                (smoothed_penetration_mm(g + h, 0.01) - smoothed_penetration_mm(g - h, 0.01)) /
                    (2 * h),
                1e-7);
  }
}

TEST(Contact, NoForceWhileTheGapIsOpen) {
  SolidSolver solver(block_above_wall());
  ASSERT_TRUE(push(solver, 0.3).completed);
  const ContactSummary c = solver.contact_summary(0);
  EXPECT_NEAR(c.min_gap_mm, kGap - 0.3, 1e-9); // the block moved rigidly
  EXPECT_EQ(c.total_force_mN, 0.0);
  EXPECT_LT(solver.strain_energy_uJ(), 1e-12);
}

TEST(Contact, PressedBlockPenetratesOnlyByItsPressureOverThePenalty) {
  SolidSolver solver(block_above_wall());
  const LoadPathReport rep = push(solver, 0.8); // 0.3 mm past touching
  ASSERT_TRUE(rep.completed) << rep.failure;
  const ContactSummary c = solver.contact_summary(0);
  // The wall's reaction balances the force that holds the top (the residual there).
  Eigen::VectorXd r;
  solver.residual_and_tangent(
      [&] {
        Eigen::VectorXd state = Eigen::VectorXd::Zero(solver.num_dofs());
        const Eigen::VectorXd u = solver.displacement();
        const Eigen::VectorXd p = solver.pressure_field();
        for (int n = 0; n < solver.problem().mesh.num_points(); ++n)
          state.segment<3>(kSolidDofs * n) = u.segment<3>(3 * n), state[kSolidDofs * n + 3] = p[n];
        return state;
      }(),
      r, nullptr);
  double top_force = 0;
  for (int n : solver.problem().dirichlet[0].nodes) top_force += r[kSolidDofs * n + 2];
  std::printf("contact: wall force %.3f mN, top reaction %.3f mN, min gap %.4f mm, %d Newton "
              "iterations\n",
              c.total_force_mN, top_force, c.min_gap_mm, rep.newton_iterations);
  EXPECT_NEAR(-top_force, c.total_force_mN, 1e-6 * c.total_force_mN); // residual = -reaction
  EXPECT_GT(c.total_force_mN, 1.0);
  // Penetration is the contact pressure over the penalty: the mean pressure F / A gives
  // F / (A kappa) on average; the deepest point (edges carry more) stays within three times that.
  const double mean_penetration = c.total_force_mN / (16 * 200);
  EXPECT_LT(c.min_gap_mm, 0);
  EXPECT_GT(c.min_gap_mm, -3 * mean_penetration - 0.02);
  // Newton converges like Newton: the contact tangent is exact on a flat wall.
  EXPECT_LT(rep.newton_iterations, 40);
}

// A clearance stops the block that far short of the wall; where the reference gap is smaller
// than the clearance the block touches at its reference position, with no force there.
TEST(Contact, ClearanceStopsTheSolidShortOfTheObstacle) {
  SolidProblem p = block_above_wall();
  p.contact[0].clearance_mm = 0.2;
  SolidSolver free_fall(p);
  ASSERT_TRUE(push(free_fall, 0.25).completed);
  EXPECT_EQ(free_fall.contact_summary(0).total_force_mN, 0.0);
  EXPECT_NEAR(free_fall.contact_summary(0).min_gap_mm, kGap - 0.25 - 0.2, 1e-9);
  SolidSolver pressed(p);
  ASSERT_TRUE(push(pressed, 0.45).completed); // 0.15 mm past the clearance
  const ContactSummary c = pressed.contact_summary(0);
  EXPECT_GT(c.total_force_mN, 1.0);
  const double mean_penetration = c.total_force_mN / (16 * 200);
  EXPECT_LT(c.min_gap_mm, 0);
  EXPECT_GT(c.min_gap_mm, -3 * mean_penetration - 0.02);

  // Added later with the reference as its touching positions, the same condition acts alike.
  SolidProblem bare = p;
  bare.contact.clear();
  SolidSolver added(bare);
  added.add_contact(p.contact[0], added.problem().mesh.points);
  ASSERT_TRUE(push(added, 0.45).completed);
  EXPECT_NEAR(added.contact_summary(0).total_force_mN, c.total_force_mN, 1e-9 * c.total_force_mN);

  p.contact[0].clearance_mm = 2 * kGap;
  SolidSolver at_rest(p);
  EXPECT_EQ(at_rest.contact_summary(0).total_force_mN, 0.0);
  EXPECT_NEAR(at_rest.contact_summary(0).min_gap_mm, p.contact[0].smoothing_mm, 1e-12);
}

} // namespace
} // namespace beatfield

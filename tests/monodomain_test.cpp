#include "core/fe_operators.hpp"
#include "core/tet_mesh.hpp"
#include "ep/monodomain.hpp"
#include "ep/single_cell.hpp"
#include "ep/tissue_conductivity.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace beatfield;

namespace {

// No ionic current: the monodomain equation reduces to passive diffusion.
class PassiveMembrane final : public ep::IonicModel {
public:
  std::string id() const override { return "passive"; }
  std::vector<std::string> state_names() const override { return {"V"}; }
  std::vector<double> initial_state() const override { return {0.0}; }
  int calcium_index() const override { return -1; }
  void step(int n, double, double*, const double*, double* i_ion, const double* const*,
            const double*) const override {
    std::fill_n(i_ion, n, 0.0);
  }
  void rhs(const double*, double i_stim, double* dydt) const override { dydt[0] = -i_stim; }
};

double total_charge(const TetMesh& m, const Eigen::VectorXd& v) {
  SparsityPattern p(m.cells, m.num_points());
  SparseMatrix M = p.zero_matrix();
  assemble_mass(m, p, M);
  return Eigen::VectorXd::Ones(m.num_points()).dot(M * v);
}

// Conduction velocity (mm/ms) of a planar wave along a strand, between x = 5 and x = 15 mm.
double strand_cv(const std::string& model_id, double dx, double dt) {
  const TetMesh m = make_box_mesh(20, dx, dx, static_cast<int>(std::lround(20 / dx)), 1, 1);
  const auto model = ep::make_ionic_model(model_id);
  ep::MonodomainSettings s;
  s.dt_ms = dt;
  const Eigen::Matrix3d sigma =
      ep::transversely_isotropic(Eigen::Vector3d::UnitX(), 0.1334, 0.0176);
  ep::MonodomainSolver solver(
      m, [&](int) { return sigma; }, *model, s);
  ep::Stimulus stim;
  stim.hi_mm = Eigen::Vector3d(1.0, 1, 1);
  solver.add_stimulus(stim);
  solver.advance_to(60);
  auto at = [&](double x) {
    int best = 0;
    (m.points.row(0).array() - x).abs().minCoeff(&best);
    return solver.activation_ms()(best);
  };
  return 10.0 / (at(15) - at(5));
}

} // namespace

TEST(Monodomain, ChargeIsConservedWithoutIonicCurrentAndNoFluxBoundaries) {
  const TetMesh m = make_box_mesh(4, 2, 1, 8, 4, 2);
  PassiveMembrane passive;
  for (const bool lumped : {false, true}) {
    ep::MonodomainSettings s;
    s.dt_ms = 0.05;
    s.lumped_mass = lumped;
    s.solver = {"cholmod"};
    ep::MonodomainSolver solver(
        m, [](int) -> Eigen::Matrix3d { return 0.2 * Eigen::Matrix3d::Identity(); }, passive, s);
    ep::Stimulus stim;
    stim.hi_mm = Eigen::Vector3d(1, 1, 1);
    stim.duration_ms = 1;
    solver.add_stimulus(stim);
    solver.advance_to(1.0);
    // The scheme conserves 1^T M V for the mass matrix it uses, consistent or lumped.
    auto charge = [&](const Eigen::VectorXd& v) {
      return lumped ? lumped_mass(m).dot(v) : total_charge(m, v);
    };
    const Eigen::VectorXd after_stimulus = solver.potential_mV();
    const double q0 = charge(after_stimulus);
    ASSERT_GT(std::abs(q0), 1e-3);
    solver.advance_to(20.0);
    const Eigen::VectorXd v = solver.potential_mV();
    EXPECT_NEAR(charge(v), q0, 1e-12 * std::abs(q0)) << (lumped ? "lumped" : "consistent");
    EXPECT_LT(v.maxCoeff() - v.minCoeff(),
              after_stimulus.maxCoeff() - after_stimulus.minCoeff()); // it spreads
  }
}

TEST(Monodomain, ConductionVelocityConvergesWithRefinement) {
  // Against the finest strand (dx = 0.05 mm): the error shrinks with refinement and is below 1%
  // at dx = 0.1 mm.
  const double reference = strand_cv("ms", 0.05, 0.02);
  const double e_coarse = std::abs(strand_cv("ms", 0.4, 0.02) - reference);
  const double e_fine = std::abs(strand_cv("ms", 0.1, 0.02) - reference);
  std::printf("MS strand CV %.4f mm/ms at dx 0.05; errors %.2e (dx 0.4), %.2e (dx 0.1)\n",
              reference, e_coarse, e_fine);
  EXPECT_GT(reference, 0.2); // a propagating wave
  EXPECT_LT(reference, 1.5);
  EXPECT_LT(e_fine, e_coarse);
  EXPECT_LT(e_fine, 0.01 * reference);
}

TEST(Monodomain, StimulusWindowsAndRegions) {
  ep::Stimulus s;
  s.start_ms = 10, s.duration_ms = 2, s.cycle_length_ms = 100, s.count = 2;
  EXPECT_FALSE(s.active(9.9));
  EXPECT_TRUE(s.active(11.9));
  EXPECT_FALSE(s.active(12.1));
  EXPECT_TRUE(s.active(110.5));
  EXPECT_FALSE(s.active(210.5)); // only two pulses
  EXPECT_TRUE(s.acts_within(9, 10.5));
  EXPECT_FALSE(s.acts_within(12.5, 109.9));
  EXPECT_TRUE(s.acts_within(105, 110.2));
  EXPECT_FALSE(s.acts_within(112.5, 400)); // after the last pulse
  const TetMesh m = make_box_mesh(2, 2, 2, 2, 2, 2);
  s.region = ep::Stimulus::Region::Sphere;
  s.radius_mm = 1.0;
  EXPECT_EQ(s.select(m).size(), 4u); // the corner node and its three axis neighbours
  s.centre_mm = Eigen::Vector3d(5, 5, 5);
  EXPECT_THROW(s.select(m), std::runtime_error);
}

TEST(Monodomain, TissueApd90MatchesTheIsolatedCell) {
  // A uniform TT2006 epi strand: away from the ends, electrotonic loading changes APD90 by a few
  // percent only, so the tissue map must agree with the single-cell APD90 within 5%.
  const auto model = ep::make_ionic_model("tt2006-epi");
  const TetMesh m = make_box_mesh(10, 0.5, 0.5, 20, 1, 1);
  ep::MonodomainSettings s;
  s.dt_ms = 0.05;
  const Eigen::Matrix3d sigma = 0.13 * Eigen::Matrix3d::Identity();
  ep::MonodomainSolver solver(
      m, [&](int) { return sigma; }, *model, s);
  ep::Stimulus stim;
  stim.hi_mm = Eigen::Vector3d(1, 0.5, 0.5);
  solver.add_stimulus(stim);
  solver.advance_to(450);
  ep::PacingProtocol p;
  p.stimulus_start_ms = 0;
  const ep::CellTrace cell = ep::pace_rush_larsen(*model, p, 0.05);
  const double apd_cell = ep::action_potential_duration(cell, 0, 1000, 0.9);
  int mid = 0;
  (m.points.row(0).array() - 5.0).abs().minCoeff(&mid);
  const double apd_tissue = solver.apd90_ms()(mid);
  std::printf("APD90 cell %.1f ms, tissue (x = 5 mm) %.1f ms\n", apd_cell, apd_tissue);
  EXPECT_NEAR(apd_tissue, apd_cell, 0.05 * apd_cell);
}

TEST(Monodomain, RestStepsBetweenBeatsKeepTheNextBeat) {
  // An ORd strand paced twice, 500 ms apart: between the beats the tissue rests, and 0.5 ms steps
  // there (ten EP steps) must leave the second beat as it is with 0.05 ms steps throughout: the
  // rest steps stop before the second stimulus and at every sampled time the potential agrees
  // within 0.2 mV (measured 0.05 mV; the upstroke moves 1 mV per 0.01 ms), with far fewer steps.
  const auto model = ep::make_ionic_model("ord-endo");
  const TetMesh m = make_box_mesh(10, 0.5, 0.5, 20, 1, 1);
  const Eigen::Matrix3d sigma = 0.13 * Eigen::Matrix3d::Identity();
  ep::Stimulus stim;
  stim.hi_mm = Eigen::Vector3d(1, 0.5, 0.5);
  stim.cycle_length_ms = 500, stim.count = 2, stim.start_ms = 5;
  auto run = [&](double rest_dt_ms, std::vector<Eigen::VectorXd>& samples) {
    ep::MonodomainSettings s;
    s.dt_ms = 0.05, s.rest_dt_ms = rest_dt_ms;
    ep::MonodomainSolver solver(
        m, [&](int) { return sigma; }, *model, s);
    solver.add_stimulus(stim);
    int steps = 0, rest_steps = 0;
    for (double t = 10; t <= 900 + 1e-9; t += 10) {
      while (solver.time_ms() < t - 1e-9) {
        const double before = solver.time_ms();
        solver.step(t);
        const bool rested = solver.time_ms() - before > 0.1;
        ++steps, rest_steps += rested;
        // Never on a plateau, however flat: rest is with every node below the threshold.
        if (rested) EXPECT_LT(solver.potential_mV().maxCoeff(), 0.0);
        // The second stimulus (505-507 ms) is met in 0.05 ms steps.
        if (solver.time_ms() > 505 + 1e-9 && before < 507 - 1e-9)
          EXPECT_NEAR(solver.time_ms() - before, 0.05, 1e-9);
      }
      samples.push_back(solver.potential_mV());
    }
    return std::pair{steps, rest_steps};
  };
  std::vector<Eigen::VectorXd> every, rest;
  const auto [steps_every, none] = run(0, every);
  const auto [steps_rest, rest_steps] = run(0.5, rest);
  EXPECT_EQ(none, 0);
  EXPECT_GT(rest[59].maxCoeff(), 0); // at 600 ms the second beat is in its plateau
  double worst = 0;
  for (size_t k = 0; k < every.size(); ++k)
    worst = std::max(worst, (every[k] - rest[k]).cwiseAbs().maxCoeff());
  std::printf("rest steps: %d of %d steps (%d without), largest difference %.3f mV\n", rest_steps,
              steps_rest, steps_every, worst);
  EXPECT_GT(rest_steps, 200); // at rest for more than 100 ms between the beats
  EXPECT_LT(steps_rest, 0.8 * steps_every);
  EXPECT_LT(worst, 0.2);
}

namespace {

// APD90 at x = 5 mm of a 10 mm TT2006 strand split into regions at x = 5 mm (left: `left`, right:
// `right`), optionally with a gKs factor on every node.
struct StrandApd {
  double left, right;
};
StrandApd strand_apd(const ep::IonicModel& left, const ep::IonicModel& right,
                     double gks_factor = 1.0) {
  const TetMesh m = make_box_mesh(10, 0.5, 0.5, 20, 1, 1);
  std::vector<ep::IonicRegion> regions(2);
  regions[0].model = &left, regions[1].model = &right;
  for (int i = 0; i < m.num_points(); ++i) regions[m.points(0, i) < 4.9 ? 0 : 1].nodes.push_back(i);
  for (auto& r : regions) r.scalings["gKs"] = std::vector<double>(r.nodes.size(), gks_factor);
  ep::MonodomainSettings s;
  s.dt_ms = 0.05;
  const Eigen::Matrix3d sigma = 0.13 * Eigen::Matrix3d::Identity();
  ep::MonodomainSolver solver(
      m, [&](int) { return sigma; }, regions, s);
  ep::Stimulus stim;
  stim.hi_mm = Eigen::Vector3d(1, 0.5, 0.5);
  solver.add_stimulus(stim);
  solver.advance_to(600);
  auto apd_at = [&](double x) {
    int best = 0;
    (m.points.row(0).array() - x).abs().minCoeff(&best);
    return solver.apd90_ms()(best);
  };
  return {apd_at(2.0), apd_at(8.0)};
}

} // namespace

TEST(Monodomain, IonicRegionsAndConductanceMaps) {
  const auto epi = ep::make_ionic_model("tt2006-epi"), mid = ep::make_ionic_model("tt2006-m");
  // M cells (a quarter of gKs) repolarise later than epicardial cells in the same strand, but
  // electrotonic coupling 3 mm from the border shrinks the dispersion of the isolated cells.
  const StrandApd mixed = strand_apd(*epi, *mid);
  ep::PacingProtocol single;
  single.stimulus_start_ms = 0;
  const double iso_epi =
      ep::action_potential_duration(ep::pace_rush_larsen(*epi, single, 0.05), 0, 1000, 0.9);
  const double iso_mid =
      ep::action_potential_duration(ep::pace_rush_larsen(*mid, single, 0.05), 0, 1000, 0.9);
  std::printf("APD90 epi region %.1f ms, M region %.1f ms (isolated cells %.1f, %.1f ms)\n",
              mixed.left, mixed.right, iso_epi, iso_mid);
  EXPECT_GT(mixed.right, mixed.left + 25);
  EXPECT_LT(mixed.right - mixed.left, iso_mid - iso_epi);
  // Halving gKs everywhere lengthens APD like it does in the isolated cell (within 5%).
  const StrandApd halved = strand_apd(*epi, *epi, 0.5);
  ep::PacingProtocol p;
  p.stimulus_start_ms = 0;
  std::vector<double> factors(epi->scalable_parameters().size(), 1.0);
  factors[3] = 0.5; // gKs
  const double cell = ep::action_potential_duration(
      ep::pace_rush_larsen(*epi, p, 0.05, {}, 1, factors), 0, 1000, 0.9);
  const double cell_ref =
      ep::action_potential_duration(ep::pace_rush_larsen(*epi, p, 0.05), 0, 1000, 0.9);
  std::printf("APD90 with gKs x 0.5: cell %.1f ms (unscaled %.1f), tissue %.1f ms\n", cell,
              cell_ref, halved.right);
  EXPECT_GT(cell, cell_ref + 5);
  EXPECT_NEAR(halved.right, cell, 0.05 * cell);
}

TEST(Monodomain, RegionsMustCoverEveryNodeOnce) {
  const TetMesh m = make_box_mesh(1, 1, 1, 1, 1, 1);
  const auto epi = ep::make_ionic_model("tt2006-epi");
  const auto sigma = [](int) -> Eigen::Matrix3d { return Eigen::Matrix3d::Identity(); };
  std::vector<ep::IonicRegion> gap = {{epi.get(), {0, 1, 2}, {}}};
  EXPECT_THROW(ep::MonodomainSolver(m, sigma, gap, {}), std::runtime_error);
  std::vector<ep::IonicRegion> overlap = {{epi.get(), {0, 1, 2, 3}, {}},
                                          {epi.get(), {3, 4, 5, 6, 7}, {}}};
  EXPECT_THROW(ep::MonodomainSolver(m, sigma, overlap, {}), std::runtime_error);
  std::vector<ep::IonicRegion> bad_name = {
      {epi.get(), {}, {{"gXYZ", std::vector<double>(8, 1.0)}}}};
  EXPECT_THROW(ep::MonodomainSolver(m, sigma, bad_name, {}), std::runtime_error);
}

TEST(TissueConductivity, TensorsFollowTheFibreAndSheetFields) {
  TetMesh m = make_box_mesh(1, 1, 1, 1, 1, 1);
  m.labels[2] = 5;
  Eigen::MatrixXd fibre(3, m.num_cells()), sheet(3, m.num_cells());
  for (int c = 0; c < m.num_cells(); ++c)
    fibre.col(c) = Eigen::Vector3d(0, 2, 0), sheet.col(c) = Eigen::Vector3d(0.3, 0.1, 0);
  m.cell_data["fibre"] = fibre;
  m.cell_data["sheet"] = sheet;
  const ep::OrthotropicConductivity base{0.3, 0.1, 0.05}, scar{0.01, 0.01, 0.01};
  const CellTensor sigma = ep::fibre_conductivity(m, {{5, scar}}, base);
  Eigen::Matrix3d expected =
      Eigen::Vector3d(0.1, 0.3, 0.05).asDiagonal(); // f = y, s = x, n = f x s = -z
  EXPECT_LT((sigma(0) - expected).norm(), 1e-14);
  EXPECT_LT((sigma(2) - 0.01 * Eigen::Matrix3d::Identity()).norm(), 1e-14);
  // Point fibres (averaged per cell), no sheets: transversely isotropic.
  m.cell_data.clear();
  m.point_data["fibre"] = Eigen::MatrixXd::Zero(3, m.num_points());
  m.point_data["fibre"].row(0).setOnes();
  m.point_data["fibre"](0, 0) = -1; // axial: a flipped vector is the same fibre
  const CellTensor t = ep::fibre_conductivity(m, {}, base);
  EXPECT_LT((t(0) - Eigen::Vector3d(0.3, 0.1, 0.1).asDiagonal().toDenseMatrix()).norm(), 1e-14);
  m.point_data.clear();
  EXPECT_THROW(ep::fibre_conductivity(m, {}, base), std::runtime_error);
}

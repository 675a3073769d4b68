// The electromechanical loop on a left ventricle: the Land et al. 2015 ellipsoid (problem 3's
// Guccione law and +90/-90 deg fibres) enlarged to a human cavity, TT2006 cells activated together,
// Land 2017 tension, and the closed-loop circulation with the LV as its finite-element chamber.
// Checked: blood is conserved (the loop's invariant with the FE-held volume), the FE cavity holds
// the 0D volume every step, the valves give the four phases in order with the volume constant
// while both are closed, the LV ejects, and no element inverts.
#include "core/error.hpp"
#include "ep/ionic_model.hpp"
#include "ep/land_2017.hpp"
#include "mechanics/land_benchmark.hpp"
#include "studies/electromechanics.hpp"
#include "tests/test_helpers.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <memory>

namespace beatfield {
namespace {

// The enlarged Land ellipsoid with TT2006 cells on its vertices, all stimulated at 20 ms, its
// LV coupled to the closed loop; the beat is built by the caller (one or several tension models).
struct EllipsoidLv {
  LandProblem lp = make_land_problem(3, 1, 1000);
  std::unique_ptr<SolidSolver> solid;
  TetMesh ep;
  std::unique_ptr<ep::IonicModel> cell;
  std::unique_ptr<ep::MonodomainSolver> monodomain;
  std::unique_ptr<ElectromechanicalMapping> mapping;
  mechanics::ClosedLoopCirculation loop;
  std::unique_ptr<mechanics::CavityCirculationCoupling> coupled;
  ElectromechanicsSettings settings;

  // `external_troponin`: the cells leave their troponin buffer to the tension model.
  explicit EllipsoidLv(const std::string& cell_id = "tt2006-epi", bool external_troponin = false)
      : cell(ep::make_ionic_model(cell_id)) {
    const double scale = 3.5; // endocardial radii 24.5 / 59.5 mm: about 107 mL unloaded
    lp.solid.mesh.points *= scale;
    const auto frame = lp.solid.frame;
    lp.solid.frame = [frame, scale](int c, const Eigen::Vector3d& X) {
      return frame(c, X / scale);
    };
    NewtonOptions newton;
    newton.absolute_tolerance = 1e-5, newton.relative_tolerance = 1e-6;
    newton.reuse_contraction = 0.05;
    newton.linear_solver = "umfpack-gmres", newton.max_krylov_iterations = 40;
    solid = std::make_unique<SolidSolver>(lp.solid, newton);
    NewmarkOptions newmark;
    newmark.gamma = 0.6, newmark.beta = 0.3025; // (gamma + 1/2)^2 / 4: damps the high frequencies
    solid->start_dynamics(newmark);

    // EP on the P2 mesh's vertices, fibres from the same frame.
    TetMesh vertices;
    vertices.points = lp.solid.mesh.points;
    vertices.cells = lp.solid.mesh.cells.topRows(4);
    vertices.labels = lp.solid.mesh.labels;
    std::vector<int> all(vertices.num_cells());
    for (int c = 0; c < vertices.num_cells(); ++c) all[c] = c;
    ep = submesh(vertices, all);
    Eigen::Matrix3Xd fibre(3, ep.num_points());
    for (int i = 0; i < ep.num_points(); ++i)
      fibre.col(i) = lp.solid.frame(0, ep.points.col(i)).col(0);
    ep.point_data["fibre"] = fibre;
    ep::MonodomainSettings ms;
    ms.dt_ms = cell_id.rfind("ord", 0) == 0 ? 0.02 : 0.05; // ORd: as in the heart
    monodomain = std::make_unique<ep::MonodomainSolver>(
        ep,
        [this, fibre](int c) {
          Eigen::Vector3d f = Eigen::Vector3d::Zero();
          for (int k = 0; k < 4; ++k) f += fibre.col(ep.cells(k, c));
          return ep::transversely_isotropic(f.normalized(), 0.2, 0.05);
        },
        std::vector<ep::IonicRegion>{{cell.get(), {}, {}, {}, external_troponin}}, ms);
    ep::Stimulus stimulus;
    stimulus.region = ep::Stimulus::Region::Nodes;
    for (int i = 0; i < ep.num_points(); ++i) stimulus.nodes.push_back(i);
    stimulus.start_ms = 20, stimulus.duration_ms = 1;
    monodomain->add_stimulus(stimulus);

    mapping = std::make_unique<ElectromechanicalMapping>(
        ep, lp.solid.mesh, solid->gauss_point_positions(), solid->gauss_points_per_cell());
    coupled = std::make_unique<mechanics::CavityCirculationCoupling>(
        *solid,
        std::vector<mechanics::FeChamber>{{mechanics::ClosedLoopCirculation::LV, lp.cavity, 0}},
        loop);
    settings.dt_ms = 2;
  }
};

TEST(Electromechanics, EllipsoidLvBeatsThroughThePhasesAndConservesBlood) {
  EllipsoidLv e;
  const auto tension = ep::make_tension_model("land2017");
  ElectromechanicalBeat beat(*e.monodomain, *tension, *e.mapping, *e.solid, *e.coupled, e.settings);
  const mechanics::ClosedLoopCirculation& loop = e.loop;
  SolidSolver& solid = *e.solid;
  mechanics::CavityCirculationCoupling& coupled = *e.coupled;

  const double blood0 = loop.blood_volume_mL(coupled.circulation_state().data());
  std::vector<mechanics::HemodynamicSample> samples{beat.sample()};
  double min_jacobian = 1, peak_tension = 0;
  while (beat.time_ms() < 460 - 1e-9) {
    const ElectromechanicalStep r = beat.step();
    ASSERT_TRUE(r.converged) << r.failure;
    samples.push_back(beat.sample());
    ASSERT_NEAR(coupled.fe_volume_mL(0), samples.back().volume_mL[1], 1e-3)
        << "t " << beat.time_ms();
    min_jacobian = std::min(min_jacobian, solid.min_jacobian().det_F);
    peak_tension = std::max(peak_tension, beat.tension_kPa().maxCoeff());
  }
  EXPECT_NEAR(loop.blood_volume_mL(coupled.circulation_state().data()), blood0, 1e-6 * blood0);
  EXPECT_GT(min_jacobian, 0.3);

  const mechanics::BeatMetrics m = mechanics::beat_metrics(samples);
  std::printf("LV EDV %.1f mL, ESV %.1f mL, EF %.1f%%, peak %.1f mmHg; aorta %.1f/%.1f mmHg; peak "
              "tension %.1f kPa; min det F %.3f\n",
              m.lv_edv_ml, m.lv_esv_ml, 100 * m.lv_ef, m.lv_peak_mmhg, m.aortic_sys_mmhg,
              m.aortic_dia_mmhg, peak_tension, min_jacobian);
  // The left heart's phases after the stimulus, in order.
  const std::vector<mechanics::CardiacPhase> phases = mechanics::cardiac_phases(samples);
  std::vector<mechanics::CardiacPhase> sequence;
  for (size_t k = 0; k < phases.size(); ++k)
    if (samples[k].t_ms > 20 && (sequence.empty() || sequence.back() != phases[k]))
      sequence.push_back(phases[k]);
  using P = mechanics::CardiacPhase;
  const std::vector<P> expected = {P::IsovolumicContraction, P::Ejection, P::IsovolumicRelaxation,
                                   P::Filling};
  ASSERT_GE(sequence.size(), expected.size());
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), sequence.end() - expected.size()))
      << "phases: " << sequence.size();
  // With both valves closed the cavity volume stays put (what leaks through the closed valves'
  // 75,000 mmHg s/mL over a few hundred ms is far below 0.5 mL).
  for (size_t k = 1; k < samples.size(); ++k)
    if (phases[k] == P::IsovolumicContraction && phases[k - 1] == P::IsovolumicContraction)
      EXPECT_NEAR(samples[k].volume_mL[1], samples[k - 1].volume_mL[1], 0.05) << samples[k].t_ms;
  // It ejects into the aorta: the LV's peak pressure above the aortic diastolic pressure, a stroke
  // volume of at least 15% of the end-diastolic volume.
  EXPECT_GT(m.lv_peak_mmhg, m.aortic_dia_mmhg + 5);
  EXPECT_GT(m.lv_ef, 0.15);
}

// Land's velocity dependence taken implicitly (the distortions' response to the step's own
// stretch change inside the Newton): 2 ms steps follow 1 ms steps through isovolumic
// contraction and the start of ejection within 1 mL (first order in the step: the bridges
// answer the distortions a step late), while the volumes without the velocity dependence lie
// several mL away: shortening against the crossbridges' short-range stiffness is slower.
TEST(Electromechanics, ImplicitVelocityDependenceConvergesWithTheStep) {
  using Rate = ElectromechanicsSettings::StretchRate;
  const auto tension = ep::make_tension_model("land2017");
  auto volumes = [&](Rate rate, double dt_ms) {
    EllipsoidLv e;
    e.settings.stretch_rate = rate, e.settings.dt_ms = dt_ms;
    ElectromechanicalBeat beat(*e.monodomain, *tension, *e.mapping, *e.solid, *e.coupled,
                               e.settings);
    std::vector<double> v; // every 2 ms
    while (beat.time_ms() < 160 - 1e-9) {
      const ElectromechanicalStep r = beat.step();
      if (!r.converged) throw Error(r.failure);
      if (std::fmod(beat.time_ms() + 1e-6, 2.0) < 1e-3) v.push_back(beat.sample().volume_mL[1]);
    }
    return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())).eval();
  };
  const Eigen::VectorXd fine = volumes(Rate::implicit, 1), coarse = volumes(Rate::implicit, 2),
                        none = volumes(Rate::zero, 2);
  const double step_error = (coarse - fine).cwiseAbs().maxCoeff(),
               without = (none - fine).cwiseAbs().maxCoeff();
  std::printf("implicit 2 ms against 1 ms: %.3f mL at most; without the velocity dependence %.3f "
              "mL\n",
              step_error, without);
  EXPECT_LT(step_error, 1.0);
  EXPECT_GT(without, 5 * step_error);
}

// Tension models by region: the same model in two regions (odd and even EP nodes) gives the
// beat of one model everywhere, step by step, to round-off (the threaded sums of the assembly may
// add in another order); a node given another node's Ca_i, stretch or tension would differ by kPa.
TEST(Electromechanics, TensionRegionsReproduceOneModelEverywhere) {
  EllipsoidLv one, split;
  const auto land = ep::make_tension_model("land2017");
  ElectromechanicalBeat a(*one.monodomain, *land, *one.mapping, *one.solid, *one.coupled,
                          one.settings);
  std::vector<ElectromechanicalBeat::TensionRegion> regions = {{land.get(), {}}, {land.get(), {}}};
  for (int i = 0; i < split.ep.num_points(); ++i) regions[i % 2].nodes.push_back(i);
  ElectromechanicalBeat b(*split.monodomain, std::move(regions), *split.mapping, *split.solid,
                          *split.coupled, split.settings);
  double peak = 0;
  while (a.time_ms() < 60 - 1e-9) {
    ASSERT_TRUE(a.step().converged);
    ASSERT_TRUE(b.step().converged);
    ASSERT_LT((a.tension_kPa() - b.tension_kPa()).cwiseAbs().maxCoeff(), 1e-6) << a.time_ms();
    ASSERT_NEAR(a.sample().volume_mL[1], b.sample().volume_mL[1], 1e-9) << a.time_ms();
    peak = std::max(peak, a.tension_kPa().maxCoeff());
  }
  EXPECT_GT(peak, 1.0); // the comparison covers a rising tension
  // A node in no region, or in two, is an error.
  std::vector<ElectromechanicalBeat::TensionRegion> gap = {{land.get(), {0}}};
  EXPECT_THROW(ElectromechanicalBeat(*split.monodomain, gap, *split.mapping, *split.solid,
                                     *split.coupled, split.settings),
               Error);
}

TEST(Electromechanics, StrongCouplingWithOHaraRudysTroponinAffinityKeepsItsCalcium) {
  // ORd cells, all stimulated at 20 ms. Weakly coupled, their troponin is ORd's rapid buffer;
  // strongly coupled, it is Land's binding, here given ORd's affinity (Hill 1, 0.5 uM, no length
  // dependence) and made fast (5 /ms): the calcium must then stay ORd's own at every node while
  // the tension differs. Left: the binding's lag and one EP step (0.02 ms) of delay: 1% of the
  // rising calcium at most (measured 0.3%).
  EllipsoidLv weak("ord-endo"), strong("ord-endo", true);
  ep::Land2017Params fast;
  fast.ca50_uM = 0.5, fast.n_trpn = 1, fast.k_trpn_per_ms = 5, fast.beta1 = 0;
  const ep::Land2017 land, land_fast(fast);
  ElectromechanicalBeat a(*weak.monodomain, land, *weak.mapping, *weak.solid, *weak.coupled,
                          weak.settings);
  ElectromechanicalBeat b(*strong.monodomain, land_fast, *strong.mapping, *strong.solid,
                          *strong.coupled, strong.settings);
  const double rest = weak.monodomain->calcium_mM().maxCoeff();
  double worst = 0, peak = 0;
  while (a.time_ms() < 60 - 1e-9) {
    ASSERT_TRUE(a.step().converged);
    ASSERT_TRUE(b.step().converged);
    const Eigen::VectorXd ca_a = weak.monodomain->calcium_mM(),
                          ca_b = strong.monodomain->calcium_mM();
    worst = std::max(worst, (ca_a - ca_b).cwiseAbs().maxCoeff());
    peak = std::max(peak, ca_a.maxCoeff());
  }
  std::printf("strong vs weak coupling, ORd affinity: Ca_i differs by %.2e of a %.3e mM peak\n",
              worst, peak);
  EXPECT_GT(peak, 1.5 * rest); // the comparison covers the transient's rise
  EXPECT_LT(worst, 0.01 * peak);
  // Land's own troponin binds less: a higher transient. A tension model without troponin
  // cannot take the cells' buffer over.
  EllipsoidLv own("ord-endo", true);
  ElectromechanicalBeat c(*own.monodomain, land, *own.mapping, *own.solid, *own.coupled,
                          own.settings);
  while (c.time_ms() < 60 - 1e-9) ASSERT_TRUE(c.step().converged);
  EXPECT_GT(own.monodomain->calcium_mM().maxCoeff(),
            1.1 * weak.monodomain->calcium_mM().maxCoeff());
  const auto rice = ep::make_tension_model("rice2008");
  EXPECT_THROW(ElectromechanicalBeat(*own.monodomain, *rice, *own.mapping, *own.solid, *own.coupled,
                                     own.settings),
               Error);
}

// A tension model that keeps the fibre stretch and rate of its last step (what the beat gave it)
// and counts its steps.
class InputRecorder : public ep::TensionModel {
public:
  explicit InputRecorder(const ep::TensionModel& inner) : inner_(inner) {}
  std::string id() const override { return inner_.id(); }
  std::vector<std::string> state_names() const override { return inner_.state_names(); }
  std::vector<double> initial_state() const override { return inner_.initial_state(); }
  int troponin_index() const override { return inner_.troponin_index(); }
  void step(int n, double dt_ms, const double* cai_mM, const double* stretch, const double* rate,
            double* states, double* tension_kPa) const override {
    ++steps;
    stretch_.assign(stretch, stretch + n), rate_.assign(rate, rate + n);
    inner_.step(n, dt_ms, cai_mM, stretch, rate, states, tension_kPa);
  }
  double tension_kPa(const double* y, double stretch) const override {
    return inner_.tension_kPa(y, stretch);
  }
  void rhs(const double* y, double cai_mM, double stretch, double rate,
           double* dydt) const override {
    inner_.rhs(y, cai_mM, stretch, rate, dydt);
  }
  Eigen::VectorXd stretch() const {
    return Eigen::Map<const Eigen::VectorXd>(stretch_.data(), stretch_.size());
  }
  Eigen::VectorXd rate() const {
    return Eigen::Map<const Eigen::VectorXd>(rate_.data(), rate_.size());
  }
  mutable int steps = 0;

private:
  const ep::TensionModel& inner_;
  mutable std::vector<double> stretch_, rate_;
};

TEST(Electromechanics, TensionModelsSeeTheStretchOfAReferenceAboveSlack) {
  // With the reference at 1.1 times the slack length the tension model gets the solid's fibre
  // stretch and rate times 1.1 at every node and step, and Land's length-dependent activation
  // (h(1.1) = 1.23, Ca50 24% lower) gives a stronger contraction than from a slack reference.
  EllipsoidLv slack, stretched;
  stretched.settings.reference_stretch = 1.1;
  const auto land = ep::make_tension_model("land2017");
  const InputRecorder seen_slack(*land), seen(*land);
  ElectromechanicalBeat a(*slack.monodomain, seen_slack, *slack.mapping, *slack.solid,
                          *slack.coupled, slack.settings);
  ElectromechanicalBeat b(*stretched.monodomain, seen, *stretched.mapping, *stretched.solid,
                          *stretched.coupled, stretched.settings);
  double moved = 0;
  while (a.time_ms() < 60 - 1e-9) {
    ASSERT_TRUE(a.step().converged);
    ASSERT_TRUE(b.step().converged);
    // The last sub-step's inputs are the kinematics at the step's start, which fibre_stretch()
    // still holds.
    ASSERT_LT((seen.stretch() - 1.1 * b.fibre_stretch()).cwiseAbs().maxCoeff(), 1e-14);
    ASSERT_LT((seen.rate() - 1.1 * b.fibre_stretch_rate()).cwiseAbs().maxCoeff(), 1e-14);
    ASSERT_LT((seen_slack.stretch() - a.fibre_stretch()).cwiseAbs().maxCoeff(), 1e-14);
    moved = std::max(moved, (b.fibre_stretch().array() - 1).abs().maxCoeff());
  }
  EXPECT_GT(moved, 0.01); // the checks cover a deforming wall
  const double ratio = b.tension_kPa().maxCoeff() / a.tension_kPa().maxCoeff();
  const double ejected_a = slack.coupled->fe_volume_mL(0),
               ejected_b = stretched.coupled->fe_volume_mL(0);
  std::printf(
      "reference stretch 1.1 against 1: peak tension x%.2f at 60 ms, LV %.2f against %.2f mL\n",
      ratio, ejected_b, ejected_a);
  EXPECT_GT(ratio, 1.23); // h alone; the lower Ca50 adds to it while the calcium rises
  EXPECT_LT(ejected_b, ejected_a);
}

TEST(Electromechanics, TensionOnItsOwnStepFollowsTheTensionOfEveryEpStep) {
  // ORd cells strongly coupled to Land 2017 (as the heart), all stimulated at 20 ms: the tension
  // models stepped every 0.25 ms on the mean calcium of the 12.5 EP steps (0.02 ms) within,
  // against after every EP step, over the twitch's steep rise. What is left is the strong
  // coupling's lag (the cells take the troponin's uptake of the last tension step, not of the
  // last EP step; Land's binding runs at up to 1 /ms): measured 0.96% of the tension's peak and
  // 0.39% of the calcium's, bound at twice that. Ten times the step, capped at the 2 ms coupling
  // step, leaves that bound (measured 4.5% and 4.0%).
  const auto land = ep::make_tension_model("land2017");
  auto run = [&](double tension_dt_ms, double& tension_error, double& calcium_error) {
    EllipsoidLv every("ord-endo", true), own("ord-endo", true);
    own.settings.tension_dt_ms = tension_dt_ms;
    const InputRecorder counted(*land);
    ElectromechanicalBeat a(*every.monodomain, *land, *every.mapping, *every.solid, *every.coupled,
                            every.settings);
    ElectromechanicalBeat b(*own.monodomain, counted, *own.mapping, *own.solid, *own.coupled,
                            own.settings);
    counted.steps = 0; // the troponin's steady state at the start took steps of its own
    double peak_tension = 0, peak_calcium = 0;
    tension_error = calcium_error = 0;
    while (a.time_ms() < 60 - 1e-9) {
      EXPECT_TRUE(a.step().converged);
      EXPECT_TRUE(b.step().converged);
      peak_tension = std::max(peak_tension, a.tension_kPa().maxCoeff());
      peak_calcium = std::max(peak_calcium, every.monodomain->calcium_mM().maxCoeff());
      tension_error =
          std::max(tension_error, (a.tension_kPa() - b.tension_kPa()).cwiseAbs().maxCoeff());
      calcium_error = std::max(
          calcium_error,
          (every.monodomain->calcium_mM() - own.monodomain->calcium_mM()).cwiseAbs().maxCoeff());
    }
    EXPECT_GT(peak_tension, 0.5); // the comparison covers the rise of the twitch
    tension_error /= peak_tension, calcium_error /= peak_calcium;
    return counted.steps;
  };
  double tension_error, calcium_error, coarse_tension, coarse_calcium;
  EXPECT_EQ(run(0.25, tension_error, calcium_error), 240); // 60 ms in steps of 0.25 ms
  std::printf("tension every 0.25 ms against every EP step: tension %.2e, Ca_i %.2e of the peak\n",
              tension_error, calcium_error);
  EXPECT_LT(tension_error, 2e-2);
  EXPECT_LT(calcium_error, 8e-3);
  run(2.5, coarse_tension, coarse_calcium); // capped at the 2 ms coupling step
  std::printf("tension every 2 ms: tension %.2e, Ca_i %.2e of the peak\n", coarse_tension,
              coarse_calcium);
  EXPECT_GT(coarse_tension, 2e-2);
  EXPECT_GT(coarse_calcium, 8e-3);
}

TEST(Electromechanics, ARestartFromTheSavedStateRepeatsTheUninterruptedBeat) {
  // Saved while the tension rises (cells stimulated at 20 ms), written to HDF5 and read into a
  // second, newly built beat: the steps after it match the first beat's within what the Newton
  // tolerance (1e-5 mN) allows, since the first beat's GMRES is preconditioned by a factorization
  // of an earlier step and the second's by a fresh one (measured: 1e-8 kPa, 1e-9 mm). State left
  // out of the file (a tension model's, the EP cells', the Newmark velocity) differs by far more.
  EllipsoidLv one, two;
  const auto land = ep::make_tension_model("land2017");
  ElectromechanicalBeat a(*one.monodomain, *land, *one.mapping, *one.solid, *one.coupled,
                          one.settings);
  ElectromechanicalBeat b(*two.monodomain, *land, *two.mapping, *two.solid, *two.coupled,
                          two.settings);
  while (a.time_ms() < 40 - 1e-9) ASSERT_TRUE(a.step().converged);
  const auto file = test::temp_dir("restart") / "checkpoint.h5";
  io::StateArrays saved;
  a.save_state(saved);
  saved.write(file);
  b.load_state(io::StateArrays::read(file));
  ASSERT_EQ(b.time_ms(), 40);
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(a.step().converged);
    ASSERT_TRUE(b.step().converged);
  }
  EXPECT_GT(a.tension_kPa().maxCoeff(), 1.0);
  EXPECT_LT((a.tension_kPa() - b.tension_kPa()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((one.monodomain->potential_mV() - two.monodomain->potential_mV()).cwiseAbs().maxCoeff(),
            1e-9);
  EXPECT_LT((one.solid->displacement() - two.solid->displacement()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(a.sample().volume_mL[1], b.sample().volume_mL[1], 1e-6);
  EXPECT_NEAR(a.sample().aortic_mmHg, b.sample().aortic_mmHg, 1e-6);
  // The EP and mechanics clocks sum different steps, so after beats a checkpoint has them apart
  // by their rounding (over 1e-9 ms at 3,400 ms): loaded; a tenth of an EP step apart: refused.
  saved.put("mechanics.t_ms", 40 + 3e-8);
  saved.write(file);
  EXPECT_NO_THROW(b.load_state(io::StateArrays::read(file)));
  saved.put("mechanics.t_ms", 40.005);
  saved.write(file);
  EXPECT_THROW(b.load_state(io::StateArrays::read(file)), Error);
  // A state file of another model names the array that does not fit.
  io::StateArrays other;
  other.put("ep.t_ms", 0.0);
  other.put("ep.vm_mV", std::vector<double>(3, -85.0));
  other.write(file);
  try {
    b.load_state(io::StateArrays::read(file));
    FAIL() << "a state of 3 nodes was loaded";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'ep.vm_mV'"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace beatfield

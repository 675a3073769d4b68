// Static variants of a dynamic beat. Their frames come from the LV volume curve (end-diastasis
// before atrial contraction, end-diastole the volume maximum before ejection, end-systole its
// minimum). On the built-in model a synthetic dynamic run (a deforming heart and a moving Vm
// front, the leads of every frame from the moved conductor) is written to disk the way the dynamic
// `beat` writes it; each static variant, evaluated for every frame on its own fixed geometry,
// must reproduce the dynamic leads at its own frame time and differ from them elsewhere.
#include "core/error.hpp"
#include "core/io/xdmf.hpp"
#include "core/run_folder.hpp"
#include "data/model_labels.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/leads.hpp"
#include "studies/conductor_motion.hpp"
#include "studies/heart_mechanics.hpp"
#include "studies/static_variants.hpp"
#include "studies/static_vs_dynamic.hpp"
#include "studies/study_schema.hpp"
#include "test_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>

namespace beatfield {
namespace {

VolumeCurve curve_with_phases() {
  VolumeCurve c;
  for (int t = 0; t <= 100; ++t) {
    c.t_ms.push_back(t);
    const char* p = t < 5    ? "filling"
                    : t < 20 ? "atrial_contraction"
                    : t < 30 ? "isovolumic_contraction"
                    : t < 60 ? "ejection"
                    : t < 70 ? "isovolumic_relaxation"
                             : "filling";
    c.phase.push_back(p);
    c.lv_ml.push_back(100 + 30 * std::exp(-std::pow((t - 21) / 8.0, 2)) -
                      60 * std::exp(-std::pow((t - 58) / 10.0, 2)));
  }
  return c;
}

TEST(StaticVariants, FramesComeFromTheVolumeCurveOrFromGivenTimes) {
  const VolumeCurve c = curve_with_phases();
  std::vector<double> heart_ms;
  for (int t = 0; t <= 100; t += 5) heart_ms.push_back(t);
  const double none = std::nan("");
  const auto f = variant_frames(c, heart_ms, {none, none, none});
  ASSERT_EQ(f.size(), 3u);
  // End-diastasis: t = 4 ms (last filling sample) -> frame 5 ms; end-diastole: the maximum at
  // 21 ms -> 20 ms; end-systole: the minimum near 58 ms -> 60 ms.
  EXPECT_EQ(f[0].name, "enddiastatic");
  EXPECT_DOUBLE_EQ(f[0].t_ms, 5);
  EXPECT_DOUBLE_EQ(f[1].t_ms, 20);
  EXPECT_DOUBLE_EQ(f[2].t_ms, 60);
  EXPECT_EQ(f[2].heart_frame, 12);
  const auto g = variant_frames(c, heart_ms, {0, none, 77});
  EXPECT_DOUBLE_EQ(g[0].t_ms, 0);
  EXPECT_DOUBLE_EQ(g[1].t_ms, 20);
  EXPECT_DOUBLE_EQ(g[2].t_ms, 75);
  VolumeCurve flat = c;
  for (auto& p : flat.phase)
    if (p == "ejection") p = "isovolumic_contraction";
  EXPECT_THROW(variant_frames(flat, heart_ms, {none, none, none}), Error);
}

TEST(StaticVariants, EachVariantReproducesTheDynamicLeadsAtItsOwnFrame) {
  const data::HeartModel& model = test::coarse_model();
  const Config cfg = Config::resolve(study_schema(), "", {});
  const BidomainConductivity sigma = bidomain_from_monodomain(0.5, 0.3);
  const HeartSolid solid = heart_solid(model);
  const ElectromechanicalMapping mapping(model.ep, solid.problem.mesh, Eigen::Matrix3Xd(3, 0), 0);
  const ConductorMotionMap motion(model, mapping, solid.problem.mesh, true);
  const auto dir = test::temp_dir("static_variants");

  // Three frames 5 ms apart: the heart contracts by up to 3% about its centre and shears (so the
  // fibres turn), while a depolarisation front climbs from the apex.
  const TetMesh& mesh = solid.problem.mesh;
  const Eigen::Vector3d centre = mesh.points.rowwise().mean();
  const int frames = 3;
  std::vector<Eigen::Matrix3Xd> u(frames);
  std::vector<Eigen::VectorXd> vm(frames);
  for (int k = 0; k < frames; ++k) {
    const double s = 0.5 * k;
    u[k] = Eigen::Matrix3Xd(3, mesh.num_points());
    for (int i = 0; i < mesh.num_points(); ++i) {
      const Eigen::Vector3d r = mesh.points.col(i) - centre;
      u[k].col(i) = s * (-0.03 * r + Eigen::Vector3d(0.01 * r.z(), 0, 0));
    }
    vm[k].resize(model.ep.num_points());
    for (int i = 0; i < vm[k].size(); ++i)
      vm[k][i] = model.ep.points(2, i) < model.apex_mm.z() + 20 + 15 * k ? 20 : -85;
  }
  MovingTorsoForward forward(model, cfg, sigma);
  Eigen::MatrixXd dynamic(frames, 12);
  {
    io::XdmfWriter heart(dir / "heart.xdmf", mesh, true),
        series(dir / "vm_frames.xdmf", model.ep, false);
    for (int k = 0; k < frames; ++k) {
      forward.move(motion.motion(u[k]));
      dynamic.row(k) = ecg::twelve_leads(forward.solve(vm[k]).electrodes_mV).transpose();
      const Eigen::Matrix3Xd x = mesh.points + u[k];
      heart.write_frame(5.0 * k, {{"displacement_mm", u[k]}}, {}, &x);
      series.write_frame(5.0 * k, {{"vm_mV", vm[k].transpose()}});
    }
  }
  const io::XdmfReader heart(dir / "heart.xdmf"), series(dir / "vm_frames.xdmf");
  const double scale = dynamic.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.1);
  for (int f = 0; f < frames; ++f) {
    const VariantFrame frame{"frame" + std::to_string(f), heart.times()[f], f};
    forward.move(motion.motion(heart.field(f, "displacement_mm")));
    const StaticVariant s = evaluate_static_variant(forward, series, frame);
    ASSERT_EQ(s.leads.num_samples(), frames);
    EXPECT_EQ(s.bspm_mV.cols(), frames);
    for (int k = 0; k < frames; ++k) {
      const double diff = (s.leads.mV.row(k) - dynamic.row(k)).cwiseAbs().maxCoeff();
      std::printf("static at %d ms, Vm of %d ms: leads differ by %.2e of the largest\n", 5 * f,
                  5 * k, diff / scale);
      // Same geometry, same Vm: equal but for the dynamic frames' CG on a kept factor (to 1e-9
      // of the potential's energy norm; the variant factorizes its own) and for the few tets of
      // the layer that flips mended on the way there and back (2 here; 5e-9 when written).
      if (k == f) EXPECT_LT(diff, 1e-7 * scale);
      // A heart 1.5% smaller and sheared moves the electrodes' potentials by a percent or more.
      if (k != f) EXPECT_GT(diff, 1e-3 * scale);
    }
  }
}

} // namespace
} // namespace beatfield

namespace beatfield {
namespace {

// 0 below 0, 1 above w, smooth (C1) in between.
double smoothstep(double x, double w) {
  const double s = std::clamp(x / w, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

// A synthetic dynamic run folder as the dynamic `beat` writes it, 0-520 ms every 2 ms: atria
// activated from their top at 2 mm/ms (APD 25 ms), ventricles from 120 ms apex to base and endo
// to epi (APD 300 ms shortening toward the base), all at rest again before the PR segment ends so
// every configuration's baseline is 0. The heart keeps its reference geometry until 150 ms,
// contracts by 1.5% until 240 ms and by 3% with a shear after, so the end-diastatic and
// end-diastolic frames (0 and 140 ms) are the dynamic geometry of the P wave and the end-systolic
// one (340 ms) that of the whole T wave.
void write_synthetic_dynamic_run(const std::filesystem::path& dir, const data::HeartModel& model,
                                 const Config& cfg) {
  const HeartSolid solid = heart_solid(model, heart_tissue(cfg));
  const ElectromechanicalMapping mapping(model.ep, solid.problem.mesh, Eigen::Matrix3Xd(3, 0), 0);
  // The study moves its static conductors the way the settings say; so does this run.
  const ConductorMotionMap motion(model, mapping, solid.problem.mesh,
                                  cfg.get_string("forward.passive_tissue_motion") == "solid");
  const TetMesh& mesh = solid.problem.mesh;
  const Eigen::Vector3d centre = mesh.points.rowwise().mean();
  auto displacement = [&](double t) {
    const double s = t < 150 ? 0 : t < 240 ? 0.5 : 1;
    Eigen::Matrix3Xd u(3, mesh.num_points());
    for (int i = 0; i < mesh.num_points(); ++i) {
      const Eigen::Vector3d r = mesh.points.col(i) - centre;
      u.col(i) = s * (-0.03 * r + Eigen::Vector3d(0.01 * r.z(), 0, 0));
    }
    return u;
  };
  const TetMesh& ep = model.ep;
  const Eigen::RowVectorXd& chamber = ep.point_data.at("chamber").row(0);
  const Eigen::RowVectorXd& ab = ep.point_data.at("apicobasal").row(0);
  const Eigen::RowVectorXd& tm = ep.point_data.at("transmural").row(0);
  int top = -1;
  for (int i = 0; i < ep.num_points(); ++i)
    if (chamber[i] >= 3 && (top < 0 || ep.points(2, i) > ep.points(2, top))) top = i;
  auto vm_at = [&](double t) {
    Eigen::VectorXd vm(ep.num_points());
    for (int i = 0; i < vm.size(); ++i) {
      const bool atrial = chamber[i] >= 3;
      const double tau = atrial ? 5 + (ep.points.col(i) - ep.points.col(top)).norm() / 2
                                : 120 + 50 * ab[i] + 15 * tm[i];
      const double apd = atrial ? 25 : 300 - 40 * ab[i];
      vm[i] = -85 + 110 * smoothstep(t - tau, 2) * (1 - smoothstep(t - tau - apd, atrial ? 4 : 10));
    }
    return vm;
  };

  MovingTorsoForward forward(model, cfg, bidomain_from_monodomain(0.5, 0.3),
                             bidomain_from_monodomain(0.6, 0.3));
  const SurfaceMesh& body = forward.body_surface();
  io::XdmfWriter heart(dir / "heart.xdmf", mesh, true),
      vm_frames(dir / "vm_frames.xdmf", ep, false),
      bspm(dir / "bspm.xdmf", body.points, body.triangles, body.labels, false);
  ecg::EcgRecord leads;
  leads.fs_hz = 500;
  leads.leads.assign(ecg::kTwelveLeads.begin(), ecg::kTwelveLeads.end());
  leads.mV.resize(261, 12);
  std::ofstream curve(dir / "circulation.csv");
  curve << "t_ms,v_lv_ml,phase\n";
  double moved_to = -1;
  for (int k = 0; k < 261; ++k) {
    const double t = 2.0 * k;
    const Eigen::Matrix3Xd u = displacement(t);
    const double s = t < 150 ? 0 : t < 240 ? 0.5 : 1;
    if (s != moved_to) {
      forward.move(motion.motion(u));
      moved_to = s;
    }
    const Eigen::VectorXd vm = vm_at(t);
    const TorsoForward::Frame f = forward.solve(vm);
    leads.mV.row(k) = ecg::twelve_leads(f.electrodes_mV).transpose();
    bspm.write_frame(t, {{"phi_mV", f.bspm_mV.transpose()}});
    vm_frames.write_frame(t, {{"vm_mV", vm.transpose()}});
    if (k % 5 == 0) {
      const Eigen::Matrix3Xd x = mesh.points + u;
      heart.write_frame(t, {{"displacement_mm", u}}, {}, &x);
    }
    const double v = t <= 140   ? 120 + 10 * t / 140
                     : t < 160  ? 130
                     : t <= 340 ? 130 - 70 * (t - 160) / 180
                     : t < 400  ? 60
                                : 60 + (t - 400) / 2;
    const char* phase = t < 130   ? "atrial_contraction"
                        : t < 160 ? "isovolumic_contraction"
                        : t < 340 ? "ejection"
                        : t < 400 ? "isovolumic_relaxation"
                                  : "filling";
    curve << t << ',' << v << ',' << phase << '\n';
  }
  ecg::write_ecg_csv(dir / "leads.csv", leads);
  test::write_text(dir / "metrics.json", "{\"forward_sigma_m_ventricles_along_S_per_m\": 0.5, "
                                         "\"forward_sigma_m_ventricles_across_S_per_m\": 0.3, "
                                         "\"forward_sigma_m_atria_along_S_per_m\": 0.6, "
                                         "\"forward_sigma_m_atria_across_S_per_m\": 0.3}");
}

TEST(StaticVsDynamic, StudyOnASyntheticDynamicRunComparesEachWaveWithItsOwnGeometry) {
  const data::HeartModel& model = test::coarse_model();
  const auto dir = test::temp_dir("static_vs_dynamic");
  const Config cfg = Config::resolve(
      study_schema(), "",
      // The pre-22-December threshold: at the default 0.3 deg this test took 453 s in CI
      // against 77 s (not yet understood; suspect: flatter carried layers after the synthetic
      // run's two sudden moves, and the kept-factor solves on them).
      {"model.preset=coarse", std::string("model.cache_dir=") + BEATFIELD_TEST_CACHE,
       "forward.layer_min_dihedral_deg=1"});
  std::filesystem::create_directories(dir / "dynamic");
  write_synthetic_dynamic_run(dir / "dynamic", model, cfg);
  {
    RunFolder run("study-static-vs-dynamic", dir / "study", {});
    run_static_vs_dynamic(cfg, run, true, dir / "dynamic");
    run.finish("completed");
  }
  const auto out = dir / "study";
  for (const char* f :
       {"static_vs_dynamic.md", "wave_amplitudes.csv", "wave_ends.csv", "rms_difference.csv",
        "overlay_p.png", "overlay_qrs.png", "overlay_t.png", "wave_amplitudes.png",
        "bspm_t_amplitude_dynamic.png", "bspm_t_difference_enddiastatic.png",
        "bspm_t_difference_endsystolic.png", "leads_enddiastolic.csv", "ecg_static_vs_dynamic.png"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const nlohmann::json m = nlohmann::json::parse(test::read_text(out / "metrics.json"));
  EXPECT_DOUBLE_EQ(m["frame_enddiastatic_ms"].get<double>(), 0);
  EXPECT_DOUBLE_EQ(m["frame_enddiastolic_ms"].get<double>(), 140);
  EXPECT_DOUBLE_EQ(m["frame_endsystolic_ms"].get<double>(), 340);
  // mV: the dynamic leads went through leads.csv with 9 significant digits.
  auto csv = [](double mv) { return 2e-9 * std::max(1.0, std::abs(mv)); };
  // The run moves its heart with harmonic extensions factorized at earlier frames, the variant
  // with its own; the extension passes that hold the fat off the sac make the moved geometry
  // depend on their round-off (both solved directly), the run's frames on a carried layer are
  // solved by CG on a kept factor (to 1e-9 of the energy norm; the variant factorizes its own),
  // and a layer carried there and back may differ by the few tets that flips mended: 1e-7 of the
  // value besides (measured: 1.2e-8 in V3 with the flips, 2.1e-9 in V4 before them).
  auto cg = [&csv](double mv) { return csv(mv) + 1e-7 * std::abs(mv); };
  double t_change = 0;
  for (const std::string& lead : ecg::kTwelveLeads) {
    for (const char* w : {"p", "qrs", "t"})
      for (const char* v : {"dynamic", "enddiastatic", "enddiastolic", "endsystolic"})
        ASSERT_TRUE(m.contains(std::string(w) + "_amp_" + lead + "_" + v + "_mv"))
            << w << ' ' << lead << ' ' << v;
    const double t_dyn = m["t_amp_" + lead + "_dynamic_mv"].get<double>();
    const double t_es = m["t_amp_" + lead + "_endsystolic_mv"].get<double>();
    // The end-systolic geometry is the dynamic one for the whole T wave, the end-diastatic one
    // for the whole P wave: equal up to the 9 decimals (mV) of the dynamic run's leads.csv (and
    // the round-off above at end-systole).
    EXPECT_NEAR(t_es, t_dyn, cg(t_dyn)) << lead;
    EXPECT_NEAR(m["t_amp_" + lead + "_endsystolic_pct"].get<double>(), 0,
                100 * cg(t_dyn) / std::abs(t_dyn))
        << lead;
    const double p_dyn = m["p_amp_" + lead + "_dynamic_mv"].get<double>();
    EXPECT_NEAR(m["p_amp_" + lead + "_enddiastatic_mv"].get<double>(), p_dyn, csv(p_dyn));
    EXPECT_NEAR(m["p_amp_" + lead + "_enddiastolic_mv"].get<double>(), p_dyn, csv(p_dyn));
    if (m["t_end_" + lead + "_dynamic_ms"].is_number())
      EXPECT_NEAR(m["t_end_" + lead + "_endsystolic_ms"].get<double>(),
                  m["t_end_" + lead + "_dynamic_ms"].get<double>(), 1e-4);
    EXPECT_NEAR(m["rms_t_" + lead + "_endsystolic_mv"].get<double>(), 0, cg(t_dyn));
    t_change = std::max(t_change, std::abs(m["t_amp_" + lead + "_enddiastatic_pct"].get<double>()));
  }
  // The T wave on the uncontracted heart differs from the one on the contracted heart.
  std::printf("largest T-amplitude change of the end-diastatic geometry: %.2f%%\n", t_change);
  EXPECT_GT(t_change, 1.0);
}

} // namespace
} // namespace beatfield

namespace beatfield {
namespace {

TEST(ConductorMotion, ValvesAndFatFollowTheSolidsOwnDisplacement) {
  // A linear displacement of the solid, which its P2 shape functions reproduce exactly: the
  // conductor's valve-plane and fat nodes inside the solid must take it to round-off (before,
  // they followed a harmonic extension of the myocardium's motion); those just outside the solid
  // (the meshes discretise the curved surfaces differently) take it at the nearest point, wrong
  // by at most |A| times the 3 mm search distance (measured on the coarse model: 13,522 of 13,539
  // nodes from the solid, 6,745 exact, the worst 0.11 mm off).
  const data::HeartModel& model = test::coarse_model();
  const HeartSolid solid = heart_solid(model);
  const ElectromechanicalMapping mapping(model.ep, solid.problem.mesh, Eigen::Matrix3Xd(3, 0), 0);
  const ConductorMotionMap motion(model, mapping, solid.problem.mesh, true);
  Eigen::Matrix3d A;
  A << -0.03, 0.01, 0.0, 0.0, -0.02, 0.015, 0.005, 0.0, 0.04;
  const Eigen::Vector3d b(1.0, -2.0, 0.5);
  const Eigen::Matrix3Xd u = (A * solid.problem.mesh.points).colwise() + b;
  const ConductorMotion m = motion.motion(u);
  const TetMesh& c = model.conductor;
  std::vector<char> passive(c.num_points(), 0), myocardium(c.num_points(), 0);
  for (int e = 0; e < c.num_cells(); ++e)
    for (int k = 0; k < 4; ++k) {
      if (c.labels[e] == data::kValvePlane || c.labels[e] == data::kEpicardialFat)
        passive[c.cells(k, e)] = 1;
      if (data::is_myocardium(c.labels[e])) myocardium[c.cells(k, e)] = 1;
    }
  int total = 0, given = 0, exact = 0;
  double worst = 0;
  for (int i = 0; i < c.num_points(); ++i) {
    if (!passive[i] || myocardium[i]) continue;
    ++total;
    if (!m.from_solid[i]) continue;
    ++given;
    const double err = (m.displacement_mm.col(i) - (A * c.points.col(i) + b)).norm();
    worst = std::max(worst, err);
    exact += err < 1e-9;
  }
  std::printf("valve and fat conductor nodes: %d, %d from the solid, %d of them exact; worst "
              "%.3f mm\n",
              total, given, exact, worst);
  ASSERT_GT(total, 100);
  EXPECT_GT(given, 0.95 * total);
  EXPECT_GT(exact, 0.4 * given); // measured half: fat is thin, many nodes on its surfaces
  EXPECT_LT(worst, A.norm() * 3.0);
  // Blood and vessel-wall nodes are left to the harmonic extension.
  for (int e = 0; e < c.num_cells(); ++e)
    if (data::is_blood(c.labels[e]))
      for (int k = 0; k < 4; ++k) {
        const int i = c.cells(k, e);
        if (!passive[i] && !myocardium[i]) ASSERT_FALSE(m.from_solid[i]) << i;
      }
}

} // namespace
} // namespace beatfield

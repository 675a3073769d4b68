// Static variants of a dynamic beat. Their frames come from the LV volume curve (end-diastasis
// before atrial contraction, end-diastole the volume maximum before ejection, end-systole its
// minimum). On the built-in model a synthetic dynamic run (a deforming heart and a moving Vm
// front, the leads of every frame from the moved conductor) is written to disk the way `beat
// --dynamic` writes it; each static variant, evaluated for every frame on its own fixed geometry,
// must reproduce the dynamic leads at its own frame time and differ from them elsewhere.
#include "core/error.hpp"
#include "core/io/xdmf.hpp"
#include "ecg/leads.hpp"
#include "studies/heart_mechanics.hpp"
#include "studies/static_variants.hpp"
#include "studies/study_schema.hpp"
#include "test_helpers.hpp"

#include <cmath>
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
      const ConductorMotion m = conductor_motion(model, mapping, u[k]);
      forward.move(m.displacement_mm, &m.fibre_frame);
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
    const StaticVariant s = evaluate_static_variant(
        forward, conductor_motion(model, mapping, heart.field(f, "displacement_mm")), series,
        frame);
    ASSERT_EQ(s.leads.num_samples(), frames);
    EXPECT_EQ(s.bspm_mV.cols(), frames);
    for (int k = 0; k < frames; ++k) {
      const double diff = (s.leads.mV.row(k) - dynamic.row(k)).cwiseAbs().maxCoeff();
      std::printf("static at %d ms, Vm of %d ms: leads differ by %.2e of the largest\n", 5 * f,
                  5 * k, diff / scale);
      // Same geometry, same Vm, same solver: equal to the factorization's round-off.
      if (k == f) EXPECT_LT(diff, 1e-9 * scale);
      // A heart 1.5% smaller and sheared moves the electrodes' potentials by a percent or more.
      if (k != f) EXPECT_GT(diff, 1e-3 * scale);
    }
  }
}

} // namespace
} // namespace beatfield

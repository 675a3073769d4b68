#include "studies/heart_beat.hpp"

#include "core/error.hpp"
#include "core/io/vtk_xml.hpp"
#include "core/io/xdmf.hpp"
#include "core/progress.hpp"
#include "data/model_labels.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/ecg_plot.hpp"
#include "ecg/leads.hpp"
#include "ecg/wfdb.hpp"
#include "ep/tissue_conductivity.hpp"
#include "studies/cv_cache.hpp"
#include "studies/ep_settings.hpp"
#include "studies/model_cache.hpp"
#include "studies/torso_forward.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace beatfield {
namespace {

double mean_edge_mm(const TetMesh& m) {
  double sum = 0;
  for (int c = 0; c < m.num_cells(); ++c)
    for (const auto& e : kTetEdges)
      sum += (m.points.col(m.cells(e[0], c)) - m.points.col(m.cells(e[1], c))).norm();
  return sum / (6.0 * m.num_cells());
}

// Ventricular endocardial node of `chamber` at mid height (30-70% of the chamber's extent along
// the long axis from the apex) that lies farthest along `direction`: the root sites of the
// Purkinje-like activation.
int endocardial_site(const data::HeartModel& model, int chamber, const Eigen::Vector3d& direction) {
  const TetMesh& ep = model.ep;
  const auto& t = ep.point_data.at("transmural");
  const auto& ch = ep.point_data.at("chamber");
  auto height = [&](int i) { return (ep.points.col(i) - model.apex_mm).dot(model.long_axis); };
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < ep.num_points(); ++i)
    if (static_cast<int>(ch(0, i)) == chamber)
      lo = std::min(lo, height(i)), hi = std::max(hi, height(i));
  const double a = lo + 0.3 * (hi - lo), b = lo + 0.7 * (hi - lo);
  int best = -1;
  double best_dot = -1e300;
  for (int i = 0; i < ep.num_points(); ++i) {
    if (static_cast<int>(ch(0, i)) != chamber || t(0, i) > 0.05 || height(i) < a || height(i) > b)
      continue;
    const double d = ep.points.col(i).dot(direction);
    if (d > best_dot) best_dot = d, best = i;
  }
  if (best < 0)
    throw Error("beat: no mid-ventricular endocardium in chamber " + std::to_string(chamber));
  return best;
}

Eigen::Vector3d centroid_of_chamber(const TetMesh& ep, int chamber) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i = 0; i < ep.num_points(); ++i)
    if (static_cast<int>(ep.point_data.at("chamber")(0, i)) == chamber) c += ep.points.col(i), ++n;
  return c / std::max(n, 1);
}

} // namespace

void run_heart_beat(const Config& cfg, RunFolder& run, bool quiet) {
  using clock = std::chrono::steady_clock;
  auto say = [quiet](const std::string& s) {
    if (!quiet) std::printf("%s\n", s.c_str());
  };
  std::filesystem::path model_dir;
  data::HeartModel model;
  {
    RunFolder::Stage stage(run, "model");
    model = cached_model(cfg, quiet, &model_dir);
  }
  run.set_info("model", {{"folder", model_dir.string()},
                         {"hash", model.hash},
                         {"ep_nodes", model.ep.num_points()},
                         {"conductor_nodes", model.conductor.num_points()}});
  const TetMesh& ep = model.ep;
  const double dx = mean_edge_mm(ep);
  bool cached = false;
  ep::CvCalibration cv;
  {
    RunFolder::Stage stage(run, "cv_calibration");
    cv = calibrated_conductivities(cfg, dx, &cached);
  }
  say("EP mesh " + std::to_string(ep.num_points()) + " nodes, mean edge " + std::to_string(dx) +
      " mm; monodomain sigma " + std::to_string(cv.sigma_along_S_per_m) + " / " +
      std::to_string(cv.sigma_across_S_per_m) + " S/m" + (cached ? " (cached)" : ""));

  // Cell models: ventricular endo layer and epi; the atria use the epi cell until an atrial
  // model exists.
  const std::string id = cfg.get_string("ep.model");
  const bool tt = id.rfind("tt2006", 0) == 0;
  auto epi_model = ep::make_ionic_model(tt ? "tt2006-epi" : id);
  auto endo_model = ep::make_ionic_model(tt ? "tt2006-endo" : id);
  ep::IonicRegion endo{endo_model.get(), {}, {}}, epi{epi_model.get(), {}, {}};
  for (int i = 0; i < ep.num_points(); ++i)
    (ep.point_data.at("endo_layer")(0, i) > 0.5 ? endo : epi).nodes.push_back(i);
  std::vector<ep::IonicRegion> regions;
  for (auto* r : {&endo, &epi})
    if (!r->nodes.empty()) regions.push_back(*r);
  const CellTensor sigma_m = ep::fibre_conductivity(
      ep, {}, {cv.sigma_along_S_per_m, cv.sigma_across_S_per_m, cv.sigma_across_S_per_m});
  ep::MonodomainSolver solver(ep, sigma_m, regions, monodomain_settings(cfg));

  // Protocol: sinus node at the superior RA (the caval junction) at t = 0; after the AV delay,
  // timed endocardial root sites after Durrer et al. 1970: LV septum first, LV anterior and
  // posterior paraseptal walls 5 ms later, RV free wall 10 ms later.
  const double av = cfg.get_double("beat.av_delay_ms");
  const double radius = std::max(4.0, 1.5 * dx),
               strength = cfg.get_double("beat.stimulus_uA_per_cm3");
  auto sphere = [&](const Eigen::Vector3d& c, double t0) {
    ep::Stimulus s;
    s.region = ep::Stimulus::Region::Sphere;
    s.centre_mm = c, s.radius_mm = radius, s.start_ms = t0, s.duration_ms = 2,
    s.strength_uA_per_cm3 = strength;
    if (s.select(ep).empty()) throw Error("beat: a stimulus site holds no EP node");
    solver.add_stimulus(s);
  };
  int sinus = -1;
  for (int i = 0; i < ep.num_points(); ++i)
    if (static_cast<int>(ep.point_data.at("chamber")(0, i)) == data::kRaMyocardium &&
        (sinus < 0 || ep.points(2, i) > ep.points(2, sinus)))
      sinus = i;
  if (sinus >= 0) sphere(ep.points.col(sinus), 0);
  const Eigen::Vector3d axis = model.long_axis;
  Eigen::Vector3d septal =
      centroid_of_chamber(ep, data::kRvMyocardium) - centroid_of_chamber(ep, data::kLvMyocardium);
  septal = (septal - septal.dot(axis) * axis).normalized();
  const Eigen::Vector3d anterior = axis.cross(septal);
  sphere(ep.points.col(endocardial_site(model, data::kLvMyocardium, septal)), av);
  sphere(ep.points.col(endocardial_site(model, data::kLvMyocardium, anterior)), av + 5);
  sphere(ep.points.col(endocardial_site(model, data::kLvMyocardium, -anterior)), av + 5);
  sphere(ep.points.col(endocardial_site(model, data::kRvMyocardium, septal)), av + 10);

  const TorsoForward forward(
      model, cfg, bidomain_from_monodomain(cv.sigma_along_S_per_m, cv.sigma_across_S_per_m));
  run.add_stage_time("forward_setup", forward.setup_seconds());
  io::XdmfWriter bspm(run.file("bspm.xdmf"), forward.body_surface().points,
                      forward.body_surface().triangles, forward.body_surface().labels, false);
  io::XdmfWriter vm_series(run.file("vm.xdmf"), ep, false);

  const double duration = cfg.get_double("beat.duration_ms"),
               every = cfg.get_double("beat.output_every_ms");
  const double vm_every = cfg.get_double("beat.vm_every_ms");
  const int frames = static_cast<int>(std::floor(duration / every + 1e-9)) + 1;
  ecg::EcgRecord leads;
  leads.fs_hz = 1000.0 / every;
  leads.leads.assign(ecg::kTwelveLeads.begin(), ecg::kTwelveLeads.end());
  leads.mV = Eigen::MatrixXd::Zero(frames, 12);
  leads.source = "beatfield beat (static geometry)";
  double ep_s = 0, fwd_s = 0;
  Progress progress("beat", frames, quiet);
  for (int k = 0; k < frames; ++k) {
    const double t = k * every;
    auto t0 = clock::now();
    solver.advance_to(t);
    auto t1 = clock::now();
    const TorsoForward::Frame f = forward.solve(solver.potential_mV());
    fwd_s += std::chrono::duration<double>(clock::now() - t1).count();
    ep_s += std::chrono::duration<double>(t1 - t0).count();
    leads.mV.row(k) = ecg::twelve_leads(f.electrodes_mV).transpose();
    bspm.write_frame(t, {{"phi_mV", f.bspm_mV.transpose()}});
    if (std::fmod(t + 1e-9, vm_every) < 1e-6)
      vm_series.write_frame(t, {{"vm_mV", solver.potential_mV().transpose()}});
    if (k % 50 == 0 || k + 1 == frames) { // keep what is computed if the run stops
      ecg::EcgRecord so_far = leads;
      so_far.mV.conservativeResize(k + 1, 12);
      ecg::write_ecg_csv(run.file("leads.csv"), so_far);
    }
    progress.update(k + 1);
  }
  progress.finish();
  run.add_stage_time("ep", ep_s);
  run.add_stage_time("forward_solves", fwd_s);
  ecg::write_ecg_csv(run.file("leads.csv"), leads);
  ecg::write_wfdb(run.file("leads"), leads);
  ecg::plot_twelve_leads(run.file("ecg.png"), {{&leads, "static end-diastatic geometry", 0}},
                         "beatfield beat: 12-lead ECG (" + model.name + ", fixed geometry)");
  TetMesh maps = ep;
  maps.point_data["activation_ms"] = solver.activation_ms().transpose();
  maps.point_data["apd90_ms"] = solver.apd90_ms().transpose();
  io::write_vtu(run.file("maps.vtu"), maps);

  const Eigen::VectorXd& act = solver.activation_ms();
  double last = 0;
  int activated = 0, ventricular = 0;
  for (int i = 0; i < ep.num_points(); ++i) {
    if (!data::is_ventricular(static_cast<int>(ep.point_data.at("chamber")(0, i)))) continue;
    ++ventricular;
    if (std::isfinite(act[i])) ++activated, last = std::max(last, act[i]);
  }
  run.set_metrics({{"ventricular_activated_fraction", static_cast<double>(activated) / ventricular},
                   {"ventricular_activation_end_ms", last},
                   {"ventricular_activation_duration_ms", last - av},
                   {"ep_seconds", ep_s},
                   {"forward_setup_seconds", forward.setup_seconds()},
                   {"forward_ms_per_frame", 1e3 * fwd_s / frames},
                   {"frames", frames},
                   {"lead_II_max_mV", leads.mV.col(1).maxCoeff()},
                   {"lead_II_min_mV", leads.mV.col(1).minCoeff()}});
  say("ventricles activated in " + std::to_string(last - av) + " ms; EP " + std::to_string(ep_s) +
      " s, forward " + std::to_string(1e3 * fwd_s / frames) + " ms per frame");
}

} // namespace beatfield

#include "studies/heart_beat.hpp"

#include "core/error.hpp"
#include "core/io/vtk_xml.hpp"
#include "core/io/xdmf.hpp"
#include "core/progress.hpp"
#include "data/model_labels.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/leads.hpp"
#include "studies/beat_outputs.hpp"
#include "studies/model_cache.hpp"
#include "studies/torso_forward.hpp"
#include "studies/whole_heart_ep.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace beatfield {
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
  const double av = cfg.get_double("beat.av_delay_ms");
  WholeHeartEp heart(model, cfg);
  ep::MonodomainSolver& solver = heart.solver();
  const ep::CvCalibration &cv = heart.calibration(), &atrial_cv = heart.atrial_calibration();
  run.add_stage_time("ep_preparation", heart.preparation_seconds());
  say("EP mesh " + std::to_string(ep.num_points()) + " nodes, mean edge " +
      std::to_string(heart.mean_edge_mm()) + " mm; monodomain sigma " +
      std::to_string(cv.sigma_along_S_per_m) + " / " + std::to_string(cv.sigma_across_S_per_m) +
      " S/m (atria " + std::to_string(atrial_cv.sigma_along_S_per_m) + " / " +
      std::to_string(atrial_cv.sigma_across_S_per_m) + ")" +
      (heart.calibration_cached() ? " (cached)" : "") + "; cells paced " +
      std::to_string(heart.prepace_beats()) + " beats");
  for (const auto& [id, factor] : heart.apex_gks_factors())
    run.set_metric("apex_gks_factor_" + id, factor);
  run.set_metric("prepace_beats", heart.prepace_beats());
  run.set_metric("fast_endocardial_cells", heart.fast_endocardial_cells());
  run.set_metric("prepace_converged", heart.unconverged_models().empty());
  for (const std::string& id : heart.unconverged_models())
    say("warning: " + id + " did not reach its limit cycle in ep.prepace_max_beats = " +
        std::to_string(cfg.get_int("ep.prepace_max_beats")) +
        " beats; it starts from the last one");

  const TorsoForward forward(
      model, cfg, bidomain_from_monodomain(cv.sigma_along_S_per_m, cv.sigma_across_S_per_m),
      bidomain_from_monodomain(atrial_cv.sigma_along_S_per_m, atrial_cv.sigma_across_S_per_m));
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
  Eigen::MatrixXd bspm_frames(forward.body_surface().num_points(), frames);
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
    bspm_frames.col(k) = f.bspm_mV;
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
  write_ecg_outputs(run, leads, "static end-diastatic geometry",
                    "beatfield beat: 12-lead ECG (" + model.name + ", fixed geometry)");
  {
    RunFolder::Stage stage(run, "bspm_figures");
    write_bspm_figures(cfg, forward.body_surface(), bspm_frames, every, leads.t0_ms, model, run);
  }
  TetMesh maps = ep;
  maps.point_data["activation_ms"] = solver.activation_ms().transpose();
  maps.point_data["apd90_ms"] = solver.apd90_ms().transpose();
  io::write_vtu(run.file("maps.vtu"), maps);

  // Activation of the first beat: fractions, first and last times per chamber group.
  const Eigen::VectorXd& act = solver.activation_ms();
  struct Group {
    int nodes = 0, activated = 0;
    double first = 1e300, last = 0;
  } atria, ventricles;
  for (int i = 0; i < ep.num_points(); ++i) {
    Group& g = data::is_ventricular(static_cast<int>(ep.point_data.at("chamber")(0, i)))
                   ? ventricles
                   : atria;
    ++g.nodes;
    if (!std::isfinite(act[i])) continue;
    ++g.activated, g.first = std::min(g.first, act[i]), g.last = std::max(g.last, act[i]);
  }
  const double last = ventricles.last;
  run.set_metrics({{"atrial_activated_fraction",
                    static_cast<double>(atria.activated) / std::max(atria.nodes, 1)},
                   {"atrial_activation_first_ms", atria.first},
                   {"atrial_activation_end_ms", atria.last},
                   {"ventricular_activation_first_ms", ventricles.first}});
  run.set_metrics({{"ventricular_activated_fraction",
                    static_cast<double>(ventricles.activated) / ventricles.nodes},
                   {"ventricular_activation_end_ms", last},
                   {"ventricular_activation_duration_ms", last - av},
                   {"ep_seconds", ep_s},
                   {"sigma_m_along_S_per_m", cv.sigma_along_S_per_m},
                   {"sigma_m_across_S_per_m", cv.sigma_across_S_per_m},
                   {"sigma_m_atrial_along_S_per_m", atrial_cv.sigma_along_S_per_m},
                   {"sigma_m_atrial_across_S_per_m", atrial_cv.sigma_across_S_per_m},
                   {"forward_setup_seconds", forward.setup_seconds()},
                   {"forward_ms_per_frame", 1e3 * fwd_s / frames},
                   {"frames", frames},
                   {"lead_II_max_mV", leads.mV.col(1).maxCoeff()},
                   {"lead_II_min_mV", leads.mV.col(1).minCoeff()}});
  say("ventricles activated in " + std::to_string(last - av) + " ms; EP " + std::to_string(ep_s) +
      " s, forward " + std::to_string(1e3 * fwd_s / frames) + " ms per frame");
}

} // namespace beatfield

#include "studies/coupled_beat.hpp"

#include "core/blas_threads.hpp"
#include "core/error.hpp"
#include "core/io/xdmf.hpp"
#include "core/stopwatch.hpp"
#include "data/model_labels.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/leads.hpp"
#include "studies/beat_outputs.hpp"
#include "studies/beat_record.hpp"
#include "studies/circulation_settings.hpp"
#include "studies/conductor_motion.hpp"
#include "studies/electromechanics.hpp"
#include "studies/heart_inflation.hpp"
#include "studies/heart_mechanics.hpp"
#include "studies/heart_motion.hpp"
#include "studies/hemodynamics_report.hpp"
#include "studies/model_cache.hpp"
#include "studies/moving_torso_forward.hpp"
#include "studies/reload_cache.hpp"
#include "studies/whole_heart_ep.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <future>
#include <map>
#include <optional>

namespace beatfield {
namespace {

// Mean active tension above which the atria count as contracting (a few % of the atrial
// twitch's peak; diastolic tension is zero), and the ventricles (their diastolic mean in the
// coarse beat, 0.3-0.55 kPa, four times over; 100-150 kPa in systole).
constexpr double kAtrialSystoleTension_kPa = 1.0;
constexpr double kVentricularSystoleTension_kPa = 2.0;

// Prefix of the reload's metrics in the beat's state.
constexpr const char* kReloadMetric = "reload_metric.";

// The torso's part of the dynamic beat: the conductor's myocardium, valve plane and fat follow
// the solid (P2 interpolation), the rest of the heart its harmonic extension, the layer is
// carried along or remeshed, and leads and BSPM are recorded per frame. Nothing of it feeds back
// into the beat, so a frame may run on a second thread while the beat goes on (beat.overlap_torso).
class DynamicTorso {
public:
  DynamicTorso(const data::HeartModel& model, const Config& cfg, const WholeHeartEp& heart,
               const ElectromechanicalMapping& mapping, const TetMesh& solid, RunFolder& run)
      : model_(model),
        motion_(model, mapping, solid, cfg.get_string("forward.passive_tissue_motion") == "solid"),
        forward_(model, cfg,
                 bidomain_from_monodomain(heart.calibration().sigma_along_S_per_m,
                                          heart.calibration().sigma_across_S_per_m),
                 bidomain_from_monodomain(heart.atrial_calibration().sigma_along_S_per_m,
                                          heart.atrial_calibration().sigma_across_S_per_m)),
        bspm_(run.file("bspm.xdmf"), forward_.body_surface().points,
              forward_.body_surface().triangles, forward_.body_surface().labels, false),
        vm_frames_(run.file("vm_frames.xdmf"), model.ep, false),
        partial_leads_(run.file("leads.csv")) {
    // Recorded so that static variants of this run use the same conductor.
    run.set_metrics(
        {{"forward_sigma_m_ventricles_along_S_per_m", heart.calibration().sigma_along_S_per_m},
         {"forward_sigma_m_ventricles_across_S_per_m", heart.calibration().sigma_across_S_per_m},
         {"forward_sigma_m_atria_along_S_per_m", heart.atrial_calibration().sigma_along_S_per_m},
         {"forward_sigma_m_atria_across_S_per_m",
          heart.atrial_calibration().sigma_across_S_per_m}});
    leads_.fs_hz = 1000.0 / cfg.get_double("beat.output_every_ms");
    leads_.leads.assign(ecg::kTwelveLeads.begin(), ecg::kTwelveLeads.end());
    leads_.source = "beatfield beat (dynamic: contracting heart, conductor moved per frame)";
  }
  ~DynamicTorso() {
    if (pending_.valid()) pending_.wait(); // a beat that stopped: its frame still writes
  }
  // Starts the frame at t_ms (the solid's displacement u, 3 x solid nodes; Vm on the EP nodes)
  // once the one before has finished, on a second thread when `overlap`; Error (naming the
  // frame's time) for a frame that failed, this one or the one before.
  void start(double t_ms, Eigen::Matrix3Xd u, Eigen::VectorXd vm, bool overlap) {
    wait();
    pending_ = std::async(overlap ? std::launch::async : std::launch::deferred,
                          [this, t_ms, u = std::move(u), vm = std::move(vm)] {
                            try {
                              record(t_ms, u, vm);
                            } catch (const Error& e) {
                              throw Error("the moving conductor failed at " + std::to_string(t_ms) +
                                          " ms: " + e.what());
                            }
                          });
    if (!overlap) wait();
  }
  // The ECG frames of an earlier run (its folder) before this run's first, at `next_ms`: taken
  // over when they lead up to it on this run's grid, `every_ms` apart; the leads from the BSPM at
  // the electrodes' nodes (referenced to the WCT, the same leads). Returns what was done.
  std::string resume(const std::filesystem::path& source, double next_ms, double every_ms) {
    const std::filesystem::path bspm = source / "bspm.xdmf", vm = source / "vm_frames.xdmf";
    if (!std::filesystem::exists(bspm) || !std::filesystem::exists(vm))
      return "no ECG frames in " + source.string() + ": the ECG starts at the restart";
    const io::XdmfReader b(bspm), v(vm);
    int n = 0;
    while (n < b.frames() && b.times()[n] < next_ms - 1e-6) ++n;
    bool lead_up = n > 0 && v.frames() >= n;
    for (int k = 0; k < n && lead_up; ++k)
      lead_up = std::abs(b.times()[k] - (next_ms - (n - k) * every_ms)) < 1e-6 &&
                std::abs(v.times()[k] - b.times()[k]) < 1e-6;
    if (!lead_up)
      return "the ECG frames in " + source.string() + " do not lead up to " +
             std::to_string(next_ms) + " ms every " + std::to_string(every_ms) +
             " ms: the ECG starts at the restart";
    bspm_.append_frames_before(b, next_ms - 1e-6);
    vm_frames_.append_frames_before(v, next_ms - 1e-6);
    const BodySurface& body = forward_.body();
    std::map<int, int> point_of_node;
    for (size_t i = 0; i < body.nodes.size(); ++i) point_of_node[body.nodes[i]] = int(i);
    frames_.resize(static_cast<Eigen::Index>(body.nodes.size()), n);
    leads_.mV.resize(n, 12);
    leads_.t0_ms = b.times()[0];
    for (int k = 0; k < n; ++k) {
      const Eigen::MatrixXd phi = b.field(k, "phi_mV");
      if (phi.cols() != frames_.rows())
        throw FileError(bspm, "frame " + std::to_string(k) + " has " + std::to_string(phi.cols()) +
                                  " body-surface values, this model " +
                                  std::to_string(frames_.rows()));
      frames_.col(k) = phi.row(0).transpose();
      Eigen::Matrix<double, 9, 1> electrodes;
      for (int e = 0; e < 9; ++e) electrodes[e] = phi(0, point_of_node.at(body.electrode_nodes[e]));
      leads_.mV.row(k) = ecg::twelve_leads(electrodes).transpose();
    }
    return std::to_string(n) + " ECG frames (" + std::to_string(leads_.t0_ms) + " to " +
           std::to_string(b.times()[n - 1]) + " ms) from " + source.string();
  }
  // The frame under way finished; its Error rethrown.
  void wait() {
    if (pending_.valid()) pending_.get();
  }
  void finish(const Config& cfg, RunFolder& run) {
    wait();
    if (leads_.mV.rows() == 0) return;
    write_ecg_outputs(run, leads_, "dynamic (contracting heart)",
                      "beatfield beat: 12-lead ECG (" + model_.name + ", contracting heart)");
    write_bspm_figures(cfg, forward_.body_surface(), frames_, 1000.0 / leads_.fs_hz, leads_.t0_ms,
                       model_, run);
    run.set_info("conductor_held_frames", held_frames_);
    run.add_stage_time("conductor_move", move_s_);
    run.add_stage_time("layer_remesh", remesh_s_);
    run.add_stage_time("forward_setup", setup_s_);
    run.add_stage_time("forward_solve", solve_s_);
    const double frames = std::max(1, computed_frames_); // a restart's resumed ones not
    run.set_metrics({{"move_s_per_frame", move_s_ / frames},
                     {"remesh_s_per_frame", remesh_s_ / frames},
                     {"forward_setup_s_per_frame", setup_s_ / frames},
                     {"forward_solve_s_per_frame", solve_s_ / frames},
                     {"untangled_nodes_max", untangled_nodes_},
                     {"untangle_max_change_mm", untangle_change_mm_},
                     {"untangle_flat_cells_max", flat_cells_},
                     {"layer_kept_frames", kept_frames_},
                     {"layer_flipped_frames", flipped_frames_},
                     {"layer_flips", flips_},
                     {"forward_solve_iterations_mean", solve_iterations_ / frames},
                     {"forward_solve_iterations_max", solve_iterations_max_},
                     {"unfolded_frames", unfolded_frames_},
                     {"conductor_held_frames", held_frames_.size()},
                     {"untangle_smoothed_frames", smoothed_frames_},
                     {"sac_held_nodes_max", sac_held_nodes_},
                     {"unfold_nodes_max", unfold_nodes_},
                     {"unfold_max_change_mm", unfold_change_mm_},
                     {"lead_II_max_mV", leads_.mV.col(1).maxCoeff()}});
  }

private:
  // One frame, on whichever thread.
  void record(double t_ms, const Eigen::Matrix3Xd& u, const Eigen::VectorXd& vm) {
    if (!forward_.move_or_hold(motion_.motion(u))) {
      held_frames_.push_back({{"t_ms", t_ms}, {"because", forward_.held_because()}});
      std::fprintf(stderr, "warning: frame at %.1f ms solved on the last frame's conductor: %s\n",
                   t_ms, forward_.held_because().c_str());
    }
    const MovingTorsoForward::Cost& c = forward_.last_cost();
    move_s_ += c.move_s, remesh_s_ += c.remesh_s, setup_s_ += c.setup_s;
    kept_frames_ += c.layer_kept;
    flipped_frames_ += c.layer_kept && c.layer.flips > 0;
    flips_ += c.layer_kept ? c.layer.flips : 0;
    untangled_nodes_ = std::max(untangled_nodes_, c.untangle.nodes_changed);
    untangle_change_mm_ = std::max(untangle_change_mm_, c.untangle.max_change_mm);
    flat_cells_ = std::max(flat_cells_, c.untangle.flat_cells_left);
    smoothed_frames_ += c.untangle.smoothings > 0;
    sac_held_nodes_ = std::max(sac_held_nodes_, c.sac_held_nodes);
    unfolded_frames_ += c.unfold.attempts > 0;
    unfold_nodes_ = std::max(unfold_nodes_, c.unfold.nodes_changed);
    unfold_change_mm_ = std::max(unfold_change_mm_, c.unfold.max_change_mm);
    const auto solve_start = std::chrono::steady_clock::now();
    const TorsoForward::Frame f = forward_.solve(vm);
    solve_s_ += seconds_since(solve_start);
    solve_iterations_ += f.solve_iterations;
    solve_iterations_max_ = std::max(solve_iterations_max_, f.solve_iterations);
    ++computed_frames_;
    const int k = static_cast<int>(leads_.mV.rows());
    if (k == 0) leads_.t0_ms = t_ms;
    leads_.mV.conservativeResize(k + 1, 12);
    leads_.mV.row(k) = ecg::twelve_leads(f.electrodes_mV).transpose();
    bspm_.write_frame(t_ms, {{"phi_mV", f.bspm_mV.transpose()}});
    vm_frames_.write_frame(t_ms, {{"vm_mV", vm.transpose()}});
    frames_.conservativeResize(f.bspm_mV.size(), k + 1);
    frames_.col(k) = f.bspm_mV;
    if (k % 10 == 0) ecg::write_ecg_csv(partial_leads_, leads_); // kept if the run stops
  }

  const data::HeartModel& model_;
  ConductorMotionMap motion_;
  MovingTorsoForward forward_;
  io::XdmfWriter bspm_;
  io::XdmfWriter
      vm_frames_; // Vm at every ECG frame on the reference EP mesh: static variants' input
  ecg::EcgRecord leads_;
  Eigen::MatrixXd frames_;
  std::filesystem::path partial_leads_;
  double move_s_ = 0, remesh_s_ = 0, setup_s_ = 0, solve_s_ = 0;
  int untangled_nodes_ = 0;            // most nodes repaired in one frame
  double untangle_change_mm_ = 0;      // largest displacement replaced
  int flat_cells_ = 0;                 // most cells left flat (below 2% of their volume) in a frame
  int computed_frames_ = 0;            // solved by this run (a restart resumes earlier ones)
  int kept_frames_ = 0;                // frames on the last layer carried along, not remeshed
  int flipped_frames_ = 0, flips_ = 0; // of those, mended by flips; the flips
  int solve_iterations_ = 0, solve_iterations_max_ = 0; // CG on a kept factor (1: direct)
  int unfolded_frames_ = 0;     // frames whose heart surface folded across the layer
  int unfold_nodes_ = 0;        // most nodes smoothed in one frame
  double unfold_change_mm_ = 0; // largest displacement change by the unfolding
  int sac_held_nodes_ = 0;      // most passive surface nodes held off the sac in a frame
  int smoothed_frames_ = 0;     // frames whose untangling smoothed a neighbourhood
  nlohmann::json held_frames_ = nlohmann::json::array(); // on the last conductor: time, reason
  std::future<void> pending_;                            // the frame under way
};

// The 0D state the beat starts from: the elastance loop's periodic state where its atria start
// to contract (end-diastasis, which the sinus stimulus at t = 0 begins) for the arteries, and
// the veins at rest against the FE atria (their pressures, no flow into them): the FE atria are
// far stiffer than the 0D ones, and the periodic venous return would kick all four pressures into
// a step-to-step alternation.
std::vector<double> beat_start_circulation(const mechanics::ClosedLoopCirculation& loop) {
  using C = mechanics::ClosedLoopCirculation;
  const auto& p = loop.params();
  std::vector<double> y = mechanics::periodic_state(loop, p.la.contraction_start * p.period_ms);
  y[C::PPulVen] = kDiastaticPressures_mmHg[2];
  y[C::PSysVen] = kDiastaticPressures_mmHg[3];
  y[C::QPulVen] = y[C::QSysVen] = 0;
  return y;
}

} // namespace

std::filesystem::path restart_source(const Config& cfg, const std::filesystem::path& out) {
  const std::string from = cfg.get_string("beat.restart_from");
  if (from.empty()) return {};
  const std::filesystem::path source = std::filesystem::absolute(from).parent_path();
  std::error_code missing; // a folder that does not exist yet, or a missing checkpoint (reported
                           // where it is read)
  if (!out.empty() && std::filesystem::equivalent(source, out, missing))
    throw Error("beat.restart_from: " + from +
                " is in the run folder itself; give --out another folder (the restart copies "
                "the frames before its time from there)");
  return source;
}

CoupledBeatCost run_coupled_beat(const Config& cfg, RunFolder& run, bool quiet, bool with_torso) {
  CoupledBeatCost cost;
  auto say = [quiet](const std::string& s) {
    if (!quiet) std::printf("%s\n", s.c_str()), std::fflush(stdout); // minutes apart
  };
  const std::string restart_from = cfg.get_string("beat.restart_from");
  const std::filesystem::path restart_folder = restart_source(cfg, run.path());
  data::HeartModel model;
  {
    RunFolder::Stage stage(run, "model");
    model = cached_model(cfg, quiet);
  }
  WholeHeartEp heart(model, cfg, cfg.get_string("mech.troponin_coupling") == "strong");
  run.add_stage_time("ep_preparation", heart.preparation_seconds());
  ep::MonodomainSolver& ep = heart.solver();
  run.set_metric("fast_endocardial_cells", heart.fast_endocardial_cells());

  HeartSolid h = heart_solid(model, heart_tissue(cfg));
  const std::string pericardium = cfg.get_string("mech.pericardium");
  // Robin condition -> the factor on its stiffness from the inflated heart on, where the beat's
  // profile sets it (mech.robin_beat_profile); mech.robin_beat_scale elsewhere.
  const bool profiled = cfg.get_string("mech.robin_beat_profile") == "apex-to-base";
  const double robin_scale = cfg.get_double("mech.robin_beat_scale");
  std::map<size_t, double> beat_factor;
  ContactCondition sac;
  sac.surface = {h.epicardium, "epicardium"};
  sac.obstacle_points_mm = h.sac_points_mm;
  sac.obstacle_triangles = h.sac_triangles;
  sac.penalty_kPa_per_mm = cfg.get_double("mech.contact_penalty_kPa_per_mm");
  sac.clearance_mm = cfg.get_double("mech.contact_clearance_mm");
  sac.smoothing_mm = cfg.get_double("mech.contact_smoothing_mm");
  if (pericardium == "contact") h.problem.contact.push_back(sac);
  if (pericardium == "robin" || pericardium == "robin-contact") {
    // Normal springs and dashpots on the epicardium facing the sac (Pfaller et al. 2019).
    const double k = cfg.get_double("mech.robin_normal_kPa_per_mm"),
                 c = cfg.get_double("mech.robin_damping_kPa_ms_per_mm");
    const bool whole = cfg.get_string("mech.robin_extent") == "epicardium";
    if (profiled && !whole)
      throw Error("mech.robin_extent = apex-to-base tapers the inflation's springs already: set "
                  "mech.robin_beat_profile = uniform with it (the profile tapers the beat's)");
    if (whole && !profiled) {
      h.problem.robin.push_back({{h.epicardium, "epicardium"}, k, 0, c, 0, {}});
    } else {
      // With the beat's profile the whole epicardium, split by height, inflates on uniform
      // springs; from the inflated heart on the ventricles' are tapered from the apex, and the
      // atria's (the band at scale 0) keep their stiffness: free atria crumple and the
      // conductor's LA blood following them inverted at ejection onset (docs/mechanics.md).
      for (const EpicardialBand& b : apex_to_base_bands(h, model, 10, profiled)) {
        const double inflation = profiled ? 1.0 : b.scale;
        if (profiled)
          beat_factor[h.problem.robin.size()] = b.scale > 0 ? robin_scale * b.scale : 1.0;
        h.problem.robin.push_back(
            {{b.faces, "epicardium"}, inflation * k, 0, inflation * c, 0, {}});
      }
    }
  }
  if (cfg.get_string("mech.vessel_tether") == "springs") {
    // The vessels' own compliance instead of a rigid ring: a held ring concentrates the atria's
    // strain in the cells next to it.
    for (const bool arterial : {false, true}) {
      std::vector<Eigen::Index> which;
      for (Eigen::Index j = 0; j < h.vessel_joins.cols(); ++j)
        if (bool(h.arterial_join[j]) == arterial) which.push_back(j);
      RobinCondition tether;
      tether.surface = {h.vessel_joins(Eigen::all, which),
                        arterial ? "arterial joins" : "venous joins"};
      tether.normal_stiffness_kPa_per_mm = tether.tangential_stiffness_kPa_per_mm = cfg.get_double(
          arterial ? "mech.arterial_spring_kPa_per_mm" : "mech.vessel_spring_kPa_per_mm");
      if (!which.empty()) h.problem.robin.push_back(tether);
    }
    h.problem.dirichlet.clear();
  }
  // Springs at rest in the imaged heart carry none of the diastatic load: the myocardium alone
  // then sets how far the unloaded reference lies below the image.
  if (cfg.get_string("mech.springs_rest_at") == "image")
    for (RobinCondition& r : h.problem.robin) r.rest_points_mm = h.problem.mesh.points;
  NewtonOptions newton;
  newton.linear_solver = cfg.get_string("mech.linear_solver");
  newton.max_krylov_iterations = cfg.get_int("mech.gmres_max_iterations");
  newton.krylov_tolerance = cfg.get_double("mech.gmres_tolerance");
  newton.absolute_tolerance = cfg.get_double("mech.newton_tolerance_mN");
  newton.reuse_contraction = cfg.get_double("mech.newton_reuse_contraction");
  newton.anderson_depth = cfg.get_int("mech.newton_anderson_depth");
  newton.relative_tolerance = 1e-6;
  newton.verbose = !quiet; // Newton lines: minutes of silence otherwise
  // The imaged geometry: the diastatic heart the conductor, the EP mesh and its fibres are built on
  // (the solid's reference unless mech.reference is unloaded).
  const TetMesh imaged = h.problem.mesh;
  // Each cavity's volume imaged, unloaded and inflated: the chambers' passive compliance.
  const char* chamber_names[] = {"lv", "rv", "la", "ra"};
  auto record_volumes = [&](const std::string& when, const Eigen::Matrix3Xd& x) {
    std::string line = when + " cavity volumes:";
    for (size_t k = 0; k < h.chambers.size(); ++k) {
      const double v = 1e-3 * cavity_volume_mm3(h.chambers[k].cavity, x);
      run.set_metric(std::string(chamber_names[k]) + "_" + when + "_volume_ml", v);
      char part[32];
      std::snprintf(part, sizeof part, " %s %.1f mL", chamber_names[k], v);
      line += part;
    }
    say(line);
  };
  InflationSettings inflation;
  inflation.load_steps = cfg.get_int("mech.reload_steps");
  inflation.dt_ms = cfg.get_double("mech.dt_ms");
  inflation.newmark.gamma = cfg.get_double("mech.newmark_gamma");
  inflation.newmark.beta = 0.25 * (inflation.newmark.gamma + 0.5) * (inflation.newmark.gamma + 0.5);
  inflation.newmark.rayleigh_stiffness_ms = cfg.get_double("mech.rayleigh_stiffness_ms");
  inflation.newmark.rayleigh_mass_per_ms = cfg.get_double("mech.rayleigh_mass_per_ms");
  inflation.newmark.rayleigh_at_reference =
      cfg.get_string("mech.rayleigh_stiffness") == "reference";
  inflation.newton = newton;
  inflation.say = say;
  // A restart takes the reference, the state after the inflation and the steps so far from its
  // checkpoint. Without one, the state after the same inflation may be cached.
  const ReloadCache reload_cache(cfg, model.hash);
  const bool use_reload_cache = restart_from.empty() && cfg.get_bool("beat.reload_cache");
  std::unique_ptr<io::StateArrays> saved;
  if (!restart_from.empty())
    saved = std::make_unique<io::StateArrays>(io::StateArrays::read(restart_from));
  else if (use_reload_cache)
    saved = reload_cache.load();
  const bool reloaded_from_cache = restart_from.empty() && saved;
  run.set_metric("reload_from_cache", reloaded_from_cache ? 1.0 : 0.0);
  const Eigen::Index n_solid = h.problem.mesh.num_points();
  std::unique_ptr<SolidSolver> solid_built;
  // How the diastatic state was reached: also kept in the state, so a cached start reports it.
  std::map<std::string, double> reload_metrics;
  if (saved) {
    for (const std::string& key : saved->keys())
      if (key.rfind(kReloadMetric, 0) == 0)
        reload_metrics[key.substr(std::strlen(kReloadMetric))] = saved->scalar(key);
    h.problem.mesh.points =
        saved->vector("beat.reference_points_mm", 3 * n_solid).reshaped(3, n_solid);
    solid_built = std::make_unique<SolidSolver>(h.problem, newton);
    solid_built->start_dynamics(inflation.newmark);
  } else {
    RunFolder::Stage stage(run, "reload");
    const auto reload_start = std::chrono::steady_clock::now();
    if (cfg.get_string("mech.reference") == "unloaded") {
      say("unloading: the reference that the diastatic pressures inflate to the imaged heart "
          "(Sellier's fixed point, an inflation per iteration; minutes on the coarse preset)");
      HeartUnloading u =
          unload_heart(h.problem, inflation, cfg.get_double("mech.unloading_tolerance_mm"),
                       cfg.get_int("mech.unloading_max_iterations"),
                       cfg.get_string("mech.unloaded_part") == "ventricles");
      reload_metrics = {{"unloading_iterations", u.report.iterations},
                        {"unloading_max_error_mm", u.report.max_error_mm},
                        {"unloading_converged", u.report.converged ? 1 : 0},
                        {"unloading_newton_iterations", u.newton_iterations}};
      if (!u.report.converged)
        say("unloading stopped (" + u.report.failure +
            "): the beat starts from the last reference "
            "inflated, " +
            std::to_string(u.report.max_error_mm) + " mm from the imaged heart at most");
      solid_built = std::move(u.solver);
    } else {
      say("inflating the imaged heart to the diastatic pressures in " +
          std::to_string(inflation.load_steps) + " load steps (minutes on the coarse preset)");
      solid_built = std::make_unique<SolidSolver>(h.problem, newton);
      reload_metrics["reload_static_fraction"] =
          inflate_to_diastasis(*solid_built, inflation).static_fraction;
    }
    cost.reload_s = seconds_since(reload_start);
  }
  for (const auto& [name, value] : reload_metrics) run.set_metric(name, value);
  SolidSolver& solid = *solid_built;
  say("heart solid: " + std::to_string(h.problem.mesh.num_cells()) + " P2 tets, " +
      std::to_string(solid.num_dofs()) + " unknowns");
  record_volumes("imaged", imaged.points);
  record_volumes("reference", h.problem.mesh.points);
  const Eigen::Matrix3Xd x_start =
      saved ? Eigen::Matrix3Xd(
                  saved->vector("beat.diastatic_points_mm", 3 * n_solid).reshaped(3, n_solid))
            : solid.current_points();
  record_volumes("diastatic", x_start);
  // The springs' stiffness for the beat's motion, their diastatic force kept: the inflation
  // needs stiff ones (softer ones stalled it, docs/mechanics.md).
  const double tether_scale = cfg.get_double("mech.tether_beat_scale");
  for (size_t c = 0; c < h.problem.robin.size(); ++c) {
    const RobinCondition& r = solid.problem().robin[c];
    const double scale = r.surface.name != "epicardium" ? tether_scale
                         : beat_factor.count(c)         ? beat_factor.at(c)
                                                        : robin_scale;
    if (scale != 1)
      solid.set_robin_stiffness(static_cast<int>(c), scale * r.normal_stiffness_kPa_per_mm,
                                scale * r.tangential_stiffness_kPa_per_mm,
                                x_start - h.problem.mesh.points);
  }
  solid.set_refactorization_policy(cfg.get_int("mech.newton_krylov_rescue"),
                                   cfg.get_int("mech.newton_stale_iterations_per_factorization"));
  // The sac from the beat's start on: the inflation is free of it, and from the inflated heart
  // on it keeps the clearance (or the gap the inflation left, if smaller).
  if (pericardium == "robin-contact") solid.add_contact(sac, x_start);

  const mechanics::ClosedLoopCirculation loop(circulation_params(cfg));
  const std::vector<double> circulation_start = beat_start_circulation(loop);
  mechanics::CavityCirculationCoupling coupling(solid, h.chambers, loop, 0, circulation_start);
  // Located in the imaged geometry, where the EP mesh lies; the tension's fibre stretch from the
  // solid's reference.
  const ElectromechanicalMapping located(
      model.ep, imaged, solid.gauss_point_positions(imaged.points), solid.gauss_points_per_cell());
  const ElectromechanicalMapping mapping = located.with_reference(solid.problem().mesh);
  run.set_metric("ep_outside_mechanics_mm", located.max_ep_outside_mm());
  // Ventricles and atria have their own tension models (the reference study: Land 2017 and Rice
  // 2008 with rat parameters).
  const auto tension = ep::make_tension_model(cfg.get_string("mech.tension_model"),
                                              cfg.get_double("mech.ventricular_t_ref_kPa"));
  const auto atrial_tension = ep::make_tension_model(cfg.get_string("mech.atrial_tension_model"),
                                                     cfg.get_double("mech.atrial_t_ref_kPa"));
  std::vector<ElectromechanicalBeat::TensionRegion> regions = {{tension.get(), {}},
                                                               {atrial_tension.get(), {}}};
  const auto& chamber = model.ep.point_data.at("chamber");
  for (int i = 0; i < model.ep.num_points(); ++i)
    regions[data::is_ventricular(static_cast<int>(chamber(0, i))) ? 0 : 1].nodes.push_back(i);
  ElectromechanicsSettings settings;
  settings.dt_ms = cfg.get_double("mech.dt_ms");
  using Rate = ElectromechanicsSettings::StretchRate;
  const std::string rate = cfg.get_string("mech.tension_stretch_rate");
  settings.stretch_rate = rate == "mechanics"  ? Rate::lagged
                          : rate == "implicit" ? Rate::implicit
                                               : Rate::zero;
  settings.reference_stretch = cfg.get_double("mech.tension_reference_stretch");
  settings.tension_dt_ms = cfg.get_double("mech.tension_dt_ms");
  const std::vector<int> ventricular_nodes = regions[0].nodes, atrial_nodes = regions[1].nodes;
  ElectromechanicalBeat beat(ep, std::move(regions), mapping, solid, coupling, settings);
  // Atrial systole from the FE atria's own tension (the 0D loop's atrial timing is not theirs).
  auto sample = [&] {
    mechanics::HemodynamicSample s = beat.sample();
    auto mean_tension = [&](const std::vector<int>& nodes) {
      double sum = 0;
      for (int i : nodes) sum += beat.tension_kPa()[i];
      return sum / static_cast<double>(std::max<size_t>(1, nodes.size()));
    };
    s.atria_active = mean_tension(atrial_nodes) > kAtrialSystoleTension_kPa;
    s.ventricles_active = mean_tension(ventricular_nodes) > kVentricularSystoleTension_kPa;
    return s;
  };
  BeatRecord record;
  // The heart at the start of the cycle under way: the AV-plane descent, twist and apex shift of
  // each beat are measured from it (the inflated heart in the first).
  Eigen::Matrix3Xd cycle_start = x_start;
  auto beat_state = [&] {
    io::StateArrays state;
    beat.save_state(state);
    record.save(state);
    state.put("beat.diastatic_points_mm", Eigen::VectorXd(x_start.reshaped()));
    state.put("beat.cycle_start_points_mm", Eigen::VectorXd(cycle_start.reshaped()));
    state.put("beat.reference_points_mm", Eigen::VectorXd(h.problem.mesh.points.reshaped()));
    for (const auto& [name, value] : reload_metrics) state.put(kReloadMetric + name, value);
    return state;
  };
  if (saved) {
    beat.load_state(*saved);
    record.load(*saved);
    if (reloaded_from_cache) { // the inflation is cached, the circulation's start is not
      coupling.set_circulation_state(circulation_start);
      record.samples = {sample()};
    }
    if (saved->contains("beat.cycle_start_points_mm")) // not in checkpoints of before
      cycle_start = saved->vector("beat.cycle_start_points_mm", 3 * n_solid).reshaped(3, n_solid);
    say(reloaded_from_cache
            ? "inflated state from " + reload_cache.file().string()
            : "restarted from " + restart_from + " at " + std::to_string(beat.time_ms()) + " ms");
  } else {
    record.samples = {sample()};
    if (use_reload_cache) try {
        reload_cache.store(beat_state());
      } catch (const Error& e) {
        say(std::string("the inflated state was not cached: ") + e.what());
      }
  }
  const double checkpoint_every = cfg.get_double("beat.checkpoint_every_ms");
  auto write_checkpoint = [&] { beat_state().write(run.file("checkpoint.h5")); };

  const HeartMotion motion(imaged, model.apex_mm, model.long_axis);
  // Displacements from the imaged geometry: what the conductor and the static variants move by.
  io::XdmfWriter heart_series(run.file("heart.xdmf"), imaged, true);
  io::XdmfWriter vm_series(run.file("vm.xdmf"), model.ep, true);
  auto write_frames = [&](double t, const Eigen::Matrix3Xd& x, bool heart_frame, bool vm_frame) {
    const Eigen::Matrix3Xd u = x - imaged.points;
    if (heart_frame) heart_series.write_frame(t, {{"displacement_mm", u}}, {}, &x);
    if (vm_frame) {
      const Eigen::Matrix3Xd y = model.ep.points + located.displacement_at_ep(u);
      vm_series.write_frame(t,
                            {{"vm_mV", ep.potential_mV().transpose()},
                             {"tension_kPa", beat.tension_kPa().transpose()},
                             {"fibre_stretch", beat.fibre_stretch().transpose()}},
                            {}, &y);
    }
  };
  std::unique_ptr<DynamicTorso> torso;
  if (with_torso) {
    RunFolder::Stage stage(run, "torso_setup");
    torso = std::make_unique<DynamicTorso>(model, cfg, heart, located, imaged, run);
  }
  const bool overlap_torso = cfg.get_bool("beat.overlap_torso");
  auto record_ecg = [&](double t, const Eigen::Matrix3Xd& x, bool overlap) {
    if (torso) torso->start(t, x - imaged.points, ep.potential_mV(), overlap);
  };
  std::vector<mechanics::HemodynamicSample>& samples = record.samples;
  const double t_first = beat.time_ms();
  if (!restart_from.empty()) {
    // The frames of the run restarted from that come before this one's: the series then cover
    // the whole beat, as its traces and metrics do.
    std::string taken;
    for (auto [name, series] : {std::pair{"heart.xdmf", &heart_series}, {"vm.xdmf", &vm_series}})
      if (std::filesystem::exists(restart_folder / name))
        taken += " " +
                 std::to_string(series->append_frames_before(io::XdmfReader(restart_folder / name),
                                                             t_first - 1e-6)) +
                 " " + name;
    say("frames before the restart from " + restart_folder.string() + ":" +
        (taken.empty() ? std::string(" none") : taken));
  }
  write_frames(t_first, solid.current_points(), true, true);
  // The ECG frames are uniform from the beat's start on (a restart between two records its first
  // at the next one), so their interval must be a whole number of steps.
  const double ecg_every = cfg.get_double("beat.output_every_ms");
  if (const double n = ecg_every / settings.dt_ms; std::abs(n - std::round(n)) > 1e-9 || n < 0.5)
    throw Error("beat.output_every_ms: must be a whole number of mech.dt_ms steps (" +
                std::to_string(settings.dt_ms) + " ms)");
  // Steps are dt apart: a step is on the grid of `every` when it is within dt of a multiple.
  auto on_grid = [&](double t, double every) {
    return std::fmod(t + 1e-6, every) < settings.dt_ms - 1e-9;
  };
  if (torso && !restart_from.empty())
    say(torso->resume(restart_folder, std::ceil((t_first - 1e-6) / ecg_every) * ecg_every,
                      ecg_every));
  try {
    if (on_grid(t_first, ecg_every)) record_ecg(t_first, solid.current_points(), false);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) +
                " (the first frame, after the passive inflation: an epicardium through the "
                "pericardial cavity wall intersects it: is mech.pericardium none?)");
  }
  const double duration = cfg.get_double("beat.duration_ms"), period = loop.params().period_ms;
  const PeriodicCriterion periodic{cfg.get_double("beat.periodic_volume_ml"),
                                   cfg.get_double("beat.periodic_pressure_mmhg")};
  const double heart_every = cfg.get_double("mech.output_every_ms"),
               vm_every = cfg.get_double("beat.vm_every_ms");
  const int steps =
      std::max(0, static_cast<int>(std::ceil((duration - t_first) / settings.dt_ms - 1e-9)));
  double& ep_s = cost.ep_s;
  double& tension_s = cost.tension_s;
  double& mech_s = cost.mechanics_s;
  std::string failure;
  const long factorizations_before = solid.factorizations();
  const double factorization_s_before = solid.factorization_seconds(),
               assembly_s_before = solid.assembly_seconds(),
               linear_s_before = solid.linear_solve_seconds();
  const int overlap_blas_threads = cfg.get_int("beat.overlap_blas_threads");
  std::optional<ScopedBlasThreads> blas_threads;
  if (torso && overlap_torso && overlap_blas_threads > 0)
    blas_threads.emplace(overlap_blas_threads);
  for (int k = 0; k < steps; ++k) {
    const ElectromechanicalStep r = beat.step();
    ep_s += r.ep_s, tension_s += r.tension_s, mech_s += r.mechanics_s;
    cost.circulation_s += r.circulation_s;
    record.newton_iterations += r.newton_iterations, record.cuts += r.cuts;
    if (!r.converged) {
      failure = r.failure;
      break;
    }
    samples.push_back(sample());
    const double t = beat.time_ms();
    const Eigen::Matrix3Xd x = solid.current_points();
    const Eigen::Matrix3Xd& x0 = cycle_start;
    const SolidSolver::JacobianMinimum J = solid.min_jacobian();
    record.note_det_F(J.det_F, J.cell, t);
    record.avpd_lv_mm = std::max(record.avpd_lv_mm, motion.descent(motion.lv(), x0, x));
    record.avpd_rv_mm = std::max(record.avpd_rv_mm, motion.descent(motion.rv(), x0, x));
    record.avpd_septum_mm = std::max(record.avpd_septum_mm, motion.descent(motion.septum(), x0, x));
    if (samples.back().volume_mL[mechanics::ClosedLoopCirculation::LV] < record.esv_mL) {
      record.esv_mL = samples.back().volume_mL[mechanics::ClosedLoopCirculation::LV];
      record.twist_apex_deg = motion.rotation_deg(motion.apical(), x0, x);
      record.twist_base_deg = motion.rotation_deg(motion.basal(), x0, x);
      record.apex_shift_mm = -motion.descent(motion.apical(), x0, x);
    }
    // The next sample starts a beat: its motion is measured from here, so that the metrics are
    // the last beat's, as the haemodynamic ones are.
    if (k + 1 < steps &&
        mechanics::beat_index(t + settings.dt_ms, period) != mechanics::beat_index(t, period)) {
      cycle_start = x;
      record.reset_motion();
    }
    auto due = [&](double every) { return on_grid(t, every) || k + 1 == steps; };
    write_frames(t, x, due(heart_every), due(vm_every));
    // The traces, figures and metrics so far, so that an interrupted beat keeps them.
    if (due(heart_every)) report_beats(run, samples, period, periodic);
    if (checkpoint_every > 0 && due(checkpoint_every)) write_checkpoint();
    if (on_grid(t, ecg_every)) {
      // The time the beat waits for the torso (with overlap_torso, for the frame before).
      const auto frame_start = std::chrono::steady_clock::now();
      try {
        record_ecg(t, x, overlap_torso);
      } catch (const Error& e) {
        failure = e.what();
      }
      cost.torso_s += seconds_since(frame_start);
      if (!failure.empty()) break;
    }
    if (!quiet) { // a line per step: on the built-in heart a step takes seconds to minutes
      Eigen::Index lo = 0, hi = 0, top = 0;
      const double t_max = beat.tension_kPa().maxCoeff(&top);
      const double s_min = beat.fibre_stretch().minCoeff(&lo),
                   s_max = beat.fibre_stretch().maxCoeff(&hi);
      Eigen::Index fast = 0;
      const double rate = beat.fibre_stretch_rate().cwiseAbs().maxCoeff(&fast);
      std::fprintf(stderr,
                   "coupled beat %.1f ms: %d Newton iterations, %d cuts; EP %.1f s, tension "
                   "%.1f s, mechanics %.1f s, circulation %.2f s; LV %.1f mL at %.1f mmHg; "
                   "tension up to %.1f kPa (label %d), fibre stretch %.3f (label %d) to %.3f "
                   "(label %d), |rate| up to %.4f 1/ms (label %d)\n",
                   t, r.newton_iterations, r.cuts, r.ep_s, r.tension_s, r.mechanics_s,
                   r.circulation_s, samples.back().volume_mL[mechanics::ClosedLoopCirculation::LV],
                   samples.back().pressure_mmHg[mechanics::ClosedLoopCirculation::LV], t_max,
                   static_cast<int>(chamber(0, top)), s_min, static_cast<int>(chamber(0, lo)),
                   s_max, static_cast<int>(chamber(0, hi)), rate,
                   static_cast<int>(chamber(0, fast)));
    }
  }
  run.add_stage_time("ep", ep_s);
  run.add_stage_time("tension", tension_s);
  run.add_stage_time("mechanics", mech_s);
  run.add_stage_time("circulation", cost.circulation_s);
  cost.simulated_ms = beat.time_ms();
  cost.newton_iterations = record.newton_iterations;
  cost.factorizations = solid.factorizations() - factorizations_before;
  cost.factorization_s = solid.factorization_seconds() - factorization_s_before;
  cost.assembly_s = solid.assembly_seconds() - assembly_s_before;
  cost.solve_s = solid.linear_solve_seconds() - linear_s_before - cost.factorization_s;
  report_beats(run, samples, period, periodic);
  if (torso) {
    const auto frame_start = std::chrono::steady_clock::now();
    try {
      torso->wait(); // the last frame
    } catch (const Error& e) {
      if (failure.empty()) failure = e.what();
    }
    cost.torso_s += seconds_since(frame_start);
    torso->finish(cfg, run);
  }
  // Where the solid is most compressed now and was over the run: a collapsing element is a first
  // suspect of a stall.
  const SolidSolver::JacobianMinimum lowest_J = solid.min_jacobian();
  const int lowest_J_label = lowest_J.cell < 0 ? -1 : h.problem.mesh.labels[lowest_J.cell];
  record.note_det_F(lowest_J.det_F, lowest_J.cell, beat.time_ms());
  const int run_lowest_label =
      record.min_det_F_cell < 0 ? -1 : h.problem.mesh.labels[record.min_det_F_cell];
  run.set_metrics({{"apex_shift_mm", record.apex_shift_mm},
                   {"avpd_lv_mm", record.avpd_lv_mm},
                   {"avpd_rv_mm", record.avpd_rv_mm},
                   {"avpd_septum_mm", record.avpd_septum_mm},
                   {"twist_apex_deg", record.twist_apex_deg},
                   {"twist_base_deg", record.twist_base_deg},
                   {"mech_unknowns", solid.num_dofs()},
                   {"coupling_steps", static_cast<int>(samples.size()) - 1},
                   {"newton_iterations", record.newton_iterations},
                   {"mech_factorizations", static_cast<double>(cost.factorizations)},
                   {"mech_factorization_s", cost.factorization_s},
                   {"mech_assembly_s", cost.assembly_s},
                   {"mech_solve_s", cost.solve_s},
                   {"step_cuts", record.cuts},
                   {"min_det_F", record.min_det_F},
                   {"min_det_F_label", run_lowest_label},
                   {"min_det_F_ms", record.min_det_F_ms},
                   {"final_min_det_F", lowest_J.det_F},
                   {"seconds_per_simulated_ms",
                    (ep_s + tension_s + mech_s + cost.circulation_s + cost.torso_s) /
                        std::max(1e-9, beat.time_ms() - t_first)}});
  if (!failure.empty())
    throw Error("coupled beat stopped at " + std::to_string(beat.time_ms()) + " ms (" + failure +
                "; smallest det F " + std::to_string(lowest_J.det_F) + " in solid cell " +
                std::to_string(lowest_J.cell) + ", label " + std::to_string(lowest_J_label) +
                "); the outputs up to there are written");
  return cost;
}

} // namespace beatfield

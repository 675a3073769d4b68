#include "studies/static_vs_dynamic.hpp"

#include "core/error.hpp"
#include "core/io/xdmf.hpp"
#include "ecg/bspm_plot.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/ecg_plot.hpp"
#include "ecg/fiducials.hpp"
#include "ecg/wave_measures.hpp"
#include "studies/coupled_beat.hpp"
#include "studies/heart_mechanics.hpp"
#include "studies/line_chart.hpp"
#include "studies/model_cache.hpp"
#include "studies/static_variants.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <utility>

namespace beatfield {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kWaves[] = {"p", "qrs", "t"};
const char* const kWaveTitles[] = {"P wave", "QRS", "T wave"};

// Samples shown and compared per wave: its window, the T wave from the QRS offset through the
// end of its tangent search.
std::pair<int, int> compared_samples(const ecg::WaveWindows& w, int wave) {
  if (wave == ecg::kT) return {w.hi[ecg::kQrs], w.search_end[ecg::kT]};
  return {w.lo[wave], w.hi[wave]};
}

double pct(double value, double reference) {
  return 100 * (value - reference) / std::abs(reference);
}

// T-wave amplitude per body-surface node (signed largest deviation from the node's PR-segment
// median, in the dynamic T window).
Eigen::VectorXd t_amplitude_map(const Eigen::MatrixXd& bspm, const ecg::WaveWindows& w,
                                const ecg::BeatFiducials& f) {
  Eigen::VectorXd amp(bspm.rows());
  for (Eigen::Index i = 0; i < bspm.rows(); ++i) {
    std::vector<double> pr;
    for (int k = f.pr_begin; k < f.pr_end && k < bspm.cols(); ++k) pr.push_back(bspm(i, k));
    std::nth_element(pr.begin(), pr.begin() + pr.size() / 2, pr.end());
    const double base = pr.empty() ? 0 : pr[pr.size() / 2];
    double best = 0;
    for (int k = w.lo[ecg::kT]; k <= w.hi[ecg::kT] && k < bspm.cols(); ++k)
      if (std::abs(bspm(i, k) - base) > std::abs(best)) best = bspm(i, k) - base;
    amp[i] = best;
  }
  return amp;
}

struct Configuration {
  std::string name;
  ecg::EcgRecord leads;
  Eigen::MatrixXd bspm_mV; // body nodes x frames
  ecg::WaveMeasures table;
};

void write_tables(const std::vector<Configuration>& c, const ecg::WaveWindows& w, RunFolder& run) {
  std::ofstream amp(run.file("wave_amplitudes.csv")), end(run.file("wave_ends.csv")),
      rms(run.file("rms_difference.csv")), md(run.file("static_vs_dynamic.md"));
  amp << "wave,lead,configuration,amplitude_mv,difference_mv,difference_pct\n";
  end << "wave,lead,configuration,end_ms,difference_ms\n";
  rms << "wave,lead,configuration,rms_difference_mv\n";
  const char* end_origin[] = {"from the sinus node stimulus",
                              "from the earliest ventricular activation",
                              "from the earliest ventricular activation"};
  md << "# Static vs dynamic ECG\n\nDynamic: the contracting heart, layer remeshed every frame. "
        "Static: the same Vm on the geometry of one frame.\n";
  for (size_t s = 1; s < c.size(); ++s)
    md << "- " << c[s].name << ": " << c[s].leads.source << "\n";
  nlohmann::json metrics;
  char buf[160];
  for (int v = 0; v < 3; ++v) {
    md << "\n## " << kWaveTitles[v] << " amplitude (mV; differences against dynamic)\n\n| lead | "
       << "dynamic |";
    for (size_t s = 1; s < c.size(); ++s) md << ' ' << c[s].name << " | diff | % |";
    md << "\n|---|---|";
    for (size_t s = 1; s < c.size(); ++s) md << "---|---|---|";
    md << '\n';
    for (int lead = 0; lead < 12; ++lead) {
      const std::string& name = ecg::kTwelveLeads[static_cast<size_t>(lead)];
      const double d = c[0].table.amplitude_mV[v][lead];
      std::snprintf(buf, sizeof buf, "| %s | %.3f |", name.c_str(), d);
      md << buf;
      for (size_t s = 0; s < c.size(); ++s) {
        const double a = c[s].table.amplitude_mV[v][lead];
        const std::string key = std::string(kWaves[v]) + "_amp_" + name + "_" + c[s].name;
        metrics[key + "_mv"] = a;
        amp << kWaves[v] << ',' << name << ',' << c[s].name << ',' << a;
        if (s == 0) {
          amp << ",0,0\n";
          continue;
        }
        metrics[key + "_pct"] = pct(a, d);
        amp << ',' << a - d << ',' << pct(a, d) << '\n';
        std::snprintf(buf, sizeof buf, " %.3f | %+.3f | %+.1f |", a, a - d, pct(a, d));
        md << buf;
      }
      md << '\n';
    }
    md << "\n## " << kWaveTitles[v] << " end (ms " << end_origin[v]
       << "; tangent method; differences against dynamic)\n\n| lead | dynamic |";
    for (size_t s = 1; s < c.size(); ++s) md << ' ' << c[s].name << " | diff |";
    md << "\n|---|---|";
    for (size_t s = 1; s < c.size(); ++s) md << "---|---|";
    md << '\n';
    for (int lead = 0; lead < 12; ++lead) {
      const std::string& name = ecg::kTwelveLeads[static_cast<size_t>(lead)];
      const double d = c[0].table.end_ms[v][lead];
      std::snprintf(buf, sizeof buf, "| %s | %.1f |", name.c_str(), d);
      md << buf;
      for (size_t s = 0; s < c.size(); ++s) {
        const double e = c[s].table.end_ms[v][lead];
        metrics[std::string(kWaves[v]) + "_end_" + name + "_" + c[s].name + "_ms"] = e;
        end << kWaves[v] << ',' << name << ',' << c[s].name << ',' << e << ',' << e - d << '\n';
        if (s == 0) continue;
        std::snprintf(buf, sizeof buf, " %.1f | %+.1f |", e, e - d);
        md << buf;
      }
      md << '\n';
    }
    md << "\n## " << kWaveTitles[v] << ": RMS difference against dynamic (mV)\n\n| lead |";
    for (size_t s = 1; s < c.size(); ++s) md << ' ' << c[s].name << " |";
    md << "\n|---|";
    for (size_t s = 1; s < c.size(); ++s) md << "---|";
    md << '\n';
    const auto [lo, hi] = compared_samples(w, v);
    for (int lead = 0; lead < 12; ++lead) {
      const std::string& name = ecg::kTwelveLeads[static_cast<size_t>(lead)];
      md << "| " << name << " |";
      for (size_t s = 1; s < c.size(); ++s) {
        const double r = ecg::rms_difference(c[s].leads, c[0].leads, lead, lo, hi);
        metrics["rms_" + std::string(kWaves[v]) + "_" + name + "_" + c[s].name + "_mv"] = r;
        rms << kWaves[v] << ',' << name << ',' << c[s].name << ',' << r << '\n';
        std::snprintf(buf, sizeof buf, " %.4f |", r);
        md << buf;
      }
      md << '\n';
    }
  }
  run.set_metrics(metrics);
}

// Lead overlays of the configurations in each wave's window, the dynamic beat's phases shaded.
void write_overlays(const std::vector<Configuration>& c, const ecg::WaveWindows& w,
                    const VolumeCurve& curve, RunFolder& run) {
  const double ms = 1000.0 / c[0].leads.fs_hz;
  const char* files[] = {"overlay_p.png", "overlay_qrs.png", "overlay_t.png"};
  const std::vector<std::string> phases = {"atrial_contraction", "isovolumic_contraction",
                                           "ejection", "isovolumic_relaxation", "filling"};
  for (int v = 0; v < 3; ++v) {
    const auto [lo, hi] = compared_samples(w, v);
    std::vector<ChartBand> bands;
    for (size_t k = 0; k + 1 < curve.t_ms.size(); ++k) {
      const double a = std::max(curve.t_ms[k], lo * ms), b = std::min(curve.t_ms[k + 1], hi * ms);
      if (b <= a) continue;
      const auto it = std::find(phases.begin(), phases.end(), curve.phase[k]);
      const int shade = static_cast<int>(it - phases.begin());
      if (!bands.empty() && bands.back().label == curve.phase[k] && bands.back().x1 >= a)
        bands.back().x1 = b;
      else
        bands.push_back({a, b, curve.phase[k], shade});
    }
    std::vector<LineChart> panels;
    for (int lead = 0; lead < 12; ++lead) {
      LineChart p;
      p.title =
          std::string(kWaveTitles[v]) + ", lead " + ecg::kTwelveLeads[static_cast<size_t>(lead)];
      p.x_label = "t (ms)", p.y_label = "mV", p.bands = bands;
      for (const Configuration& s : c) {
        ChartSeries line{s.name, {}, {}};
        for (int k = lo; k <= hi; ++k)
          line.x.push_back(k * ms), line.y.push_back(s.leads.mV(k, lead));
        p.series.push_back(std::move(line));
      }
      panels.push_back(std::move(p));
    }
    write_line_charts(run.file(files[v]), panels);
  }
  // The amplitude tables as a figure: per wave, amplitude against lead number.
  std::vector<LineChart> tables;
  for (int v = 0; v < 3; ++v) {
    LineChart p;
    p.title = std::string(kWaveTitles[v]) +
              " amplitude per lead (1-12: I, II, III, aVR, aVL, aVF, V1-V6)";
    p.x_label = "lead", p.y_label = "mV";
    for (const Configuration& s : c) {
      ChartSeries line{s.name, {}, {}};
      for (int lead = 0; lead < 12; ++lead)
        line.x.push_back(lead + 1), line.y.push_back(s.table.amplitude_mV[v][lead]);
      p.series.push_back(std::move(line));
    }
    tables.push_back(std::move(p));
  }
  write_line_charts(run.file("wave_amplitudes.png"), tables);
}

void write_t_maps(const std::vector<Configuration>& c, const SurfaceMesh& body,
                  const ecg::WaveWindows& w, const ecg::BeatFiducials& f,
                  const data::HeartModel& model, RunFolder& run) {
  std::vector<ecg::MapMarker> markers;
  for (const auto& e : model.electrodes) markers.push_back({e.name, e.position_mm});
  const Eigen::VectorXd dyn = t_amplitude_map(c[0].bspm_mV, w, f);
  const double range = dyn.cwiseAbs().maxCoeff();
  ecg::write_bspm_png(
      run.file("bspm_t_amplitude_dynamic.png"),
      ecg::draw_bspm(body, dyn, range, range / 10, markers, "T-wave amplitude, dynamic (mV)"));
  for (size_t s = 1; s < c.size(); ++s) {
    const Eigen::VectorXd a = t_amplitude_map(c[s].bspm_mV, w, f);
    Eigen::VectorXd d(a.size());
    for (Eigen::Index i = 0; i < a.size(); ++i)
      d[i] = std::abs(dyn[i]) < 0.5 ? kNaN : pct(a[i], dyn[i]);
    double top = 1;
    for (Eigen::Index i = 0; i < d.size(); ++i)
      if (std::isfinite(d[i])) top = std::max(top, std::abs(d[i]));
    ecg::write_bspm_png(run.file("bspm_t_difference_" + c[s].name + ".png"),
                        ecg::draw_bspm(body, d, top, top / 5, markers,
                                       "T amplitude, " + c[s].name +
                                           " vs dynamic (%; grey: "
                                           "|T| < 0.5 mV)"));
    ecg::write_bspm_png(run.file("bspm_t_amplitude_" + c[s].name + ".png"),
                        ecg::draw_bspm(body, a, range, range / 10, markers,
                                       "T-wave amplitude, " + c[s].name + " (mV)"));
  }
}

} // namespace

void run_static_vs_dynamic(const Config& cfg, RunFolder& run, bool quiet,
                           const std::optional<std::filesystem::path>& dynamic_run) {
  auto say = [quiet](const std::string& s) {
    if (!quiet) std::printf("%s\n", s.c_str());
  };
  std::filesystem::path dyn = run.path();
  if (dynamic_run) {
    dyn = *dynamic_run;
  } else {
    say("the dynamic beat (contracting heart, layer remeshed every frame)");
    run_coupled_beat(cfg, run, quiet, true);
  }
  for (const char* f :
       {"leads.csv", "circulation.csv", "heart.xdmf", "vm_frames.xdmf", "bspm.xdmf"})
    if (!std::filesystem::exists(dyn / f))
      throw FileError(dyn / f, "is missing: the static variants need a run of the dynamic `beat`");

  data::HeartModel model;
  {
    RunFolder::Stage stage(run, "model");
    model = cached_model(cfg, quiet);
  }
  const HeartSolid solid = heart_solid(model, heart_tissue(cfg));
  const ElectromechanicalMapping mapping(model.ep, solid.problem.mesh, Eigen::Matrix3Xd(3, 0), 0);
  const ConductorMotionMap motion(model, mapping, solid.problem.mesh,
                                  cfg.get_string("forward.passive_tissue_motion") == "solid");
  // The dynamic run's calibrated monodomain conductivities, so the static conductors are its own.
  const std::filesystem::path metrics_file = dyn / "metrics.json";
  std::ifstream metrics_in(metrics_file);
  if (!metrics_in) throw FileError(metrics_file, "cannot be read");
  const nlohmann::json m = nlohmann::json::parse(metrics_in, nullptr, false);
  auto sigma = [&](const std::string& part) {
    const std::string along = "forward_sigma_m_" + part + "_along_S_per_m",
                      across = "forward_sigma_m_" + part + "_across_S_per_m";
    if (!m.is_object() || !m.contains(along) || !m.contains(across))
      throw FileError(metrics_file,
                      "has no " + along + " and " + across + " (not a run of the dynamic `beat`?)");
    return bidomain_from_monodomain(m[along].get<double>(), m[across].get<double>());
  };
  MovingTorsoForward forward(model, cfg, sigma("ventricles"), sigma("atria"));

  const io::XdmfReader heart_frames(dyn / "heart.xdmf"), vm(dyn / "vm_frames.xdmf"),
      bspm(dyn / "bspm.xdmf");
  const VolumeCurve curve = read_volume_curve(dyn / "circulation.csv");
  const std::array<double, 3> given = {cfg.get_double("study.enddiastatic_ms"),
                                       cfg.get_double("study.enddiastolic_ms"),
                                       cfg.get_double("study.endsystolic_ms")};
  std::array<double, 3> wanted;
  for (int k = 0; k < 3; ++k) wanted[k] = given[k] >= 0 ? given[k] : kNaN;
  const std::vector<VariantFrame> frames = variant_frames(curve, heart_frames.times(), wanted);

  std::vector<Configuration> configs(1);
  configs[0].name = "dynamic";
  configs[0].leads = ecg::read_ecg_csv(dyn / "leads.csv").twelve_leads();
  configs[0].bspm_mV.resize(forward.body_surface().num_points(), bspm.frames());
  for (int k = 0; k < bspm.frames(); ++k)
    configs[0].bspm_mV.col(k) = bspm.field(k, "phi_mV").row(0).transpose();
  if (configs[0].leads.num_samples() != vm.frames())
    throw FileError(dyn / "leads.csv", "has " + std::to_string(configs[0].leads.num_samples()) +
                                           " samples but vm_frames.xdmf " +
                                           std::to_string(vm.frames()) + " frames");
  nlohmann::json moved_frames = nlohmann::json::array(); // variants on a frame next to theirs
  for (const VariantFrame& wanted : frames) {
    RunFolder::Stage stage(run, "static_" + wanted.name);
    std::vector<std::string> failed;
    const VariantFrame f = move_to_variant_frame(
        forward, wanted, heart_frames.times(),
        [&](int k) { return motion.motion(heart_frames.field(k, "displacement_mm")); }, failed);
    say("static " + f.name + ": the geometry at " + std::to_string(f.t_ms) + " ms");
    if (!failed.empty()) {
      for (const std::string& why : failed)
        std::fprintf(stderr, "warning: static %s: the conductor could not be built at the %s\n",
                     f.name.c_str(), why.c_str());
      moved_frames.push_back(
          {{"variant", f.name}, {"wanted_ms", wanted.t_ms}, {"t_ms", f.t_ms}, {"because", failed}});
      run.set_info("static_frames_moved", moved_frames);
    }
    StaticVariant s = evaluate_static_variant(forward, vm, f);
    ecg::write_ecg_csv(run.file("leads_" + f.name + ".csv"), s.leads);
    run.set_metric("frame_" + f.name + "_ms", f.t_ms);
    configs.push_back({f.name, std::move(s.leads), std::move(s.bspm_mV), {}});
  }

  const ecg::EcgRecord& d = configs[0].leads;
  const ecg::BeatFiducials fid = ecg::find_fiducials(d);
  const ecg::WaveWindows w = ecg::wave_windows(fid, d.num_samples(), d.fs_hz);
  const double v0 = cfg.get_double("beat.av_delay_ms"); // earliest ventricular activation
  for (Configuration& c : configs)
    c.table = ecg::measure_waves(c.leads, w, ecg::find_fiducials(c.leads, fid.r_index).baseline_mV,
                                 {0, v0, v0});
  write_tables(configs, w, run);
  write_overlays(configs, w, curve, run);
  write_t_maps(configs, forward.body_surface(), w, fid, model, run);
  std::vector<ecg::PlotTrace> traces;
  for (const Configuration& c : configs) traces.push_back({&c.leads, c.name});
  ecg::plot_twelve_leads(run.file("ecg_static_vs_dynamic.png"), traces,
                         "beatfield study static-vs-dynamic: " + model.name);
}

} // namespace beatfield

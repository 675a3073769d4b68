#include "studies/ecg_validation.hpp"

#include "core/error.hpp"
#include "ecg/beat_comparison.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/ecg_plot.hpp"
#include "ecg/r_peaks.hpp"
#include "ecg/signal_filters.hpp"
#include "ecg/wfdb.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace beatfield {
namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

std::string fmt(double v, const char* f = "%.3f") {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

ecg::ComparisonSettings comparison_settings(const Config& c) {
  return {c.get_string("validate.alignment"), c.get_double("validate.max_lag_ms"),
          c.get_string("validate.normalisation")};
}

void write_outputs(const ecg::BeatComparison& cmp, const std::string& ref_label, RunFolder& run) {
  // Machine-readable metrics, flat keys with units.
  nlohmann::json m;
  m["alignment_lag_ms"] = cmp.lag_ms;
  m["overlap_ms"] = cmp.overlap_ms;
  m["r_mean_einthoven"] = cmp.r_mean_einthoven;
  m["r_mean_wilson"] = cmp.r_mean_wilson;
  m["r_mean_9"] = cmp.r_mean_9;
  m["r_mean_12"] = cmp.r_mean_12;
  m["qrs_sim_ms"] = cmp.sim.qrs_duration_ms;
  m["qrs_ref_ms"] = cmp.ref.qrs_duration_ms;
  m["qrs_diff_ms"] = cmp.sim.qrs_duration_ms - cmp.ref.qrs_duration_ms;
  std::ofstream csv(run.file("metrics.csv"));
  csv << "lead,r,rmse,qt_sim_ms,qt_ref_ms,qt_diff_ms,t_amp_sim,t_amp_ref,t_amp_diff,t_end_diff_"
         "ms\n";
  std::string table = "| lead | r | RMSE | QT sim (ms) | QT ref (ms) | QT diff (ms) | T amp sim | "
                      "T amp ref | T end diff (ms) |\n"
                      "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& l : cmp.leads) {
    const double qt_diff = l.qt_sim_ms - l.qt_ref_ms, amp_diff = l.t_amp_sim - l.t_amp_ref,
                 end_diff = l.t_end_sim_ms - l.t_end_ref_ms;
    m["r_" + l.lead] = l.r;
    m["rmse_" + l.lead] = l.rmse;
    m["qt_sim_" + l.lead + "_ms"] = number(l.qt_sim_ms);
    m["qt_ref_" + l.lead + "_ms"] = number(l.qt_ref_ms);
    m["qt_diff_" + l.lead + "_ms"] = number(qt_diff);
    m["t_amp_diff_" + l.lead] = number(amp_diff);
    m["t_end_diff_" + l.lead + "_ms"] = number(end_diff);
    csv << l.lead << "," << l.r << "," << l.rmse << "," << fmt(l.qt_sim_ms) << ","
        << fmt(l.qt_ref_ms) << "," << fmt(qt_diff) << "," << fmt(l.t_amp_sim) << ","
        << fmt(l.t_amp_ref) << "," << fmt(amp_diff) << "," << fmt(end_diff) << "\n";
    table += "| " + l.lead + " | " + fmt(l.r) + " | " + fmt(l.rmse) + " | " +
             fmt(l.qt_sim_ms, "%.0f") + " | " + fmt(l.qt_ref_ms, "%.0f") + " | " +
             fmt(qt_diff, "%.0f") + " | " + fmt(l.t_amp_sim) + " | " + fmt(l.t_amp_ref) + " | " +
             fmt(end_diff, "%.0f") + " |\n";
  }
  run.set_metrics(m);
  std::ofstream md(run.file("report.md"));
  md << "# Simulated vs " << ref_label << "\n\n"
     << "Pearson r (traces normalised as set in [validate], aligned by " << fmt(cmp.lag_ms, "%.0f")
     << " ms over " << fmt(cmp.overlap_ms, "%.0f") << " ms):\n\n"
     << "| Einthoven (I-III) | Wilson (V1-V6) | those 9 | all 12 |\n|---|---|---|---|\n| "
     << fmt(cmp.r_mean_einthoven) << " | " << fmt(cmp.r_mean_wilson) << " | " << fmt(cmp.r_mean_9)
     << " | " << fmt(cmp.r_mean_12) << " |\n\n"
     << "Reference study (Moss et al. 2021, simulated vs measured): 0.882 / 0.867 / 0.872.\n\n"
     << "QRS duration: simulated " << fmt(cmp.sim.qrs_duration_ms, "%.0f") << " ms, reference "
     << fmt(cmp.ref.qrs_duration_ms, "%.0f")
     << " ms. QT by the tangent method, from QRS onset; T amplitudes in the "
     << "normalised units of the traces.\n\n"
     << table << "\n![overlay](overlay.png)\n";
  ecg::EcgRecord both = cmp.ref_normalised;
  both.leads.clear();
  both.mV.resize(cmp.ref_normalised.num_samples(), 24);
  for (int k = 0; k < 12; ++k) {
    both.mV.col(k) = cmp.sim_normalised.mV.col(k);
    both.mV.col(12 + k) = cmp.ref_normalised.mV.col(k);
    both.leads.push_back("sim_" + ecg::kTwelveLeads[k]);
  }
  for (int k = 0; k < 12; ++k) both.leads.push_back("ref_" + ecg::kTwelveLeads[k]);
  ecg::write_ecg_csv(run.file("aligned_beats.csv"), both);
  std::vector<std::string> notes;
  for (const auto& l : cmp.leads) notes.push_back("r = " + fmt(l.r, "%.2f"));
  ecg::plot_twelve_leads(run.file("overlay.png"),
                         {{&cmp.ref_normalised, ref_label}, {&cmp.sim_normalised, "simulated"}},
                         "beatfield validate: r mean (9 leads) = " + fmt(cmp.r_mean_9), notes);
}

} // namespace

ecg::EcgRecord load_leads(const std::filesystem::path& source) {
  if (std::filesystem::is_directory(source)) {
    const auto csv = source / "leads.csv";
    if (!std::filesystem::exists(csv)) throw FileError(source, "run folder has no leads.csv");
    return ecg::read_ecg_csv(csv);
  }
  if (source.extension() == ".csv") return ecg::read_ecg_csv(source);
  return ecg::read_wfdb(source);
}

ecg::MedianBeat measured_median_beat(const ecg::EcgRecord& measured, const Config& cfg,
                                     double target_fs) {
  ecg::EcgRecord r = measured.twelve_leads();
  const double notch_hz = cfg.get_double("validate.notch_hz");
  for (Eigen::Index c = 0; c < r.mV.cols(); ++c) {
    Eigen::VectorXd x = r.mV.col(c);
    if (cfg.get_bool("validate.baseline_removal")) x = ecg::remove_baseline(x, r.fs_hz);
    if (notch_hz > 0 && notch_hz < r.fs_hz / 2) x = ecg::notch(x, r.fs_hz, notch_hz);
    r.mV.col(c) = x;
  }
  ecg::MedianBeat m = ecg::median_beat(r, ecg::detect_r_peaks(r));
  m.r_index = static_cast<int>(std::lround(m.r_index * target_fs / m.beat.fs_hz));
  m.beat.mV = ecg::resample(m.beat.mV, m.beat.fs_hz, target_fs);
  m.beat.fs_hz = target_fs;
  return m;
}

void run_validation(const std::filesystem::path& reference, bool reference_is_run,
                    const std::filesystem::path& sim_path, const Config& cfg, RunFolder& run) {
  const ecg::EcgRecord sim = load_leads(sim_path).twelve_leads();
  ecg::EcgRecord ref;
  int ref_r = -1;
  std::string label = "reference run";
  if (reference_is_run) {
    ref = load_leads(reference).twelve_leads();
    ref.mV = ecg::resample(ref.mV, ref.fs_hz, sim.fs_hz);
    ref.fs_hz = sim.fs_hz;
  } else {
    RunFolder::Stage stage(run, "measured_preparation");
    const ecg::MedianBeat m = measured_median_beat(load_leads(reference), cfg, sim.fs_hz);
    ref = m.beat, ref_r = m.r_index, label = "measured median beat";
    run.set_metric("measured_hr_bpm", m.heart_rate_bpm);
    run.set_metric("measured_beats_used", m.beats_used);
    run.set_metric("measured_beats_detected", m.beats_found);
  }
  RunFolder::Stage stage(run, "comparison");
  write_outputs(ecg::compare_beats(sim, ref, ref_r, comparison_settings(cfg)), label, run);
}

} // namespace beatfield

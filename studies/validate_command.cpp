#include "ecg/ecg_csv.hpp"
#include "ecg/ecg_plot.hpp"
#include "ecg/wfdb.hpp"
#include "studies/command_options.hpp"
#include "studies/commands.hpp"
#include "studies/ecg_validation.hpp"

#include <iostream>

namespace beatfield {

void register_validate_command(CLI::App& app) {
  struct Args {
    CommandOptions opts;
    std::filesystem::path measured, sim, ref;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "compare a simulated beat with a measured ECG (or another run)");
  auto* measured = cmd->add_option("--measured", a->measured,
                                   "measured record: WFDB header/base name, or lead CSV");
  auto* ref = cmd->add_option("--ref", a->ref, "reference run folder (run-against-run comparison)");
  measured->excludes(ref);
  cmd->add_option("--sim", a->sim, "simulated run folder (its leads.csv) or lead CSV")->required();
  a->opts.add_to(*cmd);
  cmd->callback([a] {
    if (a->measured.empty() == a->ref.empty())
      throw CLI::ValidationError("give exactly one of --measured and --ref");
    const Config cfg = a->opts.resolve();
    RunFolder run("validate", a->opts.out, command_line());
    run.set_config(cfg);
    const bool against_run = !a->ref.empty();
    run.set_info("reference", (against_run ? a->ref : a->measured).string());
    run.set_info("simulation", a->sim.string());
    run_validation(against_run ? a->ref : a->measured, against_run, a->sim, cfg, run);
    run.finish("completed");
    std::cout << "run folder: " << run.path().string() << "\n";
  });

  // A run folder with leads from a measured record: its median beat.
  auto m = std::make_shared<Args>();
  auto* ecg = app.add_subcommand("ecg", "ECG utilities");
  ecg->require_subcommand(1);
  CLI::App* median = ecg->add_subcommand(
      "median-beat", "median beat of a measured 12-lead record, as a run folder");
  median->add_option("--measured", m->measured, "WFDB header/base name, or lead CSV")->required();
  m->opts.add_to(*median);
  median->callback([m] {
    const Config cfg = m->opts.resolve();
    RunFolder run("median-beat", m->opts.out, command_line());
    run.set_config(cfg);
    const ecg::EcgRecord rec = load_leads(m->measured);
    const ecg::MedianBeat beat = measured_median_beat(rec, cfg, rec.fs_hz);
    ecg::write_ecg_csv(run.file("leads.csv"), beat.beat);
    ecg::write_wfdb(run.file("leads"), beat.beat);
    ecg::plot_twelve_leads(run.file("leads.png"), {{&beat.beat, "median beat"}},
                           m->measured.filename().string());
    run.set_metric("measured_hr_bpm", beat.heart_rate_bpm);
    run.set_metric("measured_beats_used", beat.beats_used);
    run.set_metric("measured_beats_detected", beat.beats_found);
    run.finish("completed");
    std::cout << "run folder: " << run.path().string() << " (" << beat.beats_used << " of "
              << beat.beats_found << " beats, " << beat.heart_rate_bpm << " bpm)\n";
  });
}

} // namespace beatfield

#pragma once
#include "ecg/ecg_record.hpp"
#include "ecg/fiducials.hpp"

#include <string>
#include <vector>

namespace beatfield::ecg {

struct ComparisonSettings {
  std::string alignment = "xcorr";         // xcorr (best mean r within the lag window) or qrs-onset
  double max_lag_ms = 150;                 // xcorr: search window around QRS-onset alignment
  std::string normalisation = "lead-II-R"; // lead-II-R (reference study), zscore (per lead), none
};

struct LeadComparison {
  std::string lead;
  double r = 0, rmse = 0; // on the normalised, aligned overlap
  double qt_sim_ms, qt_ref_ms, t_amp_sim, t_amp_ref, t_end_sim_ms,
      t_end_ref_ms; // T amplitudes normalised
};

// Simulated beat against a reference beat (a measured median beat or another simulated run),
// both 12-lead at the same rate.
struct BeatComparison {
  std::vector<LeadComparison> leads; // kTwelveLeads order
  double r_mean_einthoven = 0, r_mean_wilson = 0, r_mean_9 = 0, r_mean_12 = 0;
  double lag_ms = 0; // reference time = simulated time + lag
  double overlap_ms = 0;
  BeatFiducials sim, ref;
  // The overlap window only, on the reference time axis (t0_ms: where it starts in the reference).
  EcgRecord sim_normalised, ref_normalised;
};

BeatComparison compare_beats(const EcgRecord& sim, const EcgRecord& ref, int ref_r_index,
                             const ComparisonSettings& settings);

} // namespace beatfield::ecg

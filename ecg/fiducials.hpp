#pragma once
#include "ecg/ecg_record.hpp"

#include <vector>

namespace beatfield::ecg {

// Wave boundaries of one beat (sample indices into it). QRS onset and offset are global (all
// leads): where the spatial velocity sum_leads |dV/dt| (10 ms smoothing) stays below 15% of its
// QRS maximum for 10 ms. T end per lead by the tangent method: the tangent at the steepest
// return slope after the T peak meets the isoelectric level (median of the 30-10 ms before QRS
// onset). Per-lead values are NaN where the T wave is flatter than 0.05 mV.
struct BeatFiducials {
  int r_index = 0, qrs_onset = 0, qrs_offset = 0;
  int pr_begin = 0, pr_end = 1; // the baseline segment [pr_begin, pr_end)
  double qrs_duration_ms = 0;
  std::vector<double> baseline_mV, r_amplitude_mV, t_amplitude_mV;
  std::vector<double> t_peak_ms, t_end_ms, qt_ms; // times from the beat start; QT from QRS onset
};

// End of a wave by the tangent method: where the tangent at the steepest slope back toward the
// baseline after `peak` (searched up to sample search_end) meets the baseline; fractional sample
// index, NaN when the signal never returns.
double tangent_end(const Eigen::VectorXd& x, double baseline_mV, int peak, int search_end);

// r_index < 0: the beat's QRS is located as the maximum of the spatial velocity.
BeatFiducials find_fiducials(const EcgRecord& beat, int r_index = -1);

} // namespace beatfield::ecg

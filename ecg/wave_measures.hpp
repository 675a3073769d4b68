#pragma once
#include "ecg/ecg_record.hpp"
#include "ecg/fiducials.hpp"

#include <array>
#include <vector>

namespace beatfield::ecg {

enum Wave { kP = 0, kQrs = 1, kT = 2 };

// Sample windows of the P, QRS and T waves of one beat, from its fiducials: P from the start to
// 30 ms before the QRS onset (the PR segment is the baseline), QRS between its onset and offset,
// T from 60 ms after the QRS offset to 600 ms after its onset. search_end: where the tangent
// search for each wave's end stops (QRS onset, QRS offset + 40 ms, T window + 100 ms).
struct WaveWindows {
  std::array<int, 3> lo, hi, search_end;
};
WaveWindows wave_windows(const BeatFiducials& f, int num_samples, double fs_hz);

// Per wave and lead (kTwelveLeads order of the record's columns): the signed amplitude (largest
// deviation from the lead's baseline in the window, mV) and the end (tangent method at the
// steepest return after that peak, ms from origin_ms of the wave; NaN for a T wave flatter than
// 0.05 mV or a wave that does not return).
struct WaveMeasures {
  std::array<std::array<double, 12>, 3> amplitude_mV, end_ms;
};
WaveMeasures measure_waves(const EcgRecord& beat, const WaveWindows& w,
                           const std::vector<double>& baseline_mV,
                           const std::array<double, 3>& origin_ms);

// RMS of a - b in one lead over samples lo..hi (mV).
double rms_difference(const EcgRecord& a, const EcgRecord& b, int lead, int lo, int hi);

} // namespace beatfield::ecg

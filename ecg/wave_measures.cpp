#include "ecg/wave_measures.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace beatfield::ecg {

WaveWindows wave_windows(const BeatFiducials& f, int n, double fs) {
  const int ms30 = static_cast<int>(0.03 * fs), ms40 = static_cast<int>(0.04 * fs);
  WaveWindows w;
  w.lo[kP] = 0, w.hi[kP] = std::max(1, f.qrs_onset - ms30), w.search_end[kP] = f.qrs_onset;
  w.lo[kQrs] = f.qrs_onset, w.hi[kQrs] = f.qrs_offset;
  w.search_end[kQrs] = std::min(n - 1, f.qrs_offset + ms40);
  w.lo[kT] = std::min(n - 1, f.qrs_offset + static_cast<int>(0.06 * fs));
  w.hi[kT] = std::min(n - 1, f.qrs_onset + static_cast<int>(0.6 * fs));
  w.search_end[kT] = std::min(n - 1, w.hi[kT] + static_cast<int>(0.1 * fs));
  return w;
}

WaveMeasures measure_waves(const EcgRecord& r, const WaveWindows& w,
                           const std::vector<double>& baseline,
                           const std::array<double, 3>& origin_ms) {
  if (r.mV.cols() != 12 || baseline.size() != 12)
    throw Error(r.source + ": wave measures need the 12 standard leads and their baselines");
  const double ms = 1000.0 / r.fs_hz;
  const int n = r.num_samples();
  WaveMeasures m;
  for (int lead = 0; lead < 12; ++lead) {
    const Eigen::VectorXd x = r.mV.col(lead);
    const double base = baseline[static_cast<size_t>(lead)];
    for (int v = 0; v < 3; ++v) {
      int peak = std::min(w.lo[v], n - 1);
      for (int k = peak; k <= w.hi[v] && k < n; ++k)
        if (std::abs(x(k) - base) > std::abs(x(peak) - base)) peak = k;
      const double amp = x(peak) - base;
      const bool flat = v == kT && std::abs(amp) < 0.05;
      const double end = flat ? std::numeric_limits<double>::quiet_NaN()
                              : tangent_end(x, base, peak, w.search_end[v]);
      m.amplitude_mV[v][lead] = amp;
      m.end_ms[v][lead] = end * ms - origin_ms[v];
    }
  }
  return m;
}

double rms_difference(const EcgRecord& a, const EcgRecord& b, int lead, int lo, int hi) {
  hi = std::min({hi, a.num_samples() - 1, b.num_samples() - 1});
  double sum = 0;
  for (int k = lo; k <= hi; ++k) sum += std::pow(a.mV(k, lead) - b.mV(k, lead), 2);
  return std::sqrt(sum / std::max(1, hi - lo + 1));
}

} // namespace beatfield::ecg

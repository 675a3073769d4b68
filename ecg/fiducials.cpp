#include "ecg/fiducials.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace beatfield::ecg {
namespace {

Eigen::VectorXd spatial_velocity(const EcgRecord& b) {
  const int n = b.num_samples();
  Eigen::VectorXd sv = Eigen::VectorXd::Zero(n);
  for (int k = 1; k + 1 < n; ++k)
    sv(k) = (b.mV.row(k + 1) - b.mV.row(k - 1)).cwiseAbs().sum() * b.fs_hz / 2;
  const int w = std::max(1, static_cast<int>(0.01 * b.fs_hz));
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) {
    const int lo = std::max(0, k - w / 2), hi = std::min(n - 1, k + w / 2);
    s(k) = sv.segment(lo, hi - lo + 1).mean();
  }
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

} // namespace

double tangent_end(const Eigen::VectorXd& x, double baseline_mV, int peak, int search_end) {
  const int n = static_cast<int>(x.size());
  const double amp = x(peak) - baseline_mV;
  int steep = -1;
  double slope = 0;
  for (int k = peak + 1; k < std::min(n - 1, search_end); ++k) {
    const double s = (x(k + 1) - x(k - 1)) / 2; // mV per sample
    if (s * amp < 0 && std::abs(s) > std::abs(slope)) slope = s, steep = k;
  }
  if (steep < 0) return std::numeric_limits<double>::quiet_NaN();
  return std::min<double>(n - 1, steep + (baseline_mV - x(steep)) / slope);
}

BeatFiducials find_fiducials(const EcgRecord& b, int r_index) {
  const int n = b.num_samples();
  const double fs = b.fs_hz, ms = 1000.0 / fs;
  if (n < static_cast<int>(0.3 * fs)) throw Error(b.source + ": a beat needs at least 300 ms");
  const Eigen::VectorXd sv = spatial_velocity(b);
  BeatFiducials f;
  if (r_index < 0) sv.maxCoeff(&r_index);
  f.r_index = std::clamp(r_index, 0, n - 1);
  const int around = static_cast<int>(0.08 * fs);
  const int lo = std::max(0, f.r_index - around), hi = std::min(n - 1, f.r_index + around);
  const double threshold = 0.15 * sv.segment(lo, hi - lo + 1).maxCoeff();
  const int quiet = std::max(1, static_cast<int>(0.01 * fs));
  auto quiet_from =
      [&](int k, int dir) { // first k (walking in dir) that starts `quiet` low-velocity samples
        for (; k >= 0 && k < n; k += dir) {
          int j = 0;
          while (j < quiet && k + dir * j >= 0 && k + dir * j < n && sv(k + dir * j) < threshold)
            ++j;
          if (j == quiet || k + dir * j < 0 || k + dir * j >= n) return k;
        }
        return std::clamp(k, 0, n - 1);
      };
  f.qrs_onset = quiet_from(f.r_index, -1);
  f.qrs_offset = quiet_from(f.r_index, +1);
  f.qrs_duration_ms = (f.qrs_offset - f.qrs_onset) * ms;
  f.pr_begin = std::max(0, f.qrs_onset - static_cast<int>(0.03 * fs));
  f.pr_end = std::max(f.pr_begin + 1, f.qrs_onset - static_cast<int>(0.01 * fs));
  const int t_lo = std::min(n - 1, f.qrs_offset + static_cast<int>(0.06 * fs));
  const int t_hi = std::min(n - 1, f.qrs_onset + static_cast<int>(0.6 * fs));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index c = 0; c < b.mV.cols(); ++c) {
    const Eigen::VectorXd x = b.mV.col(c);
    std::vector<double> pr(x.data() + f.pr_begin, x.data() + f.pr_end);
    const double base = median(pr);
    f.baseline_mV.push_back(base);
    f.r_amplitude_mV.push_back(
        (x.segment(f.qrs_onset, f.qrs_offset - f.qrs_onset + 1).array() - base).maxCoeff());
    int tp = -1;
    for (int k = t_lo; k <= t_hi; ++k)
      if (tp < 0 || std::abs(x(k) - base) > std::abs(x(tp) - base)) tp = k;
    const double amp = tp < 0 ? 0 : x(tp) - base;
    if (tp < 0 || std::abs(amp) < 0.05) {
      f.t_amplitude_mV.push_back(tp < 0 ? nan : amp);
      f.t_peak_ms.push_back(nan), f.t_end_ms.push_back(nan), f.qt_ms.push_back(nan);
      continue;
    }
    const double t_end = tangent_end(x, base, tp, t_hi + static_cast<int>(0.1 * fs));
    f.t_amplitude_mV.push_back(amp);
    f.t_peak_ms.push_back(tp * ms);
    f.t_end_ms.push_back(t_end * ms);
    f.qt_ms.push_back((t_end - f.qrs_onset) * ms);
  }
  return f;
}

} // namespace beatfield::ecg

// Wave amplitudes and ends of piecewise-linear (triangular) P, QRS and T waves, whose tangent-
// method ends are known exactly: the tangent at any point of a linear descent meets the baseline
// where the descent does.
#include "ecg/wave_measures.hpp"

#include <gtest/gtest.h>

namespace beatfield::ecg {
namespace {

// Triangle rising from a to the peak p (value h) and falling to zero at b (times in samples).
double triangle(double t, double a, double p, double b, double h) {
  if (t <= a || t >= b) return 0;
  return t < p ? h * (t - a) / (p - a) : h * (b - t) / (b - p);
}

EcgRecord beat(double t_scale, double t_end_ms) {
  EcgRecord r;
  r.fs_hz = 1000;
  r.leads.assign(kTwelveLeads.begin(), kTwelveLeads.end());
  r.mV = Eigen::MatrixXd::Zero(600, 12);
  for (int lead = 0; lead < 12; ++lead) {
    const double g = (lead % 2 ? -1.0 : 1.0) * (1 + 0.1 * lead);
    const double t_amp = lead == 0 ? 0.01 : 0.5 * g * t_scale; // lead I: a flat T
    for (int k = 0; k < 600; ++k)
      r.mV(k, lead) = triangle(k, 20, 50, 80, 0.2 * g) + triangle(k, 150, 170, 190, 1.5 * g) +
                      triangle(k, 300, 400, t_end_ms, t_amp);
  }
  return r;
}

TEST(WaveMeasures, TriangularWavesGiveTheirPeaksAndEndsExactly) {
  const EcgRecord dynamic = beat(1.0, 460), later = beat(1.1, 468);
  const BeatFiducials f = find_fiducials(dynamic);
  const WaveWindows w = wave_windows(f, dynamic.num_samples(), dynamic.fs_hz);
  const std::vector<double> zero(12, 0.0);
  const double v0 = 150; // ventricular origin (ms)
  const WaveMeasures a = measure_waves(dynamic, w, zero, {0, v0, v0}),
                     b = measure_waves(later, w, zero, {0, v0, v0});
  for (int lead = 0; lead < 12; ++lead) {
    const double g = (lead % 2 ? -1.0 : 1.0) * (1 + 0.1 * lead);
    EXPECT_NEAR(a.amplitude_mV[kP][lead], 0.2 * g, 1e-12);
    EXPECT_NEAR(a.end_ms[kP][lead], 80, 1e-9);
    EXPECT_NEAR(a.amplitude_mV[kQrs][lead], 1.5 * g, 1e-12);
    EXPECT_NEAR(a.end_ms[kQrs][lead], 190 - v0, 1e-9);
    if (lead == 0) {
      EXPECT_TRUE(std::isnan(a.end_ms[kT][lead])) << "a T wave of 0.01 mV has no end";
      continue;
    }
    EXPECT_NEAR(a.amplitude_mV[kT][lead], 0.5 * g, 1e-12);
    EXPECT_NEAR(a.end_ms[kT][lead], 460 - v0, 1e-9);
    EXPECT_NEAR(b.amplitude_mV[kT][lead] / a.amplitude_mV[kT][lead], 1.1, 1e-12);
    EXPECT_NEAR(b.end_ms[kT][lead] - a.end_ms[kT][lead], 8, 1e-9);
  }
  EcgRecord shifted = dynamic;
  shifted.mV.array() += 0.1;
  EXPECT_NEAR(rms_difference(shifted, dynamic, 3, w.lo[kT], w.hi[kT]), 0.1, 1e-12);
  EXPECT_EQ(rms_difference(dynamic, dynamic, 3, 0, 599), 0.0);
}

} // namespace
} // namespace beatfield::ecg

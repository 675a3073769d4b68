// Rice et al. 2008 myofilament model against the paper's figures (model values at 22.5 C as the
// authors' code and the CellML give them) and against a fine reference integration.
#include "ep/isometric_twitch.hpp"
#include "ep/rice_2008.hpp"
#include "test_helpers.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace beatfield;

namespace {

// The paper's normalised force (t_ref 1) at room temperature, as its Figs. 3 and 5.
ep::Rice2008 room_temperature() {
  ep::Rice2008Params p;
  p.temperature_C = 22.5, p.t_ref_kPa = 1;
  return ep::Rice2008(p);
}

// Steady isometric force of many cells, one per calcium value, at sarcomere length sl_um.
std::vector<double> steady_force(const ep::Rice2008& m, const std::vector<double>& ca_uM,
                                 double sl_um) {
  const int n = static_cast<int>(ca_uM.size());
  const std::vector<double> y0 = m.initial_state();
  std::vector<double> y(n * y0.size()), cai(n), lambda(n, sl_um / 1.9), rate(n, 0.0), f(n);
  for (size_t k = 0; k < y0.size(); ++k) std::fill_n(y.begin() + k * n, n, y0[k]);
  for (int i = 0; i < n; ++i) cai[i] = 1e-3 * ca_uM[i];
  for (int s = 0; s < 2000; ++s)
    m.step(n, 1.0, cai.data(), lambda.data(), rate.data(), y.data(), f.data());
  return f;
}

// pCa at half of the force at 100 uM, by bisection on log calcium.
double pca50(const ep::Rice2008& m, double sl_um, double* fmax) {
  *fmax = steady_force(m, {100.0}, sl_um)[0];
  double lo = 0.1, hi = 10;
  for (int it = 0; it < 25; ++it) {
    const double mid = std::sqrt(lo * hi);
    (steady_force(m, {mid}, sl_um)[0] < 0.5 * *fmax ? lo : hi) = mid;
  }
  return 6 - std::log10(std::sqrt(lo * hi));
}

TEST(Rice2008, SteadyForceCalciumRelationOfFigure3A) {
  const ep::Rice2008 m = room_temperature();
  double fmax22, fmax18;
  const double p22 = pca50(m, 2.2, &fmax22), p18 = pca50(m, 1.8, &fmax18);
  std::printf("Rice 2008 at 22.5 C: SL 2.2 Fmax %.4f pCa50 %.3f; SL 1.8 Fmax %.4f pCa50 %.3f\n",
              fmax22, p22, fmax18, p18);
  // Model values of Fig. 3A (Fmax 0.833 / 0.532, pCa50 6.100 / 5.887, Hill fits over pCa
  // 4.5-7): the force at 100 uM stands for Fmax (pCa 4), and the bisection midpoint for the
  // fit's pCa50, both within 0.01 of the fits for a curve this steep.
  EXPECT_NEAR(fmax22, 0.833, 0.01);
  EXPECT_NEAR(fmax18, 0.532, 0.01);
  EXPECT_NEAR(p22, 6.100, 0.02);
  EXPECT_NEAR(p18, 5.887, 0.02);
}

TEST(Rice2008, IsometricTwitchPeaksOfFigure5) {
  const ep::Rice2008 m = room_temperature();
  const ep::CellTrace ca = test::rice_test_calcium(1.45);
  const ep::TwitchTrace at22 = ep::isometric_twitch(m, ca, 2.2 / 1.9),
                        at23 = ep::isometric_twitch(m, ca, 2.3 / 1.9);
  std::printf(
      "Rice 2008 twitch at 22.5 C, 1.45 uM: SL 2.2 peak %.4f, SL 2.3 peak %.4f at %.1f ms\n",
      at22.peak_kPa, at23.peak_kPa, at23.time_to_peak_ms);
  // Model values 0.6930 (2.2 um) and 0.8256 at 140.6 ms after the transient starts (2.3 um);
  // 0.01 and 1 ms cover the first-order exponential integrator at 0.025 ms sub-steps and the
  // 0.1 ms sampling.
  EXPECT_NEAR(at22.peak_kPa, 0.6930, 0.01);
  EXPECT_NEAR(at23.peak_kPa, 0.8256, 0.01);
  EXPECT_NEAR(at23.time_to_peak_ms - 5.0, 140.6, 1.0);      // our transient starts at 5 ms
  EXPECT_LT(at23.tension_kPa.back(), 0.02 * at23.peak_kPa); // relaxed by 1 s
}

TEST(Rice2008, StepAgreesWithFineRungeKuttaWhileShortening) {
  const ep::Rice2008 m; // 37 C, kPa
  const ep::CellTrace ca = test::rice_test_calcium(1.2);
  const int states = m.num_states();
  // Reference: classical RK4 of the right-hand side at 1 us, shortening at 2e-4 1/ms.
  std::vector<double> y = m.initial_state(), z = y, k1(states), k2(states), k3(states), k4(states),
                      tmp(states);
  const double rate = -2e-4, dt = 0.05, h = 1e-3;
  double worst = 0, peak = 0;
  for (size_t s = 0; s + 1 < ca.t_ms.size() && ca.t_ms[s] < 400; s += 1) {
    const double t0 = ca.t_ms[s], span = ca.t_ms[s + 1] - t0, cai = ca.cai_mM[s];
    // Both see the calcium held over each 0.1 ms sample and the same stretch path.
    for (int r = 0; r < span / h - 0.5; ++r) {
      const double lambda = 1.15 + rate * (t0 + r * h);
      auto f = [&](const std::vector<double>& x, double l, std::vector<double>& d) {
        m.rhs(x.data(), cai, l, rate, d.data());
      };
      f(y, lambda, k1);
      for (int k = 0; k < states; ++k) tmp[k] = y[k] + 0.5 * h * k1[k];
      f(tmp, lambda + 0.5 * h * rate, k2);
      for (int k = 0; k < states; ++k) tmp[k] = y[k] + 0.5 * h * k2[k];
      f(tmp, lambda + 0.5 * h * rate, k3);
      for (int k = 0; k < states; ++k) tmp[k] = y[k] + h * k3[k];
      f(tmp, lambda + h * rate, k4);
      for (int k = 0; k < states; ++k) y[k] += h / 6 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
    }
    for (int r = 0; r < span / dt - 0.5; ++r) {
      const double lambda = 1.15 + rate * (t0 + (r + 0.5) * dt);
      double ta;
      m.step(1, dt, &cai, &lambda, &rate, z.data(), &ta);
    }
    const double lambda = 1.15 + rate * ca.t_ms[s + 1];
    const double ref = m.tension_kPa(y.data(), lambda);
    peak = std::max(peak, ref);
    worst = std::max(worst, std::abs(m.tension_kPa(z.data(), lambda) - ref));
  }
  std::printf("Rice 2008 at 37 C, shortening: peak %.2f kPa, step vs RK4 at most %.3f kPa\n", peak,
              worst);
  EXPECT_GT(peak, 10);
  EXPECT_LT(worst, 0.01 * peak);
}

TEST(Rice2008, LengthRaisesAndShorteningLowersTension) {
  const ep::Rice2008 m;
  const double cai = 1e-3;
  auto hold = [&](double lambda, double rate) {
    std::vector<double> y = m.initial_state();
    double ta = 0;
    for (int s = 0; s < 1000; ++s) m.step(1, 1.0, &cai, &lambda, &rate, y.data(), &ta);
    return ta;
  };
  const double iso = hold(1.1, 0), longer = hold(1.2, 0);
  const double shortening = hold(1.1, -1e-3), lengthening = hold(1.1, 1e-3);
  std::printf("Rice 2008 at 1 uM: lambda 1.1 %.2f, 1.2 %.2f; shortening %.2f, lengthening %.2f "
              "kPa\n",
              iso, longer, shortening, lengthening);
  EXPECT_GT(longer, 1.1 * iso);
  EXPECT_LT(shortening, 0.95 * iso);
  EXPECT_GT(lengthening, 1.05 * iso);
}

} // namespace

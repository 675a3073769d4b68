#include "ep/land_2017.hpp"

#include <algorithm>
#include <cmath>

namespace beatfield::ep {

std::vector<std::string> Land2017::state_names() const {
  return {"XS", "XW", "CaTRPN", "TmBlocked", "ZetaS", "ZetaW"};
}

std::vector<double> Land2017::initial_state() const {
  return {0.0, 0.0, 0.0, 1.0, 0.0, 0.0};
}

// Rates derived so that the steady state at full activation has the duty ratios r_w, r_s and the
// distortion decay matches phi (Land 2017, eqs. 4-12).
Land2017::Land2017(Params p)
    : p_(p), k_wu_(p.k_uw_per_ms * (1.0 / p.r_w - 1.0) - p.k_ws_per_ms),
      k_su_(p.k_ws_per_ms * p.r_w * (1.0 / p.r_s - 1.0)),
      k_b_(p.k_u_per_ms * std::pow(p.trpn50, p.n_tm) / (1.0 - p.r_s - p.r_w * (1.0 - p.r_s))),
      distortion_{p.a_eff * p.r_s / (p.r_s + p.r_w * (1.0 - p.r_s)),
                  p.phi * p.k_ws_per_ms * p.r_w * (1.0 - p.r_s) / p.r_s,
                  p.phi * p.k_uw_per_ms * (1.0 - p.r_w) / p.r_w} {}

Land2017::Linear Land2017::linear_rates(const double* y, double cai_mM, double stretch,
                                        double rate) const {
  const Params& p = p_;
  const auto [a, c_s, c_w] = distortion_;
  const double lambda = std::min(stretch, 1.2);
  // Strained strong crossbridges detach faster outside the zeta range [-1, 0].
  const double zs = y[ZetaS], zw = y[ZetaW];
  const double gamma_su = p.gamma_s * std::max(zs > 0 ? zs : 0.0, zs < -1 ? -zs - 1 : 0.0);
  const double gamma_wu = p.gamma_w * std::abs(zw);
  const double ca50 = p.ca50_uM + p.beta1 * (lambda - 1.0); // uM
  const double bound = std::pow(std::max(cai_mM, 0.0) * 1000.0 / ca50, p.n_trpn);
  const double trpn = std::max(y[CaTRPN], 1e-12);
  const double trpn_tm = std::pow(trpn, 0.5 * p.n_tm); // CaTRPN^(n_tm / 2): unblocking's inverse
  const double unblock = std::min(1.0 / trpn_tm, 100.0);
  Linear l{};
  l.source[XS] = p.k_ws_per_ms * y[XW];
  l.sink[XS] = k_su_ + gamma_su;
  l.source[XW] = p.k_uw_per_ms * (1.0 - y[TmBlocked] - y[XS]); // k_uw XU with XU = 1 - B - XS - XW
  l.sink[XW] = p.k_uw_per_ms + k_wu_ + p.k_ws_per_ms + gamma_wu;
  l.source[CaTRPN] = p.k_trpn_per_ms * bound;
  l.sink[CaTRPN] = p.k_trpn_per_ms * (bound + 1.0);
  l.source[TmBlocked] = k_b_ * unblock * (1.0 - y[XS] - y[XW]);
  l.sink[TmBlocked] = k_b_ * unblock + p.k_u_per_ms * trpn_tm;
  l.source[ZetaS] = a * rate;
  l.sink[ZetaS] = c_s;
  l.source[ZetaW] = a * rate;
  l.sink[ZetaW] = c_w;
  return l;
}

std::pair<double, double> Land2017::distortion_gains(double dt_ms) const {
  const auto [a, c_s, c_w] = distortion_;
  auto gain = [&](double c) { return a * -std::expm1(-c * dt_ms) / (c * dt_ms); };
  return {gain(c_s), gain(c_w)};
}

void Land2017::stretch_change_response(int n, double dt_ms, const double* stretch,
                                       const double* states, double* kPa_per_stretch) const {
  const auto [g_s, g_w] = distortion_gains(dt_ms);
#pragma omp parallel for schedule(static) if (n > 512)
  for (int i = 0; i < n; ++i) {
    // The tension is linear in the distortions: h T_ref / r_s (XS g_s + XW g_w) is the tension of
    // the bridges XS g_s and XW g_w with zeta_s = 0 and zeta_w = 1.
    double y[kNumStates] = {};
    y[XS] = g_s * states[static_cast<size_t>(XS) * n + i];
    y[XW] = g_w * states[static_cast<size_t>(XW) * n + i];
    y[ZetaW] = 1.0;
    kPa_per_stretch[i] = tension_kPa(y, stretch[i]);
  }
}

void Land2017::apply_stretch_change(int n, double dt_ms, const double* stretch,
                                    const double* stretch_change, double* states,
                                    double* tension) const {
  const auto [g_s, g_w] = distortion_gains(dt_ms);
#pragma omp parallel for schedule(static) if (n > 512)
  for (int i = 0; i < n; ++i) {
    double y[kNumStates];
    for (int k = 0; k < kNumStates; ++k) y[k] = states[static_cast<size_t>(k) * n + i];
    y[ZetaS] += g_s * stretch_change[i], y[ZetaW] += g_w * stretch_change[i];
    states[static_cast<size_t>(ZetaS) * n + i] = y[ZetaS];
    states[static_cast<size_t>(ZetaW) * n + i] = y[ZetaW];
    tension[i] = tension_kPa(y, stretch[i]);
  }
}

double Land2017::tension_kPa(const double* y, double stretch) const {
  const double lambda = std::min(stretch, 1.2);
  const double overlap =
      std::max(0.0, 1.0 + p_.beta0 * (lambda + std::min(lambda, 0.87) - 1.87)); // h(lambda)
  return overlap * p_.t_ref_kPa / p_.r_s * ((y[ZetaS] + 1.0) * y[XS] + y[ZetaW] * y[XW]);
}

void Land2017::rhs(const double* y, double cai, double stretch, double rate, double* dydt) const {
  linear_rates(y, cai, stretch, rate).derivative(y, dydt);
}

void Land2017::step(int n, double dt, const double* cai, const double* stretch, const double* rate,
                    double* states, double* tension) const {
#pragma omp parallel for schedule(static) if (n > 512)
  for (int i = 0; i < n; ++i) {
    double y[kNumStates];
    for (int k = 0; k < kNumStates; ++k) y[k] = states[static_cast<size_t>(k) * n + i];
    advance_midpoint<kNumStates>(
        y, dt, [&](const double* x) { return linear_rates(x, cai[i], stretch[i], rate[i]); });
    for (int k = 0; k < kNumStates; ++k) states[static_cast<size_t>(k) * n + i] = y[k];
    tension[i] = tension_kPa(y, stretch[i]);
  }
}

} // namespace beatfield::ep

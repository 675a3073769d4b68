#include "ep/rice_2008.hpp"

#include <algorithm>
#include <cmath>

namespace beatfield::ep {
namespace {

// King-Altman denominator of the cycle P -> XBprer -> XBpostr -> P (Rice 2008, Eqs. 31-34).
double cycle_denominator(double fapp, double gapp, double hf, double hb, double gxb) {
  return fapp * gxb + gapp * hb + fapp * hb + gapp * gxb + fapp * hf + gxb * hf;
}

// Cap on the exponents of the strain-dependent rates (Eqs. 22, 24): binds only in fast
// lengthening, where detachment is all but instantaneous anyway, and keeps the rates finite.
constexpr double kMaxExponent = 20;
// Longest sub-step (ms) and largest sarcomere movement per sub-step (in powerstrokes x0): the
// strains relax at ~10 1/ms at 37 C and the rates depend steeply on them.
constexpr double kMaxSubstepMs = 0.025, kStrainPerSubstep = 0.35;

} // namespace

Rice2008::Rice2008(Params p) : p_(p) {
  auto q = [&](double q10) { return std::pow(q10, (p_.temperature_C - 37.0) / 10.0) * 1e-3; };
  kon_ = p_.kon * q(p_.q_kon);
  koff_l_ = p_.koff_l * q(p_.q_koff), koff_h_ = p_.koff_h * q(p_.q_koff);
  kn_p_ = p_.kn_p * q(p_.q_kn_p), kp_n_ = p_.kp_n * q(p_.q_kp_n);
  fapp_ = p_.fapp * q(p_.q_fapp), gapp_ = p_.gapp * q(p_.q_gapp);
  hf_ = p_.hf * q(p_.q_hf), hb_ = p_.hb * q(p_.q_hb), gxb_ = p_.gxb * q(p_.q_gxb);
  xbpostr_max_ = p_.fapp * p_.hf / cycle_denominator(p_.fapp, p_.gapp, p_.hf, p_.hb, p_.gxb);
}

std::vector<std::string> Rice2008::state_names() const {
  return {"TRPNCaL", "TRPNCaH", "N_NoXB",  "P_NoXB",  "N",
          "XBprer",  "XBpostr", "xXBprer", "xXBpostr"};
}

std::vector<double> Rice2008::initial_state() const {
  const double c = kon_ * p_.diastolic_ca_uM;
  return {c / (c + koff_l_), c / (c + koff_h_), 1, 0, 1, 0, 0, 0, p_.x0_um};
}

Rice2008::Overlap Rice2008::overlap(double sl) const {
  const double ze = std::min(0.5 * p_.len_thick_um, 0.5 * sl);
  const double cle = std::max(p_.len_thin_um - 0.5 * sl, 0.5 * p_.len_hbare_um);
  const double len = std::max(ze - cle, 0.0);
  return {2 * len / (p_.len_thick_um - p_.len_hbare_um), len / p_.len_thin_um};
}

Rice2008::Linear Rice2008::linear_rates(const double* y, double cai_mM, double stretch,
                                        double rate) const {
  const double sl = p_.sl0_um * stretch, dsl = p_.sl0_um * rate; // um, um/ms
  const Overlap ov = overlap(sl);
  const double ca = std::max(cai_mM, 0.0) * 1e3; // uM
  // Eqs. 9-13: permissive switching from the regulatory troponin occupancy.
  const double trop = std::max((1 - ov.thin) * y[TrpnCaL] + ov.thin * y[TrpnCaH], 0.0);
  const double tn = std::pow(trop, p_.n_perm);
  const double perm = std::sqrt(tn / (tn + std::pow(p_.perm50, p_.n_perm)));
  const double kn_p = kn_p_ * perm, kp_n = kp_n_ / std::max(perm, 0.01);
  // Eqs. 18-25: crossbridge cycle rates; compressed pre-rotated bridges isomerise faster (the
  // sign of Eq. 22 as in the CellML), strained post-rotated ones detach faster.
  const double x0 = p_.x0_um, xpre = y[XPrer], xpost = y[XPostr];
  const double gapp = gapp_ * (1 + (1 - ov.thick) * p_.gslmod);
  const double hf =
      hf_ * std::exp(std::min(-p_.hfmdc * xpre * std::abs(xpre) / (x0 * x0), kMaxExponent));
  const double sigma = xpost < x0 ? p_.sigma_p : p_.sigma_n;
  const double gxb =
      gxb_ * std::exp(std::min(sigma * (xpost - x0) * (xpost - x0) / (x0 * x0), kMaxExponent));
  // Eqs. 29-32 with the duty fractions multiplied out (no division by a vanishing fraction).
  const double d = cycle_denominator(fapp_, gapp, hf, hb_, gxb);
  const double a = p_.x_psi * d / (fapp_ * (hb_ + gxb)), b = p_.x_psi * d / fapp_;
  const double p_free = 1 - y[N] - y[XBprer] - y[XBpostr]; // permissive, unattached
  Linear l{};
  l.source[TrpnCaL] = kon_ * ca, l.sink[TrpnCaL] = kon_ * ca + koff_l_;
  l.source[TrpnCaH] = kon_ * ca, l.sink[TrpnCaH] = kon_ * ca + koff_h_;
  l.source[NNoXB] = kp_n * y[PNoXB], l.sink[NNoXB] = kn_p;
  l.source[PNoXB] = kn_p * y[NNoXB], l.sink[PNoXB] = kp_n;
  l.source[N] = kp_n * (p_free + y[N]), l.sink[N] = kn_p + kp_n;
  l.source[XBprer] = fapp_ * (p_free + y[XBprer]) + hb_ * y[XBpostr];
  l.sink[XBprer] = fapp_ + gapp + hf;
  l.source[XBpostr] = hf * y[XBprer], l.sink[XBpostr] = hb_ + gxb;
  l.source[XPrer] = 0.5 * dsl + a * hb_ * (xpost - x0), l.sink[XPrer] = a * (fapp_ + hb_);
  l.source[XPostr] = 0.5 * dsl + b * (xpre + x0), l.sink[XPostr] = b;
  return l;
}

double Rice2008::tension_kPa(const double* y, double stretch) const {
  const double force = y[XBprer] * y[XPrer] + y[XBpostr] * y[XPostr];
  return p_.t_ref_kPa * overlap(p_.sl0_um * stretch).thick * force / (p_.x0_um * xbpostr_max_);
}

void Rice2008::rhs(const double* y, double cai, double stretch, double rate, double* dydt) const {
  linear_rates(y, cai, stretch, rate).derivative(y, dydt);
}

void Rice2008::step(int n, double dt, const double* cai, const double* stretch, const double* rate,
                    double* states, double* tension) const {
#pragma omp parallel for schedule(static) if (n > 512)
  for (int i = 0; i < n; ++i) {
    double y[kNumStates];
    for (int k = 0; k < kNumStates; ++k) y[k] = states[static_cast<size_t>(k) * n + i];
    const double moved = std::abs(p_.sl0_um * rate[i]) * dt / (kStrainPerSubstep * p_.x0_um);
    const int subs = static_cast<int>(std::ceil(std::max(dt / kMaxSubstepMs, moved) - 1e-9));
    const double h = dt / std::max(subs, 1);
    for (int s = 0; s < std::max(subs, 1); ++s) {
      linear_rates(y, cai[i], stretch[i], rate[i]).advance(y, h);
    }
    for (int k = 0; k < kNumStates; ++k) states[static_cast<size_t>(k) * n + i] = y[k];
    tension[i] = tension_kPa(y, stretch[i]);
  }
}

} // namespace beatfield::ep

#include "ep/courtemanche_1998.hpp"

#include <cmath>
#include <tuple>

namespace beatfield::ep {
namespace {

constexpr double kF = 96.4867, kR = 8.3143, kT = 310.0; // C/mmol, J/mol/K, K
constexpr double kRTF = kR * kT / kF, kFRT = 1.0 / kRTF;
constexpr double kNao = 140.0, kKo = 5.4, kCao = 1.8; // mM
constexpr double kCm = 100.0, kVcell = 20100.0;       // pF, um^3
constexpr double kVi = 0.68 * kVcell, kVup = 0.0552 * kVcell, kVrel = 0.0048 * kVcell;

// a / (1 - exp(-a / s)) style rate with its removable singularity at a = 0.
double linear_over_expm1(double a, double s) {
  return std::abs(a) < 1e-10 ? s : a / -std::expm1(-a / s);
}

} // namespace

void Courtemanche1998::voltage_terms(double V, const Params&, double* vt) {
  // Fast sodium current (Hodgkin-Huxley rates of Luo-Rudy).
  const double am = 0.32 * linear_over_expm1(V + 47.13, 10.0), bm = 0.08 * std::exp(-V / 11.0);
  double ah = 0, bh, aj = 0, bj;
  if (V < -40.0) {
    ah = 0.135 * std::exp((V + 80.0) / -6.8);
    bh = 3.56 * std::exp(0.079 * V) + 3.1e5 * std::exp(0.35 * V);
    aj = (-1.2714e5 * std::exp(0.2444 * V) - 3.474e-5 * std::exp(-0.04391 * V)) * (V + 37.78) /
         (1.0 + std::exp(0.311 * (V + 79.23)));
    bj = 0.1212 * std::exp(-0.01052 * V) / (1.0 + std::exp(-0.1378 * (V + 40.14)));
  } else {
    bh = 1.0 / (0.13 * (1.0 + std::exp((V + 10.66) / -11.1)));
    bj = 0.3 * std::exp(-2.535e-7 * V) / (1.0 + std::exp(-0.1 * (V + 32.0)));
  }
  vt[kMInf] = am / (am + bm), vt[kMTau] = 1.0 / (am + bm);
  vt[kHInf] = ah / (ah + bh), vt[kHTau] = 1.0 / (ah + bh);
  vt[kJInf] = aj / (aj + bj), vt[kJTau] = 1.0 / (aj + bj);
  // Transient outward and ultrarapid delayed rectifier (Q10 = 3).
  const double x = V + 10.0; // the model's rates are written in V - (-10) mV
  const double aoa = 0.65 / (std::exp(x / -8.5) + std::exp((x - 40.0) / -59.0)),
               boa = 0.65 / (2.5 + std::exp((x + 72.0) / 17.0));
  vt[kOaTau] = 1.0 / (aoa + boa) / 3.0;
  vt[kOaInf] = 1.0 / (1.0 + std::exp((x + 10.47) / -17.54));
  const double aoi = 1.0 / (18.53 + std::exp((x + 103.7) / 10.95)),
               boi = 1.0 / (35.56 + std::exp((x - 8.74) / -7.44));
  vt[kOiTau] = 1.0 / (aoi + boi) / 3.0;
  vt[kOiInf] = 1.0 / (1.0 + std::exp((x + 33.1) / 5.3));
  vt[kUaTau] = vt[kOaTau]; // same rates as oa
  vt[kUaInf] = 1.0 / (1.0 + std::exp((x + 20.3) / -9.6));
  const double aui = 1.0 / (21.0 + std::exp((x - 195.0) / -28.0)),
               bui = 1.0 / std::exp((x - 168.0) / -16.0);
  vt[kUiTau] = 1.0 / (aui + bui) / 3.0;
  vt[kUiInf] = 1.0 / (1.0 + std::exp((x - 109.45) / 27.48));
  vt[kKurConductance] = 0.005 + 0.05 / (1.0 + std::exp((V - 15.0) / -13.0));
  // Rapid and slow delayed rectifiers.
  const double axr = 0.0003 * linear_over_expm1(V + 14.1, 5.0),
               bxr = 7.3898e-5 * linear_over_expm1(V - 3.3328, -5.1237) * -1.0;
  vt[kXrTau] = 1.0 / (axr + bxr);
  vt[kXrInf] = 1.0 / (1.0 + std::exp((V + 14.1) / -6.5));
  const double axs = 4e-5 * linear_over_expm1(V - 19.9, 17.0),
               bxs = 3.5e-5 * linear_over_expm1(V - 19.9, -9.0) * -1.0;
  vt[kXsTau] = 0.5 / (axs + bxs);
  vt[kXsInf] = 1.0 / std::sqrt(1.0 + std::exp((V - 19.9) / -12.7));
  // L-type calcium current gates.
  vt[kDInf] = 1.0 / (1.0 + std::exp((V + 10.0) / -8.0));
  vt[kDTau] = std::abs(V + 10.0) < 1e-10
                  ? 4.579 / (1.0 + std::exp((V + 10.0) / -6.24))
                  : -std::expm1((V + 10.0) / -6.24) /
                        (0.035 * (V + 10.0) * (1.0 + std::exp((V + 10.0) / -6.24)));
  vt[kFInf] = 1.0 / (1.0 + std::exp((V + 28.0) / 6.9));
  vt[kFTau] = 9.0 / (0.0197 * std::exp(-0.0337 * 0.0337 * (V + 10.0) * (V + 10.0)) + 0.02);
  // Release inactivation gate w.
  vt[kWTau] = std::abs(V - 7.9) < 1e-10
                  ? 6.0 * 0.2 / 1.3
                  : 6.0 * -std::expm1(-(V - 7.9) / 5.0) /
                        ((1.0 + 0.3 * std::exp(-(V - 7.9) / 5.0)) * (V - 7.9));
  vt[kWInf] = 1.0 - 1.0 / (1.0 + std::exp(-(V - 40.0) / 17.0));
  // Pump and exchanger voltage factors.
  const double sigma = (std::exp(kNao / 67.3) - 1.0) / 7.0;
  vt[kNaKFactor] =
      1.0 / (1.0 + 0.1245 * std::exp(-0.1 * V * kFRT) + 0.0365 * sigma * std::exp(-V * kFRT));
  vt[kNaCaForward] = std::exp(0.35 * V * kFRT);
  vt[kNaCaBackward] = std::exp(-0.65 * V * kFRT);
}

template <class Out>
void Courtemanche1998::equations(const double* y, double i_stim, const Params& p, const double* vt,
                                 Out& out) {
  using C = Courtemanche1998;
  const double* s = p.scale;
  const double V = y[C::V], nai = y[Nai], ki = y[Ki], cai = y[Cai], caup = y[CaUp],
               carel = y[CaRel];
  const double ENa = kRTF * std::log(kNao / nai), EK = kRTF * std::log(kKo / ki),
               ECa = 0.5 * kRTF * std::log(kCao / cai);
  for (auto [k, inf, tau] : {std::tuple{C::m, kMInf, kMTau}, std::tuple{C::h, kHInf, kHTau},
                             std::tuple{C::j, kJInf, kJTau}, std::tuple{C::oa, kOaInf, kOaTau},
                             std::tuple{C::oi, kOiInf, kOiTau}, std::tuple{C::ua, kUaInf, kUaTau},
                             std::tuple{C::ui, kUiInf, kUiTau}, std::tuple{C::xr, kXrInf, kXrTau},
                             std::tuple{C::xs, kXsInf, kXsTau}, std::tuple{C::d, kDInf, kDTau},
                             std::tuple{C::f, kFInf, kFTau}, std::tuple{C::w, kWInf, kWTau}})
    out.vgate(k, vt[inf], vt[tau]);
  // Currents (pA/pF).
  const double INa = 7.8 * s[0] * y[m] * y[m] * y[m] * y[h] * y[j] * (V - ENa);
  const double IK1 = 0.09 * s[1] * (V - EK) / (1.0 + std::exp(0.07 * (V + 80.0)));
  const double Ito = 0.1652 * s[2] * y[oa] * y[oa] * y[oa] * y[oi] * (V - EK);
  const double IKur = vt[kKurConductance] * s[3] * y[ua] * y[ua] * y[ua] * y[ui] * (V - EK);
  const double IKr = 0.029411765 * s[4] * y[xr] * (V - EK) / (1.0 + std::exp((V + 15.0) / 22.4));
  const double IKs = 0.12941176 * s[5] * y[xs] * y[xs] * (V - EK);
  const double ICaL = 0.12375 * s[6] * y[d] * y[f] * y[fCa] * (V - 65.0);
  const double INaK =
      0.59933874 * vt[kNaKFactor] / (1.0 + std::pow(10.0 / nai, 1.5)) * kKo / (kKo + 1.5);
  const double INaCa =
      1600.0 *
      (vt[kNaCaForward] * nai * nai * nai * kCao - vt[kNaCaBackward] * kNao * kNao * kNao * cai) /
      ((87.5 * 87.5 * 87.5 + kNao * kNao * kNao) * (1.38 + kCao) * (1.0 + 0.1 * vt[kNaCaBackward]));
  const double IbNa = 0.0006744375 * (V - ENa), IbCa = 0.001131 * (V - ECa);
  const double ICaP = 0.275 * cai / (0.0005 + cai);
  out.current(INa + IK1 + Ito + IKur + IKr + IKs + IbNa + IbCa + INaK + ICaP + INaCa + ICaL);
  // SR: release gated by u, v (driven by the release signal Fn) and w; uptake, leak, transfer.
  const double irel = 30.0 * y[u] * y[u] * y[C::v] * y[w] * (carel - cai);
  const double iup = 0.005 / (1.0 + 0.00092 / cai), ileak = 0.005 * caup / 15.0,
               itr = (caup - carel) / 180.0;
  const double Fn =
      1e3 * (1e-15 * kVrel * irel - 1e-15 / (2.0 * kF) * kCm * (0.5 * ICaL - 0.2 * INaCa));
  const double fu = 1.0 / (1.0 + std::exp(-(Fn - 3.4175e-13) / 13.67e-16));
  out.gate(u, fu, 8.0);
  out.gate(C::v, 1.0 - 1.0 / (1.0 + std::exp(-(Fn - 6.835e-14) / 13.67e-16)), 1.91 + 2.09 * fu);
  out.gate(fCa, 1.0 / (1.0 + cai / 0.00035), 2.0);
  // Concentrations (mM/ms); the stimulus is a potassium current.
  out.rate(Nai, (-3.0 * INaK - 3.0 * INaCa - IbNa - INa) * kCm / (kVi * kF));
  out.rate(Ki, (2.0 * INaK - IK1 - Ito - IKur - IKr - IKs - i_stim) * kCm / (kVi * kF));
  const double b1 = (2.0 * INaCa - ICaP - ICaL - IbCa) * kCm / (2.0 * kVi * kF) +
                    (kVup * (ileak - iup) + irel * kVrel) / kVi;
  const double b2 = 1.0 + 0.07 * 0.0005 / ((cai + 0.0005) * (cai + 0.0005)) +
                    0.05 * 0.00238 / ((cai + 0.00238) * (cai + 0.00238));
  out.rate(Cai, b1 / b2);
  out.rate(CaUp, iup - ileak - itr * kVrel / kVup);
  out.rate(CaRel, (itr - irel) / (1.0 + 10.0 * 0.8 / ((carel + 0.8) * (carel + 0.8))));
}

template void Courtemanche1998::equations(const double*, double, const Params&, const double*,
                                          detail::RushLarsenOut&);
template void Courtemanche1998::equations(const double*, double, const Params&, const double*,
                                          detail::RhsOut&);

std::vector<std::string> Courtemanche1998Model::state_names() const {
  return {"V", "m",   "h", "j", "oa", "oi",  "ua", "ui",  "xr",    "xs",    "d",
          "f", "fCa", "u", "v", "w",  "Nai", "Ki", "Cai", "Ca_up", "Ca_rel"};
}

std::vector<double> Courtemanche1998Model::initial_state() const {
  // Initial values of the 1998 paper (Table 4).
  return {-81.18, 2.908e-3, 0.9649,   0.9775,   3.043e-2, 0.9992, 4.966e-3,
          0.9986, 3.296e-5, 1.869e-2, 1.367e-4, 0.9996,   0.7755, 0.0,
          1.0,    0.9992,   11.17,    139.0,    1.013e-4, 1.488,  1.488};
}

} // namespace beatfield::ep

#include "ep/ten_tusscher_2006.hpp"

#include <vector>

namespace beatfield::ep {
namespace {

// Physical constants and fixed concentrations (appendix of ten Tusscher et al. 2004).
constexpr double kF = 96.485, kR = 8.314, kT = 310.0; // C/mmol, J/mol/K, K
constexpr double kRTF = kR * kT / kF, kFRT = 1.0 / kRTF;
constexpr double kKo = 5.4, kNao = 140.0, kCao = 2.0;                     // mM
constexpr double kCm = 185.0, kVc = 16404.0, kVss = 54.68, kVsr = 1094.0; // pF, um^3

double sigmoid(double x) {
  return 1.0 / (1.0 + std::exp(x));
}
// x / (exp(x) - 1), continuous at 0 (GHK flux of ICaL at V = 15 mV).
double x_over_expm1(double x) {
  return std::abs(x) < 1e-9 ? 1.0 - 0.5 * x : x / std::expm1(x);
}

// Inward-rectifier factor alpha / (alpha + beta) as a function of V - EK (mV).
double ik1_rectification(double x) {
  const double a = 0.1 / (1.0 + std::exp(0.06 * (x - 200.0)));
  const double b = (3.0 * std::exp(0.0002 * (x + 100.0)) + std::exp(0.1 * (x - 10.0))) /
                   (1.0 + std::exp(-0.5 * x));
  return a / (a + b);
}

// The same, tabulated every 0.01 mV over [-250, 250] mV for the stepper (EK moves with Ki, so
// it cannot share the V table); exact outside.
double ik1_rectification_table(double x) {
  static const std::vector<double> table = [] {
    std::vector<double> t(50001);
    for (size_t k = 0; k < t.size(); ++k) t[k] = ik1_rectification(-250.0 + 0.01 * k);
    return t;
  }();
  const double u = (x + 250.0) / 0.01;
  if (!(u >= 0 && u < 50000)) return ik1_rectification(x);
  const int k = static_cast<int>(u);
  return table[k] + (u - k) * (table[k + 1] - table[k]);
}

} // namespace

TenTusscherSodiumGates ten_tusscher_sodium_gates(double v) {
  TenTusscherSodiumGates g;
  g.m_inf = 1.0 / std::pow(1.0 + std::exp((-56.86 - v) / 9.03), 2);
  g.m_tau = 1.0 / (1.0 + std::exp((-60.0 - v) / 5.0)) *
            (0.1 / (1.0 + std::exp((v + 35.0) / 5.0)) + 0.1 / (1.0 + std::exp((v - 50.0) / 200.0)));
  g.hj_inf = 1.0 / std::pow(1.0 + std::exp((v + 71.55) / 7.43), 2);
  double ah = 0.0, bh, aj = 0.0, bj;
  if (v < -40.0) {
    ah = 0.057 * std::exp(-(v + 80.0) / 6.8);
    bh = 2.7 * std::exp(0.079 * v) + 3.1e5 * std::exp(0.3485 * v);
    aj = (-25428.0 * std::exp(0.2444 * v) - 6.948e-6 * std::exp(-0.04391 * v)) * (v + 37.78) /
         (1.0 + std::exp(0.311 * (v + 79.23)));
    bj = 0.02424 * std::exp(-0.01052 * v) / (1.0 + std::exp(-0.1378 * (v + 40.14)));
  } else {
    bh = 0.77 / (0.13 * (1.0 + std::exp(-(v + 10.66) / 11.1)));
    bj = 0.6 * std::exp(0.057 * v) / (1.0 + std::exp(-0.1 * (v + 32.0)));
  }
  g.h_tau = 1.0 / (ah + bh);
  g.j_tau = 1.0 / (aj + bj);
  return g;
}

void TenTusscher2006::voltage_terms(double v, const Params& p, double* vt) {
  const TenTusscherSodiumGates na = ten_tusscher_sodium_gates(v);
  vt[kMInf] = na.m_inf, vt[kMTau] = na.m_tau, vt[kHJInf] = na.hj_inf, vt[kHTau] = na.h_tau,
  vt[kJTau] = na.j_tau;
  // Delayed rectifiers.
  vt[kXr1Inf] = sigmoid((-26.0 - v) / 7.0);
  vt[kXr1Tau] =
      450.0 / (1.0 + std::exp((-45.0 - v) / 10.0)) * 6.0 / (1.0 + std::exp((v + 30.0) / 11.5));
  vt[kXr2Inf] = sigmoid((v + 88.0) / 24.0);
  vt[kXr2Tau] =
      3.0 / (1.0 + std::exp((-60.0 - v) / 20.0)) * 1.12 / (1.0 + std::exp((v - 60.0) / 20.0));
  vt[kXsInf] = sigmoid((-5.0 - v) / 14.0);
  vt[kXsTau] =
      1400.0 / std::sqrt(1.0 + std::exp((5.0 - v) / 6.0)) / (1.0 + std::exp((v - 35.0) / 15.0)) +
      80.0;
  // Transient outward current: inactivation recovers more slowly in endocardium.
  vt[kRInf] = sigmoid((20.0 - v) / 6.0);
  vt[kRTau] = 9.5 * std::exp(-(v + 40.0) * (v + 40.0) / 1800.0) + 0.8;
  if (p.type == CellType::Endo) {
    vt[kSInf] = sigmoid((v + 28.0) / 5.0);
    vt[kSTau] = 1000.0 * std::exp(-(v + 67.0) * (v + 67.0) / 1000.0) + 8.0;
  } else {
    vt[kSInf] = sigmoid((v + 20.0) / 5.0);
    vt[kSTau] = 85.0 * std::exp(-(v + 45.0) * (v + 45.0) / 320.0) +
                5.0 / (1.0 + std::exp((v - 20.0) / 5.0)) + 3.0;
  }
  // L-type calcium current gates.
  vt[kDInf] = sigmoid((-8.0 - v) / 7.5);
  vt[kDTau] = (1.4 / (1.0 + std::exp((-35.0 - v) / 13.0)) + 0.25) * 1.4 /
                  (1.0 + std::exp((v + 5.0) / 5.0)) +
              1.0 / (1.0 + std::exp((50.0 - v) / 20.0));
  vt[kFInf] = sigmoid((v + 20.0) / 7.0);
  vt[kFTau] = 1102.5 * std::exp(-(v + 27.0) * (v + 27.0) / 225.0) +
              200.0 / (1.0 + std::exp((13.0 - v) / 10.0)) +
              180.0 / (1.0 + std::exp((v + 30.0) / 10.0)) + 20.0;
  vt[kF2Inf] = 0.67 / (1.0 + std::exp((v + 35.0) / 7.0)) + 0.33;
  vt[kF2Tau] = 562.0 * std::exp(-(v + 27.0) * (v + 27.0) / 240.0) +
               31.0 / (1.0 + std::exp((25.0 - v) / 10.0)) +
               80.0 / (1.0 + std::exp((v + 30.0) / 10.0));
  // Exponential factors of the pump, exchanger and GHK currents.
  vt[kNaKFactor] = 1.0 / (1.0 + 0.1245 * std::exp(-0.1 * v * kFRT) + 0.0353 * std::exp(-v * kFRT));
  vt[kNaCaForward] = std::exp(0.35 * v * kFRT);
  vt[kNaCaBackward] = std::exp(-0.65 * v * kFRT);
  vt[kNaCaSaturation] = 1.0 / (1.0 + 0.1 * vt[kNaCaBackward]);
  vt[kIpKFactor] = 1.0 / (1.0 + std::exp((25.0 - v) / 5.98));
  const double x = 2.0 * (v - 15.0) * kFRT;
  vt[kCaLFlux] = 2.0 * kF * x_over_expm1(x);
  vt[kCaLExp] = std::exp(x);
}

template <class Out>
void TenTusscher2006::equations(const double* y, double i_stim, const Params& p, const double* vt,
                                Out& out) {
  using T = TenTusscher2006;
  const double v = y[T::V], cai = y[T::Cai], casr = y[T::CaSR], cass = y[T::CaSS], nai = y[T::Nai],
               ki = y[T::Ki];
  // Reversal potentials.
  const double ek = kRTF * std::log(kKo / ki), ena = kRTF * std::log(kNao / nai);
  const double eks = kRTF * std::log((kKo + 0.03 * kNao) / (ki + 0.03 * nai));
  const double eca = 0.5 * kRTF * std::log(kCao / cai);
  // Voltage-only gates.
  out.vgate(T::m, vt[kMInf], vt[kMTau]);
  out.vgate(T::h, vt[kHJInf], vt[kHTau]);
  out.vgate(T::j, vt[kHJInf], vt[kJTau]);
  out.vgate(T::xr1, vt[kXr1Inf], vt[kXr1Tau]);
  out.vgate(T::xr2, vt[kXr2Inf], vt[kXr2Tau]);
  out.vgate(T::xs, vt[kXsInf], vt[kXsTau]);
  out.vgate(T::r, vt[kRInf], vt[kRTau]);
  out.vgate(T::s, vt[kSInf], vt[kSTau]);
  out.vgate(T::d, vt[kDInf], vt[kDTau]);
  out.vgate(T::f, vt[kFInf], vt[kFTau]);
  out.vgate(T::f2, vt[kF2Inf], vt[kF2Tau]);
  // Currents.
  const double ina =
      14.838 * p.scale[0] * y[T::m] * y[T::m] * y[T::m] * y[T::h] * y[T::j] * (v - ena);
  const double rect = out.tabulated ? ik1_rectification_table(v - ek) : ik1_rectification(v - ek);
  const double ik1 = 5.405 * p.scale[1] * std::sqrt(kKo / 5.4) * rect * (v - ek);
  const double ikr = 0.153 * p.scale[2] * std::sqrt(kKo / 5.4) * y[T::xr1] * y[T::xr2] * (v - ek);
  const double gks = (p.type == CellType::M ? 0.098 : 0.392) * p.scale[3]; // M cells: a quarter
  const double iks = gks * y[T::xs] * y[T::xs] * (v - eks);
  const double ito =
      (p.type == CellType::Endo ? 0.073 : 0.294) * p.scale[4] * y[T::r] * y[T::s] * (v - ek);
  const double ical = 0.0398 * p.scale[5] * y[T::d] * y[T::f] * y[T::f2] * y[T::fCaSS] *
                      vt[kCaLFlux] * (0.25 * cass * vt[kCaLExp] - kCao);
  const double inak = 2.724 * kKo / (kKo + 1.0) * nai / (nai + 40.0) * vt[kNaKFactor];
  const double inaca = 1000.0 *
                       (vt[kNaCaForward] * nai * nai * nai * kCao -
                        vt[kNaCaBackward] * kNao * kNao * kNao * cai * 2.5) /
                       ((87.5 * 87.5 * 87.5 + kNao * kNao * kNao) * (1.38 + kCao)) *
                       vt[kNaCaSaturation];
  const double ipca = 0.1238 * cai / (cai + 0.0005);
  const double ipk = 0.0146 * (v - ek) * vt[kIpKFactor];
  const double icab = 0.000592 * (v - eca), inab = 0.00029 * (v - ena);
  out.current(ina + ik1 + ikr + iks + ito + ical + inak + inaca + ipca + ipk + icab + inab);
  // Subspace-calcium inactivation of ICaL.
  const double cass_ratio = (cass / 0.05) * (cass / 0.05);
  out.gate(T::fCaSS, 0.6 / (1.0 + cass_ratio) + 0.4, 80.0 / (1.0 + cass_ratio) + 2.0);
  // Calcium-induced calcium release: two-state RyR (R' recovers, opens with CaSS^2).
  const double kcasr = 2.5 - 1.5 / (1.0 + (1.5 / casr) * (1.5 / casr));
  const double k1 = 0.15 / kcasr, k2 = 0.045 * kcasr, k3 = 0.06, k4 = 0.005;
  out.gate(T::Rp, k4 / (k2 * cass + k4), 1.0 / (k2 * cass + k4));
  const double open = k1 * cass * cass * y[T::Rp] / (k3 + k1 * cass * cass);
  const double jrel = 0.102 * open * (casr - cass), jleak = 0.00036 * (casr - cai);
  const double jup = 0.006375 / (1.0 + (0.00025 / cai) * (0.00025 / cai)),
               jxfer = 0.0038 * (cass - cai);
  // Free calcium from total-calcium balances with rapid buffering.
  auto buffered = [](double c, double total, double k) {
    return 1.0 / (1.0 + total * k / ((c + k) * (c + k)));
  };
  out.rate(T::Cai, (-(icab + ipca - 2.0 * inaca) * kCm / (2.0 * kVc * kF) +
                    (jleak - jup) * kVsr / kVc + jxfer) *
                       buffered(cai, 0.2, 0.001));
  out.rate(T::CaSS, (-ical * kCm / (2.0 * kVss * kF) + jrel * kVsr / kVss - jxfer * kVc / kVss) *
                        buffered(cass, 0.4, 0.00025));
  out.rate(T::CaSR, (jup - jrel - jleak) * buffered(casr, 10.0, 0.3));
  out.rate(T::Nai, -(ina + inab + 3.0 * inak + 3.0 * inaca) * kCm / (kVc * kF));
  out.rate(T::Ki, -(ik1 + ito + ikr + iks + ipk + i_stim - 2.0 * inak) * kCm / (kVc * kF));
}

template void TenTusscher2006::equations(const double*, double, const Params&, const double*,
                                         detail::RushLarsenOut&);
template void TenTusscher2006::equations(const double*, double, const Params&, const double*,
                                         detail::RhsOut&);

TenTusscher2006Model::TenTusscher2006Model(TenTusscher2006::CellType type)
    : KernelModel(TenTusscher2006::Params{type}) {}

std::string TenTusscher2006Model::id() const {
  switch (p_.type) {
  case TenTusscher2006::CellType::Endo:
    return "tt2006-endo";
  case TenTusscher2006::CellType::M:
    return "tt2006-m";
  default:
    return "tt2006-epi";
  }
}

std::vector<std::string> TenTusscher2006Model::state_names() const {
  return {"V",   "Cai", "CaSR", "CaSS", "Nai", "Ki", "m",  "h",     "j",      "xr1",
          "xr2", "xs",  "r",    "s",    "d",   "f",  "f2", "fCaSS", "R_prime"};
}

std::vector<double> TenTusscher2006Model::initial_state() const {
  // Initial values of the CellML model (epicardial variant, 1 Hz); other types relax to their own
  // limit cycle when paced.
  return {-85.23, 0.000126, 3.64,    0.00036,  8.604,    136.89, 0.00172, 0.7444, 0.7045, 0.00621,
          0.4712, 0.0095,   2.42e-8, 0.999998, 3.373e-5, 0.7888, 0.9755,  0.9953, 0.9073};
}

} // namespace beatfield::ep

#pragma once
#include "ep/cell_kernel.hpp"

namespace beatfield::ep {

// Gates of the TT2006 fast sodium current (m^3 h j; h and j share their steady state), also
// used by the Dutta variant of O'Hara-Rudy.
struct TenTusscherSodiumGates {
  double m_inf, m_tau, hj_inf, h_tau, j_tau; // tau in ms
};
TenTusscherSodiumGates ten_tusscher_sodium_gates(double v_mV);

// ten Tusscher & Panfilov 2006 (Am J Physiol 291:H1088) human ventricular myocyte, endo / M / epi,
// after the CellML model on the Physiome repository (workspace 80d). Calcium in mM, volumes in
// um^3.
struct TenTusscher2006 {
  enum class CellType { Endo, M, Epi };
  struct Params {
    CellType type = CellType::Epi;
    // Conductance factors, in the order of kScalable (heterogeneity maps scale them per node).
    double scale[6] = {1, 1, 1, 1, 1, 1};
  };
  static constexpr int kNumScalable = 6;
  static constexpr const char* kScalable[kNumScalable] = {"gNa", "gK1", "gKr",
                                                          "gKs", "gto", "gCaL"};
  static constexpr int kNumStates = 19;
  enum State { V, Cai, CaSR, CaSS, Nai, Ki, m, h, j, xr1, xr2, xs, r, s, d, f, f2, fCaSS, Rp };

  // Voltage-only terms (tabulated in V by the tissue stepper): gate inf/tau pairs and the
  // exponential factors of INaK, INaCa, IpK and ICaL.
  enum VoltageTerm {
    kMInf,
    kMTau,
    kHJInf,
    kHTau,
    kJTau,
    kXr1Inf,
    kXr1Tau,
    kXr2Inf,
    kXr2Tau,
    kXsInf,
    kXsTau,
    kRInf,
    kRTau,
    kSInf,
    kSTau,
    kDInf,
    kDTau,
    kFInf,
    kFTau,
    kF2Inf,
    kF2Tau,
    kNaKFactor,
    kNaCaForward,
    kNaCaBackward,
    kNaCaSaturation,
    kIpKFactor,
    kCaLFlux,
    kCaLExp,
    kNumVoltageTerms
  };
  static constexpr int kVoltageGateSlots[] = {kMTau, kHTau, kJTau, kXr1Tau, kXr2Tau, kXsTau,
                                              kRTau, kSTau, kDTau, kFTau,   kF2Tau};
  static void voltage_terms(double v, const Params& p, double* vt);
  template <class Out>
  static void equations(const double* y, double i_stim, const Params& p, const double* vt,
                        Out& out);
};

class TenTusscher2006Model final : public detail::KernelModel<TenTusscher2006> {
public:
  explicit TenTusscher2006Model(TenTusscher2006::CellType type);
  std::string id() const override;
  std::vector<std::string> state_names() const override;
  std::vector<double> initial_state() const override;
  int calcium_index() const override { return TenTusscher2006::Cai; }
  std::vector<std::string> scalable_parameters() const override {
    return {std::begin(TenTusscher2006::kScalable), std::end(TenTusscher2006::kScalable)};
  }
};

} // namespace beatfield::ep

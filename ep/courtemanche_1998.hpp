#pragma once
#include "ep/cell_kernel.hpp"

namespace beatfield::ep {

// Courtemanche, Ramirez & Nattel 1998 (Am J Physiol 275:H301) human atrial myocyte, after the
// CellML model. As in van Oosterom & Jacquemet 2009, the stimulus current is carried by
// potassium so the intracellular concentrations stop drifting and paced cells reach a limit
// cycle (Hund et al. 2001 charge conservation). Currents in pA/pF, concentrations in mM.
struct Courtemanche1998 {
  static constexpr int kNumScalable = 7;
  static constexpr const char* kScalable[kNumScalable] = {"gNa", "gK1", "gto", "gKur",
                                                          "gKr", "gKs", "gCaL"};
  struct Params {
    double scale[kNumScalable] = {1, 1, 1, 1, 1, 1, 1};
  };
  static constexpr int kNumStates = 21;
  enum State { V, m, h, j, oa, oi, ua, ui, xr, xs, d, f, fCa, u, v, w, Nai, Ki, Cai, CaUp, CaRel };
  enum VoltageTerm {
    kMInf,
    kMTau,
    kHInf,
    kHTau,
    kJInf,
    kJTau,
    kOaInf,
    kOaTau,
    kOiInf,
    kOiTau,
    kUaInf,
    kUaTau,
    kUiInf,
    kUiTau,
    kXrInf,
    kXrTau,
    kXsInf,
    kXsTau,
    kDInf,
    kDTau,
    kFInf,
    kFTau,
    kWInf,
    kWTau,
    kKurConductance,
    kNaKFactor,
    kNaCaForward,
    kNaCaBackward,
    kNumVoltageTerms
  };
  static constexpr int kVoltageGateSlots[] = {kMTau,  kHTau,  kJTau,  kOaTau, kOiTau, kUaTau,
                                              kUiTau, kXrTau, kXsTau, kDTau,  kFTau,  kWTau};
  static void voltage_terms(double v, const Params& p, double* vt);
  template <class Out>
  static void equations(const double* y, double i_stim, const Params& p, const double* vt,
                        Out& out);
};

class Courtemanche1998Model final : public detail::KernelModel<Courtemanche1998> {
public:
  Courtemanche1998Model() : KernelModel(Courtemanche1998::Params{}) {}
  std::string id() const override { return "courtemanche"; }
  std::vector<std::string> state_names() const override;
  std::vector<double> initial_state() const override;
  int calcium_index() const override { return Courtemanche1998::Cai; }
  std::vector<std::string> scalable_parameters() const override {
    return {std::begin(Courtemanche1998::kScalable), std::end(Courtemanche1998::kScalable)};
  }
};

} // namespace beatfield::ep

#pragma once
#include "ep/tension_model.hpp"

namespace beatfield::ep {

// Rice et al. 2008 (Biophys J 95:2368) myofilament model: troponin C with low and high calcium
// affinity, non-permissive/permissive regulatory units switched by a steep Hill function of the
// troponin occupancy, pre- and post-rotated crossbridges carrying mean strains driven by half
// the sarcomere velocity, and sarcomere overlap. Rat parameters of the paper's Table 1 with
// kn_p = 500 and kp_n = 50 1/s as in its CellML and the authors' Data S1 (the table prints them
// swapped), rates scaled from 37 C by Q10 factors. Active tension = t_ref_kPa times the paper's
// normalised force (Eq. 35). Sarcomere length = sl0_um * fibre stretch.
struct Rice2008Params {
  double temperature_C = 37, sl0_um = 1.9, t_ref_kPa = 120;
  double len_thick_um = 1.65, len_hbare_um = 0.1, len_thin_um = 1.2;
  // Rates in 1/s at 37 C as tabulated (converted to 1/ms in the model); kon in 1/(uM s).
  double kon = 50, koff_l = 250, koff_h = 25, perm50 = 0.5, n_perm = 15, kn_p = 500, kp_n = 50;
  double q_kon = 1.5, q_koff = 1.3, q_kn_p = 1.6, q_kp_n = 1.6;
  double fapp = 500, gapp = 70, gslmod = 6, hf = 2000, hfmdc = 5, hb = 400, gxb = 70;
  double sigma_p = 8, sigma_n = 1, q_fapp = 6.25, q_gapp = 2.5, q_hf = 6.25, q_hb = 6.25,
         q_gxb = 6.25;
  double x0_um = 0.007, x_psi = 2;
  double diastolic_ca_uM = 0.09; // troponin starts at its steady state for this calcium
};

class Rice2008 final : public TensionModel {
public:
  using Params = Rice2008Params;
  enum State { TrpnCaL, TrpnCaH, NNoXB, PNoXB, N, XBprer, XBpostr, XPrer, XPostr, kNumStates };

  explicit Rice2008(Params p = {});
  std::string id() const override { return "rice2008"; }
  std::vector<std::string> state_names() const override;
  std::vector<double> initial_state() const override;
  void step(int n, double dt_ms, const double* cai_mM, const double* stretch,
            const double* stretch_rate_per_ms, double* states, double* tension_kPa) const override;
  double tension_kPa(const double* y, double stretch) const override;
  void rhs(const double* y, double cai_mM, double stretch, double stretch_rate_per_ms,
           double* dydt) const override;

  using Linear = LinearRates<kNumStates>;
  Linear linear_rates(const double* y, double cai_mM, double stretch, double rate) const;

private:
  struct Overlap {
    double thick, thin; // single-overlap fractions (Eqs. 42-46)
  };
  Overlap overlap(double sl_um) const;

  Params p_;
  // Rates at the model temperature in 1/ms (kon in 1/(uM ms)); post-rotated occupancy at the
  // base rates, which normalises force (Eq. 34).
  double kon_, koff_l_, koff_h_, kn_p_, kp_n_, fapp_, gapp_, hf_, hb_, gxb_, xbpostr_max_;
};

} // namespace beatfield::ep

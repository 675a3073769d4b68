#pragma once
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace beatfield::ep {

// A cell-level active tension model driven by cytosolic calcium, fibre stretch lambda and its
// rate. States are structure-of-arrays like the ionic models (state k of cell i at k * n + i).
class TensionModel {
public:
  virtual ~TensionModel() = default;
  virtual std::string id() const = 0;
  virtual std::vector<std::string> state_names() const = 0;
  // Resting state at lambda = 1 and diastolic calcium.
  virtual std::vector<double> initial_state() const = 0;
  // Steady state at constant calcium and stretch (a second of the model's own steps from
  // initial_state()): where the troponin takes its calcium from the cell (strong coupling), a
  // beat must start with it bound in equilibrium, not drain the cytosol in the first steps.
  std::vector<double> steady_state(double cai_mM, double stretch) const;
  int num_states() const { return static_cast<int>(state_names().size()); }
  // State holding the fraction of troponin C with bound calcium (strong coupling with an ionic
  // model's troponin buffer), or -1.
  virtual int troponin_index() const { return -1; }

  // Advances cells [0, n) by dt with the inputs held over the step (exponential update of each
  // state, stable for steps of a millisecond), then writes their active tension (kPa).
  virtual void step(int n, double dt_ms, const double* cai_mM, const double* stretch,
                    const double* stretch_rate_per_ms, double* states,
                    double* tension_kPa) const = 0;
  // Velocity dependence taken implicitly by the mechanics: over an interval of dt_ms at a
  // constant stretch rate, a stretch change d changes each cell's tension by about
  // kPa_per_stretch * d, through states linear in the rate (Land's distortions); the interval is
  // first stepped at zero rate, the mechanics solves with that linear part, then
  // apply_stretch_change adds the change found to the states. Models without such states: 0 and
  // nothing.
  virtual void stretch_change_response(int n, double /*dt_ms*/, const double* /*stretch*/,
                                       const double* /*states*/, double* kPa_per_stretch) const {
    std::fill_n(kPa_per_stretch, n, 0.0);
  }
  virtual void apply_stretch_change(int /*n*/, double /*dt_ms*/, const double* /*stretch*/,
                                    const double* /*stretch_change*/, double* /*states*/,
                                    double* /*tension_kPa*/) const {}
  // Active tension of one cell (AoS state) at stretch lambda.
  virtual double tension_kPa(const double* y, double stretch) const = 0;
  // Right-hand side of one cell for reference integrators.
  virtual void rhs(const double* y, double cai_mM, double stretch, double stretch_rate_per_ms,
                   double* dydt) const = 0;
};

// A tension model's equations at frozen inputs, each state's as dy/dt = source - sink * y with
// source and sink from the other states: the form both models integrate exponentially.
template <int N> struct LinearRates {
  double source[N], sink[N];
  void derivative(const double* y, double* dydt) const {
    for (int k = 0; k < N; ++k) dydt[k] = source[k] - sink[k] * y[k];
  }
  // Every state advanced by h with its coefficients frozen (exact for each; finite as sink -> 0).
  void advance(double* y, double h) const {
    for (int k = 0; k < N; ++k) {
      const double x = sink[k] * h, decay = std::expm1(-x); // exp(-x) - 1, exact near 0
      const double phi = x > 1e-8 ? -decay / x : 1 - 0.5 * x;
      y[k] = y[k] * (1.0 + decay) + source[k] * h * phi;
    }
  }
};

// Exponential midpoint step (second order, Perego & Veneziani 2009's second-order Rush-Larsen
// idea): the coefficients at the state half a step on, applied from the start. `rates(y)` gives
// the LinearRates at state y (inputs frozen). The frozen-coefficient step alone is first order:
// at Land's crossbridge rates (0.36 /ms) it lags by about 2% of a twitch at 0.25 ms steps.
template <int N, class Rates> void advance_midpoint(double* y, double h, const Rates& rates) {
  double half[N];
  std::copy_n(y, N, half);
  rates(half).advance(half, 0.5 * h);
  rates(half).advance(y, h);
}

// Model ids: land2017, rice2008, scaled to the reference tension t_ref_kPa (both papers: 120 kPa).
// Throws Error listing them for an unknown id.
std::unique_ptr<TensionModel> make_tension_model(const std::string& id, double t_ref_kPa = 120);
std::vector<std::string> tension_model_ids();

} // namespace beatfield::ep

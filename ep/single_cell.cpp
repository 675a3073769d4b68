#include "ep/single_cell.hpp"

#include "core/stiff_ode.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace beatfield::ep {

bool PacingProtocol::stimulating(double t) const {
  const double phase = std::fmod(t, cycle_length_ms);
  return phase >= stimulus_start_ms && phase < stimulus_start_ms + stimulus_duration_ms;
}

CellTrace pace_rush_larsen(const IonicModel& model, const PacingProtocol& p, double dt,
                           std::vector<double> y, int record_every,
                           const std::vector<double>& factors) {
  std::vector<const double*> scalings;
  for (const double& f : factors) scalings.push_back(&f);
  if (y.empty()) y = model.initial_state();
  const long steps = std::lround(p.duration_ms() / dt);
  CellTrace trace;
  for (long n = 0; n < steps; ++n) {
    const double t = n * dt;
    if (n % record_every == 0) {
      trace.t_ms.push_back(t), trace.v_mV.push_back(y[0]);
      if (model.calcium_index() >= 0) trace.cai_mM.push_back(y[model.calcium_index()]);
    }
    const double stim = p.stimulating(t + 0.5 * dt) ? p.stimulus_uA_per_uF : 0.0;
    double i_ion;
    model.step(1, dt, y.data(), &stim, &i_ion,
               factors.empty() ? nullptr : scalings.data()); // n = 1: AoS = SoA
    y[0] -= dt * (i_ion + stim);
  }
  trace.final_state = y;
  return trace;
}

CellTrace pace_cvode(const IonicModel& model, const PacingProtocol& p, double record_dt,
                     double rtol, double atol, std::vector<double> y0) {
  if (y0.empty()) y0 = model.initial_state();
  double stim = 0;
  StiffOde ode([&](double, const double* y, double* dydt) { model.rhs(y, stim, dydt); }, y0, 0.0,
               rtol, atol, 1.0);
  CellTrace trace;
  const double end = p.duration_ms();
  double t = 0;
  auto record = [&] {
    trace.t_ms.push_back(t), trace.v_mV.push_back(ode.state()[0]);
    if (model.calcium_index() >= 0) trace.cai_mM.push_back(ode.state()[model.calcium_index()]);
  };
  record();
  // Segment boundaries: stimulus on/off edges and output times.
  for (int beat = 0; beat < p.beats; ++beat) {
    const double b0 = beat * p.cycle_length_ms;
    const double edges[3] = {b0 + p.stimulus_start_ms,
                             b0 + p.stimulus_start_ms + p.stimulus_duration_ms,
                             b0 + p.cycle_length_ms};
    for (int e = 0; e < 3; ++e) {
      stim = e == 1 ? p.stimulus_uA_per_uF : 0.0;
      const double stop = std::min(edges[e], end);
      ode.restart(); // at each discontinuity
      while (t < stop - 1e-12) {
        const double next_out = (std::floor(t / record_dt + 1e-9) + 1) * record_dt;
        ode.advance_to(std::min(stop, next_out));
        t = ode.time();
        if (std::abs(t - next_out) < 1e-9) record();
      }
    }
  }
  trace.final_state.assign(ode.state(), ode.state() + ode.size());
  return trace;
}

double action_potential_duration(const CellTrace& tr, double beat_start, double beat_end,
                                 double repol) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  size_t i0 = 0, i1 = tr.t_ms.size();
  while (i0 < tr.t_ms.size() && tr.t_ms[i0] < beat_start) ++i0;
  while (i1 > i0 && tr.t_ms[i1 - 1] > beat_end) --i1;
  if (i1 - i0 < 3) return nan;
  const double rest = tr.v_mV[i0];
  size_t up = i0, peak = i0;
  double best = -1e300;
  for (size_t k = i0 + 1; k < i1; ++k) {
    const double dv = (tr.v_mV[k] - tr.v_mV[k - 1]) / (tr.t_ms[k] - tr.t_ms[k - 1]);
    if (dv > best) best = dv, up = k;
    if (tr.v_mV[k] > tr.v_mV[peak]) peak = k;
  }
  const double level = tr.v_mV[peak] - repol * (tr.v_mV[peak] - rest);
  if (tr.v_mV[peak] - rest < 30) return nan; // no action potential
  for (size_t k = peak + 1; k < i1; ++k)
    if (tr.v_mV[k] < level) {
      const double f = (tr.v_mV[k - 1] - level) / (tr.v_mV[k - 1] - tr.v_mV[k]);
      const double t_cross = tr.t_ms[k - 1] + f * (tr.t_ms[k] - tr.t_ms[k - 1]);
      const double t_up = 0.5 * (tr.t_ms[up] + tr.t_ms[up - 1]);
      return t_cross - t_up;
    }
  return nan;
}

} // namespace beatfield::ep

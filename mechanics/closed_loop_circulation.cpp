#include "mechanics/closed_loop_circulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace beatfield::mechanics {
namespace {

double phase_in(double t_ms, double start_ms, double period_ms) {
  const double d = std::fmod(t_ms - start_ms, period_ms);
  return d < 0 ? d + period_ms : d;
}

} // namespace

double ElastanceChamber::activation(double t, double period) const {
  const double pi = std::numbers::pi;
  const double tc = contraction_duration * period, tr = relaxation_duration * period;
  const double rise = phase_in(t, contraction_start * period, period);
  const double fall = phase_in(t, contraction_start * period + tc, period);
  double e = 0;
  if (rise < tc) e += 0.5 * (1 - std::cos(pi * rise / tc));
  if (fall < tr) e += 0.5 * (1 + std::cos(pi * fall / tr));
  return std::clamp(e, 0.0, 1.0);
}

double ElastanceChamber::pressure_mmHg(double volume, double t, double period) const {
  return (passive_mmHg_per_mL + active_mmHg_per_mL * activation(t, period)) *
         (volume - rest_volume_mL);
}

ClosedLoopCirculation::ClosedLoopCirculation(CirculationParams p) : p_(p) {}

std::vector<double> ClosedLoopCirculation::initial_state() const {
  return {65, 120, 65, 145, 80, p_.initial_sys_ven_mmHg, 35, 24, 0, 0, 0, 0};
}

ClosedLoopCirculation::ValveFlows ClosedLoopCirculation::valve_flows(const double* y,
                                                                     const Pressures& c) const {
  // Smooth diode: log10 R moves from open to closed as the downstream pressure exceeds the
  // upstream one, through an arctan Heaviside (Regazzoni et al. 2022) of valve_transition_mmHg.
  const double lo = std::log10(p_.valve_open * 1e3), hi = std::log10(p_.valve_closed * 1e3);
  const double scale = std::numbers::pi / 2 / p_.valve_transition_mmHg;
  auto flow = [&](double up, double down) {
    const double h = std::atan(scale * (down - up)) / std::numbers::pi + 0.5;
    return (up - down) / std::pow(10.0, lo + (hi - lo) * h); // mL/ms
  };
  return {flow(c[LA], c[LV]), flow(c[LV], y[PSysAr]), flow(c[RA], c[RV]), flow(c[RV], y[PPulAr])};
}

void ClosedLoopCirculation::rhs(const double* y, const Pressures& c, double* d) const {
  const ValveFlows v = valve_flows(y, c);
  d[VLa] = y[QPulVen] - v.mitral;
  d[VLv] = v.mitral - v.aortic;
  d[VRa] = y[QSysVen] - v.tricuspid;
  d[VRv] = v.tricuspid - v.pulmonary;
  d[PSysAr] = (v.aortic - y[QSysAr]) / p_.sys_ar.compliance;
  d[PSysVen] = (y[QSysAr] - y[QSysVen]) / p_.sys_ven.compliance;
  d[PPulAr] = (v.pulmonary - y[QPulAr]) / p_.pul_ar.compliance;
  d[PPulVen] = (y[QPulAr] - y[QPulVen]) / p_.pul_ven.compliance;
  // L dQ/dt = p_in - p_out - R Q, with R and L converted to ms.
  auto inertial = [](const Compartment& k, double q, double p_in, double p_out) {
    return (p_in - p_out - k.resistance * 1e3 * q) / (k.inertance * 1e6);
  };
  d[QSysAr] = inertial(p_.sys_ar, y[QSysAr], y[PSysAr], y[PSysVen]);
  d[QSysVen] = inertial(p_.sys_ven, y[QSysVen], y[PSysVen], c[RA]);
  d[QPulAr] = inertial(p_.pul_ar, y[QPulAr], y[PPulAr], y[PPulVen]);
  d[QPulVen] = inertial(p_.pul_ven, y[QPulVen], y[PPulVen], c[LA]);
}

ClosedLoopCirculation::Pressures ClosedLoopCirculation::elastance_pressures(const double* y,
                                                                            double t) const {
  const double T = p_.period_ms;
  return {p_.la.pressure_mmHg(y[VLa], t, T), p_.lv.pressure_mmHg(y[VLv], t, T),
          p_.ra.pressure_mmHg(y[VRa], t, T), p_.rv.pressure_mmHg(y[VRv], t, T)};
}

double ClosedLoopCirculation::blood_volume_mL(const double* y) const {
  return y[VLa] + y[VLv] + y[VRa] + y[VRv] + p_.sys_ar.compliance * y[PSysAr] +
         p_.sys_ven.compliance * y[PSysVen] + p_.pul_ar.compliance * y[PPulAr] +
         p_.pul_ven.compliance * y[PPulVen];
}

} // namespace beatfield::mechanics

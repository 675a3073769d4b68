#include "ecg/beat_comparison.hpp"

#include "core/error.hpp"
#include "ecg/signal_statistics.hpp"

#include <cmath>

namespace beatfield::ecg {
namespace {

// Scale per the normalisation setting; returns the factor applied to T amplitudes (lead-II-R).
EcgRecord normalised(const EcgRecord& b, const BeatFiducials& f, const std::string& how,
                     double* t_scale) {
  EcgRecord n = b;
  *t_scale = 1;
  if (how == "lead-II-R") {
    const int ii = b.lead_index("II");
    double r = f.r_amplitude_mV[ii];
    if (!(r > 0.05))
      r = (b.mV.col(ii).array() - f.baseline_mV[ii]).abs().maxCoeff(); // no upright R
    if (!(r > 0)) throw Error(b.source + ": lead II is flat; cannot normalise to its R peak");
    n.mV /= r;
    *t_scale = 1 / r;
  } else if (how == "zscore") {
    for (Eigen::Index c = 0; c < n.mV.cols(); ++c) {
      const double mean = n.mV.col(c).mean();
      const double sd = std::sqrt((n.mV.col(c).array() - mean).square().mean());
      n.mV.col(c) = (n.mV.col(c).array() - mean) / (sd > 0 ? sd : 1);
    }
  } else if (how != "none") {
    throw Error("unknown normalisation '" + how + "' (lead-II-R, zscore, none)");
  }
  return n;
}

struct Overlap {
  int sim_start, ref_start, length;
};
Overlap overlap(int ns, int nr, int lag) { // ref index = sim index + lag
  const int s0 = std::max(0, -lag), s1 = std::min(ns, nr - lag);
  return {s0, s0 + lag, std::max(0, s1 - s0)};
}

double mean_r(const EcgRecord& s, const EcgRecord& r, int lag) {
  const Overlap o = overlap(s.num_samples(), r.num_samples(), lag);
  if (o.length < 10) return -2;
  return mean_pearson(s.mV.middleRows(o.sim_start, o.length),
                      r.mV.middleRows(o.ref_start, o.length));
}

double average(const std::vector<LeadComparison>& l, int first, int count) {
  double s = 0;
  for (int k = first; k < first + count; ++k) s += l[k].r;
  return s / count;
}

} // namespace

BeatComparison compare_beats(const EcgRecord& sim_in, const EcgRecord& ref_in, int ref_r_index,
                             const ComparisonSettings& cfg) {
  const EcgRecord sim = sim_in.twelve_leads(), ref = ref_in.twelve_leads();
  if (std::abs(sim.fs_hz - ref.fs_hz) > 1e-6 * sim.fs_hz)
    throw Error("compare_beats: sampling rates differ (" + std::to_string(sim.fs_hz) + " and " +
                std::to_string(ref.fs_hz) + " Hz); resample first");
  BeatComparison out;
  out.sim = find_fiducials(sim);
  out.ref = find_fiducials(ref, ref_r_index);
  double ts, tr;
  const EcgRecord s = normalised(sim, out.sim, cfg.normalisation, &ts),
                  r = normalised(ref, out.ref, cfg.normalisation, &tr);
  const double ms = 1000.0 / sim.fs_hz;
  int lag = out.ref.qrs_onset - out.sim.qrs_onset;
  if (cfg.alignment == "xcorr") {
    const int window = static_cast<int>(cfg.max_lag_ms / ms);
    int best = lag;
    double best_r = -3;
    for (int l = lag - window; l <= lag + window; ++l)
      if (const double c = mean_r(s, r, l); c > best_r) best_r = c, best = l;
    lag = best;
  } else if (cfg.alignment != "qrs-onset") {
    throw Error("unknown alignment '" + cfg.alignment + "' (xcorr, qrs-onset)");
  }
  const Overlap o = overlap(s.num_samples(), r.num_samples(), lag);
  if (o.length * ms < 200)
    throw Error("compare_beats: the aligned beats overlap by less than 200 ms");
  out.lag_ms = lag * ms;
  out.overlap_ms = o.length * ms;
  out.sim_normalised = s, out.ref_normalised = r;
  out.sim_normalised.t0_ms = out.ref_normalised.t0_ms = r.t0_ms + o.ref_start * ms;
  out.sim_normalised.mV = s.mV.middleRows(o.sim_start, o.length);
  out.ref_normalised.mV = r.mV.middleRows(o.ref_start, o.length);
  for (int k = 0; k < 12; ++k) {
    LeadComparison c;
    c.lead = kTwelveLeads[k];
    c.r = pearson(out.sim_normalised.mV.col(k), out.ref_normalised.mV.col(k));
    c.rmse = rmse(out.sim_normalised.mV.col(k), out.ref_normalised.mV.col(k));
    c.qt_sim_ms = out.sim.qt_ms[k], c.qt_ref_ms = out.ref.qt_ms[k];
    c.t_amp_sim = out.sim.t_amplitude_mV[k] * ts, c.t_amp_ref = out.ref.t_amplitude_mV[k] * tr;
    c.t_end_sim_ms = out.sim.t_end_ms[k] + out.lag_ms, c.t_end_ref_ms = out.ref.t_end_ms[k];
    out.leads.push_back(c);
  }
  out.r_mean_einthoven = average(out.leads, 0, 3);
  out.r_mean_wilson = average(out.leads, 6, 6);
  out.r_mean_9 = (3 * out.r_mean_einthoven + 6 * out.r_mean_wilson) / 9;
  out.r_mean_12 = average(out.leads, 0, 12);
  return out;
}

} // namespace beatfield::ecg

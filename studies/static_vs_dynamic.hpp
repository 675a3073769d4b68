#pragma once
#include "core/config.hpp"
#include "core/run_folder.hpp"

#include <filesystem>
#include <optional>

namespace beatfield {

// `beatfield study static-vs-dynamic`: the dynamic beat (run here, or reused from a run folder
// of `beat --dynamic`) and its Vm on three static geometries (end-diastasis, end-diastole,
// end-systole; moved once each, study.*_ms or the volume curve), compared per standard lead and
// wave (P, QRS, T): amplitudes and their differences (mV, %), wave ends (tangent method; P from
// the sinus node, QRS and T from the earliest ventricular activation) and their differences (ms),
// RMS differences; as CSV, Markdown, figures (lead overlays with the cardiac phases shaded, BSPM
// maps of the T amplitude and of each static case's % difference, masked where |T| < 0.5 mV)
// and metrics.json ({p,qrs,t}_amp_<lead>_<variant>_mv and _pct, {p,qrs,t}_end_<lead>_<variant>_ms,
// rms_{p,qrs,t}_<lead>_<variant>_mv).
void run_static_vs_dynamic(const Config& cfg, RunFolder& run, bool quiet,
                           const std::optional<std::filesystem::path>& dynamic_run);

} // namespace beatfield

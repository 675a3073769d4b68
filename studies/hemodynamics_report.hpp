#pragma once
#include "core/run_folder.hpp"
#include "mechanics/hemodynamics.hpp"

#include <vector>

namespace beatfield {

// A beat's haemodynamics in a run folder: circulation.csv (every sample: time, chamber volumes
// and pressures, aortic and pulmonary artery pressure, valve flows, phase), pv_loops.png (LV and
// RV of the last beat), pressure_volume.png (pressures and volumes over time, the last beat's
// phases shaded), and the last beat's metrics (lv_ef, lv_edv_ml, ..., aortic_sys_mmhg, ...,
// phase_<name>_start_ms).
void report_hemodynamics(RunFolder& run, const std::vector<mechanics::HemodynamicSample>& all,
                         const std::vector<mechanics::HemodynamicSample>& last_beat);

// When a beat counts as periodic: its largest change from the beat before (mechanics::beat_change)
// within these.
struct PeriodicCriterion {
  double volume_mL = 1, pressure_mmHg = 1;
};

// A run of one or more beats of cycle_ms: report_hemodynamics with its last complete beat (the
// last, partial, one when none is complete), beats.csv with each complete beat's metrics and its
// change from the beat before, the metric beats_complete and, from two complete beats on,
// beat_change_volume_ml and beat_change_pressure_mmhg from the last but one to the last (how far
// the rhythm is from periodic) and periodic_from_beat (mechanics::first_periodic_beat by
// `periodic`; 0 while no beat is).
void report_beats(RunFolder& run, const std::vector<mechanics::HemodynamicSample>& all,
                  double cycle_ms, const PeriodicCriterion& periodic = {});

} // namespace beatfield

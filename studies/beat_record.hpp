#pragma once
#include "core/io/state_file.hpp"
#include "mechanics/hemodynamics.hpp"

#include <vector>

namespace beatfield {

// What the coupled beat's metrics accumulate over its steps: the haemodynamic samples, the
// largest AV-plane descents (mm), the twist (deg) and the apex's shift toward the base (mm) at the
// smallest LV volume (of the beat under way: reset_motion at each new cycle), and the solver's
// counts, and the smallest det F of the solid over the whole run (its cell and time: where a stall
// or a failed remesh starts). Saved with a checkpoint so that a restarted beat reports the whole
// beat.
struct BeatRecord {
  std::vector<mechanics::HemodynamicSample> samples;
  double esv_mL = 1e300, twist_apex_deg = 0, twist_base_deg = 0, apex_shift_mm = 0;
  double avpd_lv_mm = 0, avpd_rv_mm = 0, avpd_septum_mm = 0;
  int newton_iterations = 0, cuts = 0;
  double min_det_F = 1e300, min_det_F_ms = 0;
  int min_det_F_cell = -1;

  void reset_motion() {
    esv_mL = 1e300, twist_apex_deg = twist_base_deg = apex_shift_mm = 0;
    avpd_lv_mm = avpd_rv_mm = avpd_septum_mm = 0;
  }
  void note_det_F(double det_F, int cell, double t_ms) {
    if (det_F < min_det_F) min_det_F = det_F, min_det_F_cell = cell, min_det_F_ms = t_ms;
  }
  void save(io::StateArrays& out) const;
  void load(const io::StateArrays& in);
};

} // namespace beatfield

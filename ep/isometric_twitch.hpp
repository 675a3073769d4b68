#pragma once
#include "ep/single_cell.hpp"
#include "ep/tension_model.hpp"

#include <vector>

namespace beatfield::ep {

struct TwitchTrace {
  std::vector<double> t_ms, tension_kPa;
  std::vector<double> final_state; // tension-model state at the end
  double peak_kPa = 0, time_to_peak_ms = 0;
};

// Drives a tension model with the calcium of a recorded single-cell beat at a fixed stretch
// (isometric), `beats` times in a row from `state` (the model's rest when empty), and returns
// the last repetition. Time to peak is measured from the trace start.
TwitchTrace isometric_twitch(const TensionModel& model, const CellTrace& beat, double stretch,
                             int beats = 1, std::vector<double> state = {});

} // namespace beatfield::ep

#pragma once
#include "core/config.hpp"

#include <string>
#include <vector>

namespace beatfield {

struct PacedCell {
  std::vector<double> state; // at the start of a beat
  int beats = 0;             // beats paced (0: the model's published initial state)
  bool converged = false;
  double apd90_ms = 0; // of the last paced beat
};

// State of ionic model `id` on its limit cycle at beat.cycle_length_ms, paced with the tissue's
// own Rush-Larsen stepper at ep.dt_ms (so the tissue starts on the limit cycle of the scheme it
// runs) until every state changes by less than ep.prepace_tolerance from one beat to the next,
// or ep.prepace_max_beats (0: the published initial state). Cached under ep.cache_dir/states.
PacedCell paced_cell(const Config& config, const std::string& id, bool* from_cache = nullptr);

// Factor of gKs at the apex that shortens the APD90 of model `id`, paced at the beat's cycle
// length, by the fraction ep.apex_apd_shortening (1 when it is 0). Bisection on the logarithm of
// the factor; each trial paces the cell 10 beats from its limit cycle. Throws Error naming the
// setting when no factor up to 1000 reaches the target. Cached like paced_cell.
double apex_gks_factor(const Config& config, const std::string& id);

} // namespace beatfield

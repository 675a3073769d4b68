#pragma once
#include "core/config.hpp"
#include "mechanics/closed_loop_circulation.hpp"

namespace beatfield {

// The [circulation] keys: resistance, compliance and inertance of the four Windkessel
// compartments and the valves' resistances, defaults from mechanics::CirculationParams.
void add_circulation_settings(Schema& schema);
// The circulation of a study: those keys, and beat.cycle_length_ms as the heart period.
mechanics::CirculationParams circulation_params(const Config& config);

} // namespace beatfield

#pragma once
#include "core/config.hpp"
#include "core/run_folder.hpp"

namespace beatfield {

// The electromechanical beat on the built-in model (no torso): whole-heart EP as in
// run_heart_beat, the tension model at every EP node, the cardiac tissue's solid inflated to the
// diastatic pressures and then stepped by Newmark with its four cavities coupled to the closed
// loop and the epicardium in penalty contact with the pericardial sac ([mech] settings).
// Writes circulation.csv, pv_loops.png, pressure_volume.png, heart.xdmf (the deforming solid),
// vm.xdmf (Vm on the moving EP mesh) and metrics (EF, volumes, pressures, phase starts, AV-plane
// descent, apical and basal twist). A step that fails after its retries stops the run with the
// outputs so far and an Error naming the time.
void run_coupled_beat(const Config& config, RunFolder& run, bool quiet);

} // namespace beatfield

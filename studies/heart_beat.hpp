#pragma once
#include "core/config.hpp"
#include "core/run_folder.hpp"

namespace beatfield {

// One heart beat on the built-in model with a fixed (end-diastatic) geometry: whole-heart
// monodomain EP with the sinus-node / AV-delay / Purkinje-root-site protocol, and the forward
// problem on the torso every output step. Writes leads.csv, WFDB, ecg.png, bspm.xdmf (body
// surface, referenced to the WCT), vm.xdmf, maps.vtu (activation, APD90) and metrics.
void run_heart_beat(const Config& config, RunFolder& run, bool quiet);

} // namespace beatfield

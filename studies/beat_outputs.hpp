#pragma once
#include "core/config.hpp"
#include "core/run_folder.hpp"
#include "core/surface.hpp"
#include "data/heart_model.hpp"
#include "ecg/ecg_record.hpp"

#include <Eigen/Core>
#include <string>

namespace beatfield {

// BSPM maps at chosen instants (beat.bspm_map_times_ms, or the peaks of the surface RMS in the
// QRS and after it) and a movie of the whole run (bspm.avi); frames: body-surface nodes x times
// every `every_ms` from `t0_ms`.
void write_bspm_figures(const Config& cfg, const SurfaceMesh& body, const Eigen::MatrixXd& frames,
                        double every_ms, double t0_ms, const data::HeartModel& model,
                        RunFolder& run);
// leads.csv, WFDB (leads.hea/.dat) and ecg.png of a 12-lead record.
void write_ecg_outputs(RunFolder& run, const ecg::EcgRecord& leads, const std::string& label,
                       const std::string& title);

} // namespace beatfield

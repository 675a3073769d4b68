#pragma once
#include "core/config.hpp"
#include "ep/cv_calibration.hpp"

#include <string>

namespace beatfield {

// Conductivities of ionic model `id` calibrated for the [ep] settings at mesh spacing dx
// (targets ep.cv_along_mm_per_s and ep.cv_across_mm_per_s), cached as JSON under ep.cache_dir by
// a key of everything the result depends on, so studies calibrate once per model, resolution
// and time step.
ep::CvCalibration calibrated_conductivities(const Config& config, const std::string& id,
                                            double dx_mm, bool* from_cache = nullptr);

} // namespace beatfield

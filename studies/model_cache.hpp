#pragma once
#include "core/config.hpp"
#include "data/heart_model.hpp"

#include <filesystem>

namespace beatfield {

// Built-in model settings from the [model] section (preset, then any non-zero overrides).
data::ModelSettings model_settings(const Config& config);

// The built-in model for these settings, from model.cache_dir/model-<hash> when it was built
// before, else built and stored there. `folder` receives the cache folder.
data::HeartModel cached_model(const Config& config, bool quiet,
                              std::filesystem::path* folder = nullptr);

// Conductivity per conductor label from the [conductivity] section; myocardium labels get
// `myocardium_S_per_m` (a bulk value for a passive torso solve).
std::map<int, double> label_conductivities(const Config& config, double myocardium_S_per_m);

} // namespace beatfield

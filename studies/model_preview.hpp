#pragma once
#include "data/heart_model.hpp"

#include <filesystem>

namespace beatfield {

// PNG preview of a heart-in-torso model: frontal and left-lateral orthographic views, body
// surface as a wireframe, lungs and liver shaded, the heart's outer surface shaded by region,
// electrodes marked and named.
void write_model_preview(const std::filesystem::path& png, const data::HeartModel& model);

} // namespace beatfield

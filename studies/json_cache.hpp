#pragma once
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace beatfield {

// The result of `compute`, cached as dir/<name>-<hash of key>.json: reused when the stored key
// equals `key` exactly, recomputed and rewritten when the file is missing or damaged. Studies
// cache per-model preparations this way (calibrated conductivities, limit-cycle states).
nlohmann::json cached_json(const std::filesystem::path& dir, const std::string& name,
                           const nlohmann::json& key,
                           const std::function<nlohmann::json()>& compute,
                           bool* from_cache = nullptr);

} // namespace beatfield

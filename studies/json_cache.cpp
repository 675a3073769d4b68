#include "studies/json_cache.hpp"

#include <fstream>
#include <unistd.h>

namespace beatfield {

nlohmann::json cached_json(const std::filesystem::path& dir, const std::string& name,
                           const nlohmann::json& key,
                           const std::function<nlohmann::json()>& compute, bool* from_cache) {
  const auto file =
      dir / (name + "-" + std::to_string(std::hash<std::string>{}(key.dump())) + ".json");
  if (std::filesystem::exists(file)) {
    try {
      nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
      if (j.at("key") == key) {
        if (from_cache) *from_cache = true;
        return j.at("value");
      }
    } catch (const std::exception&) {
      // A damaged cache entry is recomputed below.
    }
  }
  if (from_cache) *from_cache = false;
  nlohmann::json value = compute();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  // Written to a temporary name first so a concurrent reader never sees half a file.
  const auto tmp = file.string() + ".tmp" + std::to_string(::getpid());
  std::ofstream(tmp) << nlohmann::json{{"key", key}, {"value", value}}.dump(2);
  std::filesystem::rename(tmp, file, ec);
  return value;
}

} // namespace beatfield

#include "studies/reload_cache.hpp"

#include <fstream>
#include <functional>
#include <unistd.h>

namespace beatfield {

ReloadCache::ReloadCache(const Config& cfg, const std::string& model_hash) {
  const nlohmann::json all = cfg.to_json();
  // Not [circulation]: the inflation does not see it, and the beat's 0D start is derived anew.
  for (const char* section : {"model", "ep", "mech", "beat"})
    if (all.contains(section)) key_[section] = all.at(section);
  for (const auto& [section, name] : {std::pair{"model", "cache_dir"},
                                      {"ep", "cache_dir"},
                                      {"ep", "rest_dt_ms"}, // act in the beat only
                                      {"ep", "rest_rate_mV_per_ms"},
                                      {"mech", "tension_dt_ms"},
                                      {"mech", "output_every_ms"},
                                      {"mech", "tether_beat_scale"}, // act after the inflation
                                      {"mech", "robin_beat_scale"},
                                      {"mech", "robin_beat_profile"},
                                      {"mech", "tension_reference_stretch"}, // passive inflation
                                      {"mech", "ventricular_t_ref_kPa"},
                                      {"mech", "atrial_t_ref_kPa"},
                                      {"mech", "tension_stretch_rate"},
                                      {"mech", "newton_krylov_rescue"}, // set for the beat only
                                      {"mech", "newton_stale_iterations_per_factorization"},
                                      {"beat", "duration_ms"},
                                      {"beat", "beats"},
                                      {"beat", "output_every_ms"},
                                      {"beat", "checkpoint_every_ms"},
                                      {"beat", "vm_every_ms"},
                                      {"beat", "movie_every_ms"},
                                      {"beat", "bspm_map_times_ms"},
                                      {"beat", "periodic_volume_ml"}, // reporting only
                                      {"beat", "periodic_pressure_mmhg"},
                                      {"beat", "restart_from"},
                                      {"beat", "overlap_torso"},
                                      {"beat", "overlap_blas_threads"},
                                      {"beat", "reload_cache"}})
    if (key_.contains(section)) key_[section].erase(name);
  key_["model_hash"] = model_hash;
  key_["version"] = 3; // raised when the inflation's code changes what it gives
  const std::filesystem::path dir =
      std::filesystem::path(cfg.get_string("ep.cache_dir")) / "reload";
  const std::string stem = "reload-" + std::to_string(std::hash<std::string>{}(key_.dump()));
  state_file_ = dir / (stem + ".h5");
  key_file_ = dir / (stem + ".json");
}

std::unique_ptr<io::StateArrays> ReloadCache::load() const {
  try {
    if (!std::filesystem::exists(key_file_) || !std::filesystem::exists(state_file_))
      return nullptr;
    if (nlohmann::json::parse(std::ifstream(key_file_)) != key_) return nullptr;
    return std::make_unique<io::StateArrays>(io::StateArrays::read(state_file_));
  } catch (const std::exception&) {
    return nullptr; // a damaged entry is recomputed and rewritten
  }
}

void ReloadCache::store(const io::StateArrays& state) const {
  std::error_code ec;
  std::filesystem::create_directories(key_file_.parent_path(), ec);
  state.write(state_file_); // written whole or not at all
  const std::string tmp = key_file_.string() + ".tmp" + std::to_string(::getpid());
  std::ofstream(tmp) << key_.dump(2);
  std::filesystem::rename(tmp, key_file_, ec);
}

} // namespace beatfield

#include "studies/model_cache.hpp"

#include "core/error.hpp"
#include "data/model_labels.hpp"

#include <cstdio>
#include <unistd.h>

namespace beatfield {

data::ModelSettings model_settings(const Config& config) {
  data::ModelSettings s = data::model_preset(config.get_string("model.preset"));
  if (const double h = config.get_double("model.heart_mm"); h > 0) s.heart_mm = h;
  if (const double h = config.get_double("model.torso_mm"); h > 0) s.torso_mm = h;
  if (const double h = config.get_double("model.mech_mm"); h > 0) s.mech_mm = h;
  s.geometry.layer_mm = config.get_double("model.layer_mm");
  s.placement.azimuth_deg = config.get_double("model.azimuth_deg");
  s.placement.elevation_deg = config.get_double("model.elevation_deg");
  s.fibres.endo_helix_deg = config.get_double("model.endo_helix_deg");
  s.fibres.epi_helix_deg = config.get_double("model.epi_helix_deg");
  return s;
}

data::HeartModel cached_model(const Config& config, bool quiet, std::filesystem::path* folder) {
  const data::ModelSettings s = model_settings(config);
  const std::filesystem::path dir = std::filesystem::path(config.get_string("model.cache_dir")) /
                                    ("model-" + data::model_hash(s));
  if (folder) *folder = dir;
  if (std::filesystem::exists(dir / "model.json")) return data::read_model(dir);
  if (!quiet)
    std::fprintf(stderr, "building the %s model into %s\n", s.preset.c_str(), dir.string().c_str());
  data::HeartModel model = data::build_model(s, [quiet](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "  %s\n", line.c_str());
  });
  // Write into a temporary folder and rename, so an interrupted build leaves no partial model.
  // Another process may build the same model at the same time: the first rename wins.
  const std::filesystem::path tmp = dir.string() + ".partial-" + std::to_string(::getpid());
  std::filesystem::remove_all(tmp);
  data::write_model(model, tmp);
  std::error_code failed;
  std::filesystem::rename(tmp, dir, failed);
  if (failed) {
    std::filesystem::remove_all(tmp);
    if (!std::filesystem::exists(dir / "model.json"))
      throw Error("cannot store the model in " + dir.string() + ": " + failed.message());
  }
  return model;
}

std::map<int, double> label_conductivities(const Config& config, double myocardium_S_per_m) {
  using namespace data;
  auto sigma = [&](const char* name) {
    return config.get_double(std::string("conductivity.") + name + "_S_per_m");
  };
  std::map<int, double> out;
  for (const auto& l : model_labels()) {
    const int label = l.label;
    if (is_myocardium(label))
      out[label] = myocardium_S_per_m;
    else if (is_blood(label))
      out[label] = sigma("blood");
    else if (label == kLeftLung || label == kRightLung)
      out[label] = sigma("lungs");
    else if (label == kSpine || label == kSternum)
      out[label] = sigma("bone");
    else if (label == kEpicardialFat)
      out[label] = sigma("fat");
    else
      out[label] = sigma(l.name.c_str());
  }
  return out;
}

} // namespace beatfield

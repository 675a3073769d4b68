#include "studies/paced_cells.hpp"

#include "core/error.hpp"
#include "ep/limit_cycle.hpp"
#include "studies/json_cache.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace beatfield {
namespace {

ep::PacingProtocol protocol(const Config& cfg) {
  ep::PacingProtocol p;
  p.cycle_length_ms = cfg.get_double("beat.cycle_length_ms");
  return p;
}

nlohmann::json pacing_key(const Config& cfg, const std::string& id) {
  return {{"model", id},
          {"cycle_length_ms", cfg.get_double("beat.cycle_length_ms")},
          {"dt_ms", cfg.get_double("ep.dt_ms")},
          {"max_beats", cfg.get_int("ep.prepace_max_beats")},
          {"tolerance", cfg.get_double("ep.prepace_tolerance")},
          {"version", 1}};
}

std::filesystem::path states_dir(const Config& cfg) {
  return std::filesystem::path(cfg.get_string("ep.cache_dir")) / "states";
}

} // namespace

PacedCell paced_cell(const Config& cfg, const std::string& id, bool* from_cache) {
  const auto model = ep::make_ionic_model(id);
  const int max_beats = static_cast<int>(cfg.get_int("ep.prepace_max_beats"));
  const double dt = cfg.get_double("ep.dt_ms");
  const nlohmann::json j = cached_json(
      states_dir(cfg), id, pacing_key(cfg, id),
      [&]() -> nlohmann::json {
        if (max_beats == 0) {
          const ep::CellTrace b = ep::pace_rush_larsen(*model, protocol(cfg), dt, {}, 10);
          return {{"state", model->initial_state()},
                  {"beats", 0},
                  {"converged", false},
                  {"apd90_ms", ep::action_potential_duration(b, 0, b.t_ms.back(), 0.9)}};
        }
        const ep::LimitCycle lc =
            ep::pace_to_limit_cycle(*model, protocol(cfg), cfg.get_double("ep.prepace_tolerance"),
                                    max_beats, "rush-larsen", dt);
        return {{"state", lc.state},
                {"beats", lc.beats},
                {"converged", lc.converged},
                {"apd90_ms", lc.apd90_ms}};
      },
      from_cache);
  return {j.at("state").get<std::vector<double>>(), j.at("beats"), j.at("converged"),
          j.at("apd90_ms")};
}

double apex_gks_factor(const Config& cfg, const std::string& id) {
  const double shortening = cfg.get_double("ep.apex_apd_shortening");
  if (shortening == 0) return 1;
  const auto model = ep::make_ionic_model(id);
  const auto names = model->scalable_parameters();
  const auto gks = std::find(names.begin(), names.end(), "gKs");
  if (gks == names.end())
    throw Error("ep.apex_apd_shortening: model " + id + " has no gKs to scale (set it to 0)");
  nlohmann::json key = pacing_key(cfg, id);
  key["apex_apd_shortening"] = shortening;
  const nlohmann::json j = cached_json(states_dir(cfg), id + "-apex-gks", key, [&] {
    const PacedCell base = paced_cell(cfg, id);
    const double dt = cfg.get_double("ep.dt_ms");
    ep::PacingProtocol p = protocol(cfg);
    p.beats = 10;
    auto apd90 = [&](double factor) {
      std::vector<double> f(names.size(), 1.0);
      f[gks - names.begin()] = factor;
      const ep::CellTrace t = ep::pace_rush_larsen(*model, p, dt, base.state, 10, f);
      const double start = p.duration_ms() - p.cycle_length_ms;
      return ep::action_potential_duration(t, start, p.duration_ms(), 0.9);
    };
    const double target = (1 - shortening) * apd90(1.0);
    double lo = 0, hi = std::log(1000.0); // log factor: APD90 falls as gKs grows
    if (!(apd90(std::exp(hi)) < target))
      throw Error("ep.apex_apd_shortening: " + std::to_string(shortening) +
                  " is more than gKs (x1000) can shorten the APD90 of " + id);
    for (int it = 0; it < 30 && hi - lo > 1e-3; ++it) {
      const double mid = 0.5 * (lo + hi);
      (apd90(std::exp(mid)) > target ? lo : hi) = mid;
    }
    return nlohmann::json{{"factor", std::exp(0.5 * (lo + hi))}};
  });
  return j.at("factor");
}

} // namespace beatfield

// Cell preparation for tissue runs (limit-cycle states, the apico-basal gKs gradient) and the
// whole-heart monodomain with the reference study's human cell models on the coarse model.
#include "core/error.hpp"
#include "data/model_labels.hpp"
#include "ep/ionic_model.hpp"
#include "ep/single_cell.hpp"
#include "studies/model_cache.hpp"
#include "studies/paced_cells.hpp"
#include "studies/study_schema.hpp"
#include "studies/whole_heart_ep.hpp"
#include "test_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>

namespace beatfield {
namespace {

// With a fresh cell cache: the cell tests check the caching itself.
Config settings(std::vector<std::string> extra) {
  extra.push_back("ep.cache_dir=" + test::temp_dir("paced").string());
  return Config::resolve(study_schema(), "", extra);
}

// The coarse model with the tests' shared model and cell caches (the whole-heart runs' paced
// cells are the CLI beats' too).
Config coarse_heart_settings(std::vector<std::string> extra) {
  for (const char* key : {"model.cache_dir=", "ep.cache_dir="})
    extra.push_back(key + std::string(BEATFIELD_TEST_CACHE));
  extra.push_back("model.preset=coarse");
  return Config::resolve(study_schema(), "", extra);
}

TEST(PacedCells, LimitCycleStateRepeatsAfterOneMoreBeatAndIsCached) {
  const Config cfg = settings({"ep.dt_ms=0.05", "beat.cycle_length_ms=850"});
  bool cached = true;
  const PacedCell c = paced_cell(cfg, "tt2006-epi", &cached);
  EXPECT_FALSE(cached);
  ASSERT_TRUE(c.converged) << c.beats << " beats";
  EXPECT_GT(c.beats, 2);
  // One more beat, paced independently of the limit-cycle search, returns to the same state.
  const auto model = ep::make_ionic_model("tt2006-epi");
  ep::PacingProtocol p;
  p.cycle_length_ms = 850;
  const ep::CellTrace beat = ep::pace_rush_larsen(*model, p, 0.05, c.state, 100);
  for (size_t k = 0; k < c.state.size(); ++k)
    EXPECT_NEAR(beat.final_state[k], c.state[k], 2e-4 * std::max(std::abs(c.state[k]), 1e-6))
        << model->state_names()[k];
  // The paced state differs from the published one (the point of pacing): slow Na_i drift.
  const std::vector<double> published = model->initial_state();
  double change = 0;
  for (size_t k = 0; k < c.state.size(); ++k)
    change = std::max(change, std::abs(c.state[k] - published[k]) / std::abs(published[k]));
  EXPECT_GT(change, 1e-3);
  const PacedCell again = paced_cell(cfg, "tt2006-epi", &cached);
  EXPECT_TRUE(cached);
  EXPECT_EQ(again.state, c.state);
}

TEST(PacedCells, ApexGksFactorShortensApd90ByTheSetFraction) {
  const Config cfg = settings({"ep.dt_ms=0.05", "ep.apex_apd_shortening=0.17"});
  const double f = apex_gks_factor(cfg, "tt2006-epi");
  EXPECT_GT(f, 1.5);
  // Independent check: 30 beats at the factor from the limit cycle (the search paced 10).
  const auto model = ep::make_ionic_model("tt2006-epi");
  const auto names = model->scalable_parameters();
  std::vector<double> factors(names.size(), 1.0);
  factors[std::find(names.begin(), names.end(), "gKs") - names.begin()] = f;
  ep::PacingProtocol p;
  p.cycle_length_ms = 850, p.beats = 30;
  const std::vector<double> y0 = paced_cell(cfg, "tt2006-epi").state;
  const ep::CellTrace apex = ep::pace_rush_larsen(*model, p, 0.05, y0, 10, factors);
  const ep::CellTrace base = ep::pace_rush_larsen(*model, p, 0.05, y0, 10);
  const double t0 = p.duration_ms() - p.cycle_length_ms;
  const double ratio = ep::action_potential_duration(apex, t0, p.duration_ms(), 0.9) /
                       ep::action_potential_duration(base, t0, p.duration_ms(), 0.9);
  // 1% of APD (about 3 ms): the slow drift between beat 10 and 30 plus the bisection width.
  EXPECT_NEAR(ratio, 0.83, 0.01);
  EXPECT_THROW(apex_gks_factor(cfg, "ms"), Error);
}

TEST(WholeHeartEp, HeightFractionSpreadsTheVentriclesFromApexToTop) {
  const Config cfg = coarse_heart_settings({});
  const data::HeartModel model = cached_model(cfg, true);
  const std::vector<double> h = ventricular_height_fraction(model);
  const auto& chamber = model.ep.point_data.at("chamber");
  const auto& laplace = model.ep.point_data.at("apicobasal");
  auto ventricle = [&](int i) { return data::is_ventricular(static_cast<int>(chamber(0, i))); };
  double top = 0;
  for (int i = 0; i < model.ep.num_points(); ++i)
    if (ventricle(i)) top = std::max(top, model.height_above_apex_mm(model.ep.points.col(i)));
  double lowest = 1, highest = 0;
  int ventricular = 0, lower_half = 0, laplace_lower_half = 0;
  for (int i = 0; i < model.ep.num_points(); ++i) {
    if (!ventricle(i)) continue;
    ++ventricular;
    lowest = std::min(lowest, h[i]), highest = std::max(highest, h[i]);
    lower_half += h[i] < 0.5, laplace_lower_half += laplace(0, i) < 0.5;
    // Linear in the height along the long axis (nodes just below the apex point count as 0).
    ASSERT_NEAR(h[i] * top, std::max(0.0, model.height_above_apex_mm(model.ep.points.col(i))),
                1e-9 * top)
        << "node " << i;
  }
  EXPECT_LT(lowest, 0.02);
  EXPECT_DOUBLE_EQ(highest, 1.0);
  // The ventricles' lower half holds a good share of their nodes (a truncated ellipsoidal shell
  // widens upwards); the fibres' Laplace coordinate puts only a few percent there.
  EXPECT_GT(lower_half, 0.25 * ventricular);
  EXPECT_LT(lower_half, 0.6 * ventricular);
  EXPECT_LT(laplace_lower_half, 0.1 * ventricular);
}

TEST(WholeHeartEp, OrdVentriclesAndCourtemancheAtriaActivateTheCoarseHeart) {
  const Config cfg =
      coarse_heart_settings({"ep.model=ord-epi", "ep.atrial_model=courtemanche", "ep.dt_ms=0.05"});
  const data::HeartModel model = cached_model(cfg, true);
  WholeHeartEp heart(model, cfg);
  ep::MonodomainSolver& solver = heart.solver();
  // Each region starts at rest on its own model's limit cycle.
  const double ord_rest = paced_cell(cfg, "ord-epi").state[0],
               crn_rest = paced_cell(cfg, "courtemanche").state[0];
  EXPECT_LT(ord_rest, -85);
  EXPECT_GT(crn_rest, -84);
  const auto& chamber = model.ep.point_data.at("chamber");
  auto atrial = [&](int i) {
    const int c = static_cast<int>(chamber(0, i));
    return c == data::kLaMyocardium || c == data::kRaMyocardium;
  };
  for (int i = 0; i < model.ep.num_points(); ++i)
    ASSERT_NEAR(solver.potential_mV()[i], atrial(i) ? crn_rest : ord_rest, 0.5) << "node " << i;
  ASSERT_EQ(heart.apex_gks_factors().size(), 2u); // ord-endo and ord-epi
  // The calibrated atrial tissue differs from the ventricular one (another cell model).
  EXPECT_NE(heart.atrial_calibration().sigma_along_S_per_m,
            heart.calibration().sigma_along_S_per_m);
  solver.advance_to(240);
  double last_atrial = 0, first_ventricular = 1e9;
  int silent = 0;
  for (int i = 0; i < model.ep.num_points(); ++i) {
    const double a = solver.activation_ms()[i];
    if (std::isnan(a)) {
      ++silent;
      continue;
    }
    if (atrial(i))
      last_atrial = std::max(last_atrial, a);
    else
      first_ventricular = std::min(first_ventricular, a);
  }
  EXPECT_EQ(silent, 0) << "of " << model.ep.num_points() << " nodes never activated";
  EXPECT_LT(last_atrial, 130);              // atria within ~120 ms of the sinus node
  EXPECT_GE(first_ventricular, 120 - 1e-9); // ventricles only after the AV delay
}

TEST(WholeHeartEp, FastEndocardialLayerSpreadsTheRootSitesFasterThanTheTissueConducts) {
  const double av = 120, until = av + 45;
  const Config cfg = coarse_heart_settings(
      {"ep.model=ord-epi", "ep.dt_ms=0.05", "beat.av_delay_ms=120",
       "ep.fast_endocardial_cv_mm_per_s=2000", "ep.fast_endocardial_height=0.9"});
  const data::HeartModel model = cached_model(cfg, true);
  WholeHeartEp heart(model, cfg);
  EXPECT_GT(heart.fast_endocardial_cells(), 1000);
  const auto& sites = heart.stimulus_sites();
  ASSERT_EQ(sites.size(), 5u); // sinus node and four ventricular root sites
  heart.solver().advance_to(until);
  // Endocardial nodes of the LV wall and the RV free wall (transmural 0) inside the layer and
  // clear of the stimulated spheres: the front cannot have reached a node sooner than its
  // straight distance from the nearest sphere at the front's speed, so that distance over the
  // delay (the smallest over the root sites) bounds the speed from below.
  const std::vector<double> h = ventricular_height_fraction(model);
  const auto& t = model.ep.point_data.at("transmural");
  const auto& chamber = model.ep.point_data.at("chamber");
  std::vector<double> speed;
  int endocardial = 0;
  for (int i = 0; i < model.ep.num_points(); ++i) {
    if (!data::is_ventricular(static_cast<int>(chamber(0, i))) || t(0, i) > 1e-9 || h[i] > 0.85)
      continue;
    double clear = 1e300, v = 1e300;
    const double a = heart.solver().activation_ms()[i];
    for (size_t k = 1; k < sites.size(); ++k) {
      const double d = (model.ep.points.col(i) - sites[k].centre_mm).norm() - sites[k].radius_mm;
      clear = std::min(clear, d);
      if (a > sites[k].start_ms) v = std::min(v, d / (a - sites[k].start_ms) * 1000);
    }
    if (clear < 10) continue;
    ++endocardial;
    if (!std::isnan(a)) speed.push_back(v);
  }
  ASSERT_GT(endocardial, 1000);
  // Without the layer the front along the fibres runs at ep.cv_along_mm_per_s (800 mm/s): the
  // apex then activates about 75 ms after the first root site.
  EXPECT_GT(speed.size(), 0.95 * endocardial)
      << "endocardial nodes activated by " << until << " ms";
  std::nth_element(speed.begin(), speed.begin() + speed.size() / 2, speed.end());
  EXPECT_GT(speed[speed.size() / 2], 1200) << "mm/s, median lower bound of the front's speed";
}

} // namespace
} // namespace beatfield

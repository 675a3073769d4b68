#include "studies/whole_heart_ep.hpp"

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "data/model_labels.hpp"
#include "ep/tissue_conductivity.hpp"
#include "studies/cv_cache.hpp"
#include "studies/ep_settings.hpp"
#include "studies/paced_cells.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

namespace beatfield {
namespace {

// Ventricular endocardial node of `chamber` at mid height (30-70% of the chamber's extent along
// the long axis from the apex) that lies farthest along `direction`: the root sites of the
// Purkinje-like activation.
int endocardial_site(const data::HeartModel& model, int chamber, const Eigen::Vector3d& direction) {
  const TetMesh& ep = model.ep;
  const auto& t = ep.point_data.at("transmural");
  const auto& ch = ep.point_data.at("chamber");
  auto height = [&](int i) { return model.height_above_apex_mm(ep.points.col(i)); };
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < ep.num_points(); ++i)
    if (static_cast<int>(ch(0, i)) == chamber)
      lo = std::min(lo, height(i)), hi = std::max(hi, height(i));
  const double a = lo + 0.3 * (hi - lo), b = lo + 0.7 * (hi - lo);
  int best = -1;
  double best_dot = -1e300;
  for (int i = 0; i < ep.num_points(); ++i) {
    if (static_cast<int>(ch(0, i)) != chamber || t(0, i) > 0.05 || height(i) < a || height(i) > b)
      continue;
    const double d = ep.points.col(i).dot(direction);
    if (d > best_dot) best_dot = d, best = i;
  }
  if (best < 0)
    throw Error("beat: no mid-ventricular endocardium in chamber " + std::to_string(chamber));
  return best;
}

Eigen::Vector3d centroid_of_chamber(const TetMesh& ep, int chamber) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i = 0; i < ep.num_points(); ++i)
    if (static_cast<int>(ep.point_data.at("chamber")(0, i)) == chamber) c += ep.points.col(i), ++n;
  return c / std::max(n, 1);
}

// Member of a cell-type family: ("tt2006-epi", "endo") -> "tt2006-endo"; an id without an
// -endo/-m/-epi suffix stands for itself.
std::string family_member(const std::string& id, const std::string& type) {
  for (const std::string suffix : {"-endo", "-epi", "-m"})
    if (id.size() > suffix.size() &&
        id.compare(id.size() - suffix.size(), suffix.size(), suffix) == 0)
      return id.substr(0, id.size() - suffix.size()) + "-" + type;
  return id;
}

// EP cells of the ventricles with a face on the LV or RV endocardium (three vertices shared with
// the conductor's ventricular blood) whose vertices lie below `max_height` (fraction of the
// ventricles' height above the apex): the fast endocardial layer.
std::vector<char> fast_endocardial_cells(const data::HeartModel& model,
                                         const std::vector<double>& height, double max_height) {
  const TetMesh& c = model.conductor;
  std::vector<char> on_blood(c.num_points(), 0);
  for (int k = 0; k < c.num_cells(); ++k)
    if (c.labels[k] == data::kLvBlood || c.labels[k] == data::kRvBlood)
      for (int a = 0; a < 4; ++a) on_blood[c.cells(a, k)] = 1;
  const TetMesh& ep = model.ep;
  std::vector<char> fast(ep.num_cells(), 0);
  for (int k = 0; k < ep.num_cells(); ++k) {
    if (!data::is_ventricular(ep.labels[k])) continue;
    int endo = 0;
    bool low = true;
    for (int a = 0; a < 4; ++a) {
      const int i = ep.cells(a, k);
      endo += on_blood[model.ep_to_conductor[i]];
      low = low && height[i] <= max_height;
    }
    fast[k] = endo >= 3 && low;
  }
  return fast;
}

// The tissue's conductivity with the fast endocardial layer's cells isotropic at
// sigma_along (cv_fast / cv_along)^2 (conduction velocity goes with the square root of the
// conductivity); counts the layer's cells into `count`.
CellTensor with_fast_endocardium(const CellTensor& tissue, const data::HeartModel& model,
                                 const std::vector<double>& height, const Config& cfg,
                                 double fast_cv, const ep::CvCalibration& cv, int& count) {
  const double ratio = fast_cv / cfg.get_double("ep.cv_along_mm_per_s");
  const Eigen::Matrix3d fast = cv.sigma_along_S_per_m * ratio * ratio * Eigen::Matrix3d::Identity();
  auto layer = std::make_shared<const std::vector<char>>(
      fast_endocardial_cells(model, height, cfg.get_double("ep.fast_endocardial_height")));
  count = static_cast<int>(std::count(layer->begin(), layer->end(), 1));
  if (count == 0) throw Error("beat: the fast endocardial layer holds no cell");
  return [tissue, layer, fast](int c) { return (*layer)[c] ? fast : tissue(c); };
}

bool is_atrial(int chamber) {
  return chamber == data::kLaMyocardium || chamber == data::kRaMyocardium;
}

} // namespace

std::vector<double> ventricular_height_fraction(const data::HeartModel& model) {
  const TetMesh& ep = model.ep;
  const auto& ch = ep.point_data.at("chamber");
  double top = 0;
  for (int i = 0; i < ep.num_points(); ++i)
    if (data::is_ventricular(static_cast<int>(ch(0, i))))
      top = std::max(top, model.height_above_apex_mm(ep.points.col(i)));
  if (top <= 0) throw Error("beat: the model's ventricles have no height above the apex");
  std::vector<double> h(ep.num_points());
  for (int i = 0; i < ep.num_points(); ++i)
    h[i] = std::clamp(model.height_above_apex_mm(ep.points.col(i)) / top, 0.0, 1.0);
  return h;
}

WholeHeartEp::WholeHeartEp(const data::HeartModel& model, const Config& cfg,
                           bool external_troponin) {
  const TetMesh& ep = model.ep;
  dx_ = beatfield::mean_edge_mm(ep);
  const auto start = std::chrono::steady_clock::now();
  const std::string ventricular = cfg.get_string("ep.model"),
                    atrial_setting = cfg.get_string("ep.atrial_model");
  const std::string epi_id = family_member(ventricular, "epi"),
                    atrial_id = atrial_setting == "ventricular" ? epi_id : atrial_setting;
  cv_ = calibrated_conductivities(cfg, epi_id, dx_, &cached_);
  atrial_cv_ = atrial_id == epi_id ? cv_ : calibrated_conductivities(cfg, atrial_id, dx_);

  // One region per cell model: endo cells in the ventricular endo layer, epi in the rest of the
  // ventricles, the atrial model in the atria; each starts from its paced limit cycle.
  const auto& chamber = ep.point_data.at("chamber");
  const auto& endo_layer = ep.point_data.at("endo_layer");
  const std::vector<double> height = ventricular_height_fraction(model);
  std::map<std::string, ep::IonicRegion> by_model;
  std::set<std::string> in_ventricles; // models with ventricular nodes (gKs gradient)
  for (int i = 0; i < ep.num_points(); ++i) {
    const bool atrial = is_atrial(static_cast<int>(chamber(0, i)));
    const std::string id = atrial                   ? atrial_id
                           : endo_layer(0, i) > 0.5 ? family_member(ventricular, "endo")
                                                    : epi_id;
    by_model[id].nodes.push_back(i);
    if (!atrial) in_ventricles.insert(id);
  }
  std::vector<ep::IonicRegion> regions;
  const double shortening = cfg.get_double("ep.apex_apd_shortening");
  for (auto& [id, region] : by_model) {
    models_.push_back(ep::make_ionic_model(id));
    region.model = models_.back().get();
    region.external_troponin = external_troponin && in_ventricles.count(id);
    if (region.external_troponin && region.model->troponin_total_mM() <= 0)
      throw Error("strong troponin coupling (mech.troponin_coupling): cell model " + id +
                  " has no separate troponin buffer; use ep.model = ord-*");
    const PacedCell paced = paced_cell(cfg, id);
    region.initial_state = paced.state;
    prepace_beats_ = std::max(prepace_beats_, paced.beats);
    if (!paced.converged && paced.beats > 0) unconverged_.push_back(id);
    // The gKs factor goes linearly from 1 at the top of the ventricles (the atria lie there too)
    // to its apex value.
    if (shortening > 0 && in_ventricles.count(id)) {
      const double apex = apex_gks_factor(cfg, id);
      auto& f = region.scalings["gKs"];
      for (int i : region.nodes) f.push_back(1 + (apex - 1) * (1 - height[i]));
      apex_gks_.emplace_back(id, apex);
    }
    regions.push_back(std::move(region));
  }
  preparation_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto orthotropic = [](const ep::CvCalibration& c) {
    return ep::OrthotropicConductivity{c.sigma_along_S_per_m, c.sigma_across_S_per_m,
                                       c.sigma_across_S_per_m};
  };
  const double fast_cv = cfg.get_double("ep.fast_endocardial_cv_mm_per_s");
  const CellTensor sigma_tissue =
      ep::fibre_conductivity(ep,
                             {{data::kLaMyocardium, orthotropic(atrial_cv_)},
                              {data::kRaMyocardium, orthotropic(atrial_cv_)}},
                             orthotropic(cv_));
  const CellTensor sigma_m = fast_cv > 0 ? with_fast_endocardium(sigma_tissue, model, height, cfg,
                                                                 fast_cv, cv_, fast_cells_)
                                         : sigma_tissue;
  ep::MonodomainSettings settings = monodomain_settings(cfg);
  settings.activation_threshold_mV = cfg.get_double("ep.activation_threshold_mV");
  solver_ = std::make_unique<ep::MonodomainSolver>(ep, sigma_m, regions, settings);
  ep::MonodomainSolver& solver = *solver_;

  const double av = cfg.get_double("beat.av_delay_ms");
  const double radius = std::max(4.0, 1.5 * dx_),
               strength = cfg.get_double("beat.stimulus_uA_per_cm3");
  auto sphere = [&](const Eigen::Vector3d& c, double t0) {
    ep::Stimulus s;
    s.region = ep::Stimulus::Region::Sphere;
    s.centre_mm = c, s.radius_mm = radius, s.start_ms = t0, s.duration_ms = 2,
    s.strength_uA_per_cm3 = strength;
    s.cycle_length_ms = cfg.get_double("beat.cycle_length_ms");
    s.count = static_cast<int>(cfg.get_int("beat.beats"));
    if (s.select(ep).empty()) throw Error("beat: a stimulus site holds no EP node");
    solver.add_stimulus(s);
    sites_.push_back({c, radius, t0});
  };
  int sinus = -1;
  for (int i = 0; i < ep.num_points(); ++i)
    if (static_cast<int>(ep.point_data.at("chamber")(0, i)) == data::kRaMyocardium &&
        (sinus < 0 || ep.points(2, i) > ep.points(2, sinus)))
      sinus = i;
  if (sinus >= 0) sphere(ep.points.col(sinus), 0);
  const Eigen::Vector3d axis = model.long_axis;
  Eigen::Vector3d septal =
      centroid_of_chamber(ep, data::kRvMyocardium) - centroid_of_chamber(ep, data::kLvMyocardium);
  septal = (septal - septal.dot(axis) * axis).normalized();
  const Eigen::Vector3d anterior = axis.cross(septal);
  sphere(ep.points.col(endocardial_site(model, data::kLvMyocardium, septal)), av);
  sphere(ep.points.col(endocardial_site(model, data::kLvMyocardium, anterior)), av + 5);
  sphere(ep.points.col(endocardial_site(model, data::kLvMyocardium, -anterior)), av + 5);
  sphere(ep.points.col(endocardial_site(model, data::kRvMyocardium, septal)), av + 10);
}

} // namespace beatfield

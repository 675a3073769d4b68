#pragma once
#include "core/config.hpp"
#include "data/heart_model.hpp"
#include "ep/cv_calibration.hpp"
#include "ep/monodomain.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace beatfield {

// Whole-heart monodomain on a model's EP mesh from the [ep] and [beat] settings: the ventricular
// family's endo cells in the endo layer and epi cells in the rest of the ventricles with an
// apico-basal gKs gradient (ep.apex_apd_shortening), the atrial model in the atria, every cell
// starting from its paced limit cycle; conductivities calibrated per model for the mesh's mean
// edge and the time step (cached); and the activation protocol: sinus node at the superior right
// atrium (the caval junction) at t = 0; after the AV delay, timed endocardial root sites after
// Durrer et al. 1970 (LV septum, LV anterior and posterior paraseptal walls +5 ms, RV free wall +10
// ms), repeated every beat.cycle_length_ms for beat.beats beats, spread over the endocardium by
// a fast endocardial layer when ep.fast_endocardial_cv_mm_per_s is set. With external_troponin the
// ventricular cells leave their troponin buffer to a tension model (strong coupling).
class WholeHeartEp {
public:
  WholeHeartEp(const data::HeartModel& model, const Config& config, bool external_troponin = false);
  ep::MonodomainSolver& solver() { return *solver_; }
  const ep::CvCalibration& calibration() const { return cv_; } // ventricles
  const ep::CvCalibration& atrial_calibration() const { return atrial_cv_; }
  bool calibration_cached() const { return cached_; }
  // Seconds spent calibrating and pacing cells (near zero when cached).
  double preparation_seconds() const { return preparation_s_; }
  double mean_edge_mm() const { return dx_; }
  int prepace_beats() const { return prepace_beats_; } // most beats any cell model needed
  // Cell models that did not reach their limit cycle within ep.prepace_max_beats.
  const std::vector<std::string>& unconverged_models() const { return unconverged_; }
  struct StimulusSite {
    Eigen::Vector3d centre_mm;
    double radius_mm, start_ms; // first stimulus
  };
  // The sinus node, then the ventricular root sites.
  const std::vector<StimulusSite>& stimulus_sites() const { return sites_; }
  // Cells of the fast endocardial layer (ep.fast_endocardial_cv_mm_per_s; 0 without).
  int fast_endocardial_cells() const { return fast_cells_; }
  // gKs factor at the apex per ventricular cell model.
  const std::vector<std::pair<std::string, double>>& apex_gks_factors() const { return apex_gks_; }

private:
  std::vector<std::unique_ptr<ep::IonicModel>> models_;
  std::unique_ptr<ep::MonodomainSolver> solver_;
  ep::CvCalibration cv_, atrial_cv_;
  std::vector<std::pair<std::string, double>> apex_gks_;
  std::vector<std::string> unconverged_;
  std::vector<StimulusSite> sites_;
  bool cached_ = false;
  int prepace_beats_ = 0, fast_cells_ = 0;
  double preparation_s_ = 0, dx_ = 0;
};

// Per EP node: height above the apex along the long axis over the ventricles' extent, clamped to
// [0, 1] (0 apex, 1 the highest ventricular node; the atria above it 1). The apico-basal Laplace
// coordinate of the fibres is far from linear (on the coarse heart 85% of the ventricular nodes
// lie above 0.7), so the APD gradient along the heart's length uses this.
std::vector<double> ventricular_height_fraction(const data::HeartModel& model);

} // namespace beatfield

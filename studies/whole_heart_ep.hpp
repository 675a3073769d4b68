#pragma once
#include "core/config.hpp"
#include "data/heart_model.hpp"
#include "ep/cv_calibration.hpp"
#include "ep/monodomain.hpp"

#include <memory>

namespace beatfield {

// Whole-heart monodomain on a model's EP mesh from the [ep] and [beat] settings: ten Tusscher
// endo cells in the ventricular endo layer and epi cells elsewhere (the atria too, until an
// atrial model exists), conductivities calibrated for the mesh's mean edge and the time step
// (cached), and the activation protocol: sinus node at the superior right atrium (the caval
// junction) at t = 0; after the AV delay, timed endocardial root sites after Durrer et al. 1970
// (LV septum, LV anterior and posterior paraseptal walls +5 ms, RV free wall +10 ms), repeated
// every beat.cycle_length_ms for beat.beats beats.
class WholeHeartEp {
public:
  WholeHeartEp(const data::HeartModel& model, const Config& config);
  ep::MonodomainSolver& solver() { return *solver_; }
  const ep::CvCalibration& calibration() const { return cv_; }
  bool calibration_cached() const { return cached_; }
  double calibration_seconds() const { return calibration_s_; }
  double mean_edge_mm() const { return dx_; }

private:
  std::unique_ptr<ep::IonicModel> endo_, epi_;
  std::unique_ptr<ep::MonodomainSolver> solver_;
  ep::CvCalibration cv_;
  bool cached_ = false;
  double calibration_s_ = 0, dx_ = 0;
};

} // namespace beatfield

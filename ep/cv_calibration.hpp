#pragma once
#include "ep/monodomain.hpp"

#include <string>

namespace beatfield::ep {

// Conduction velocity (mm/ms) of a plane wave along a 20 mm strand of P1 tets with spacing dx and
// monodomain conductivity sigma (S/m) along it: stimulus at x < 1 mm, CV between x = 5 and 15 mm.
// NaN when the wave does not reach x = 15 mm within 200 ms.
double strand_conduction_velocity(const IonicModel& model, double sigma_S_per_m, double dx_mm,
                                  const MonodomainSettings& settings);

struct CvCalibration {
  double sigma_along_S_per_m = 0, sigma_across_S_per_m = 0;
  double cv_along_mm_per_ms = 0, cv_across_mm_per_ms = 0;
  int iterations = 0;
};

// Conductivities for which the measured CV along and across fibres is within `tolerance`
// (relative) of the targets, for this model, mesh spacing and time step. Secant steps in log-log
// (CV ~ sigma^p, p measured; 1/2 at first); below the propagation threshold sigma doubles. Throws
// Error when it does not converge in 16 iterations or the tissue does not conduct.
CvCalibration calibrate_conduction_velocity(const IonicModel& model, double dx_mm,
                                            const MonodomainSettings& settings,
                                            double target_along_mm_per_ms,
                                            double target_across_mm_per_ms,
                                            double tolerance = 0.02);

} // namespace beatfield::ep

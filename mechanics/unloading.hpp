#pragma once
#include "mechanics/solid_solver.hpp"

#include <string>
#include <vector>

namespace beatfield {

struct UnloadingReport {
  bool converged = false;
  int iterations = 0;
  double max_error_mm = 0;           // |x(X) - x_image| at the last iteration, over all nodes
  std::vector<double> error_history; // per iteration
  std::string failure;
};

// Unloaded reference configuration by the backward-displacement fixed point of Sellier 2011
// (Appl Math Comput 218:4920): with the imaged (loaded) positions x_img as the first guess,
// repeat X <- X + omega (x_img - x(X)) with Aitken's dynamic relaxation factor omega, where x(X)
// is the equilibrium of the solid built on X under the pressures (kPa, one per pressure surface,
// applied in load_steps increments), until the loaded geometry reproduces the image within
// tolerance_mm. On return problem.mesh.points holds
// the reference positions (the last iterate when not converged).
UnloadingReport unload_reference(SolidProblem& problem, const std::vector<double>& pressures_kPa,
                                 int load_steps, double tolerance_mm, int max_iterations,
                                 const NewtonOptions& newton = {});

} // namespace beatfield

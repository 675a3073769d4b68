#include "mechanics/unloading.hpp"

#include "core/error.hpp"

#include <algorithm>

namespace beatfield {

UnloadingReport unload_reference(SolidProblem& problem, const std::vector<double>& pressures,
                                 int load_steps, double tolerance, int max_iterations,
                                 const NewtonOptions& newton) {
  if (pressures.size() != problem.pressure_surfaces.size())
    throw Error("unloading: " + std::to_string(pressures.size()) + " pressures for " +
                std::to_string(problem.pressure_surfaces.size()) + " pressure surfaces");
  const Eigen::Matrix3Xd image = problem.mesh.points;
  UnloadingReport rep;
  Eigen::Matrix3Xd previous; // last mismatch, for the relaxation
  double omega = 1;
  for (rep.iterations = 1; rep.iterations <= max_iterations; ++rep.iterations) {
    SolidSolver solver(problem, newton);
    const LoadPathReport load = solver.solve_load_path(
        [&](double s) {
          for (size_t k = 0; k < pressures.size(); ++k)
            solver.set_pressure(static_cast<int>(k), s * pressures[k]);
        },
        load_steps);
    if (!load.completed) {
      rep.failure = "loading the reference of iteration " + std::to_string(rep.iterations) +
                    " failed: " + load.failure;
      return rep;
    }
    const Eigen::Matrix3Xd mismatch = image - solver.current_points();
    rep.max_error_mm = mismatch.colwise().norm().maxCoeff();
    rep.error_history.push_back(rep.max_error_mm);
    if (rep.max_error_mm < tolerance) {
      rep.converged = true;
      return rep;
    }
    // Aitken's dynamic relaxation (Irons and Tuck 1969) of the fixed point: the factor that
    // would have cancelled the last two mismatches along their difference.
    if (previous.size()) {
      const Eigen::Matrix3Xd d = mismatch - previous;
      const double dd = d.squaredNorm();
      if (dd > 0) omega = std::clamp(-omega * (previous.cwiseProduct(d)).sum() / dd, 0.2, 3.0);
    }
    previous = mismatch;
    problem.mesh.points += omega * mismatch;
  }
  rep.iterations = max_iterations;
  rep.failure = "no convergence in " + std::to_string(max_iterations) + " iterations (error " +
                std::to_string(rep.max_error_mm) + " mm)";
  return rep;
}

} // namespace beatfield

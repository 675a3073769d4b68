#include "studies/heart_inflation.hpp"

#include "core/error.hpp"
#include "data/model_labels.hpp"
#include "mechanics/closed_loop_circulation.hpp"
#include "studies/heart_mechanics.hpp"

#include <algorithm>
#include <cstdio>

namespace beatfield {
namespace {

constexpr double kUnloadingNewtonTolerance_mN = 1.0;

void set_diastatic_load(SolidSolver& solid, double s) {
  for (int k = 0; k < 4; ++k)
    solid.set_pressure(k, s * kDiastaticPressures_mmHg[k] * mechanics::kKpaPerMmHg);
}

} // namespace

InflationReport inflate_to_diastasis(SolidSolver& solid, const InflationSettings& settings) {
  InflationReport rep;
  const LoadPathReport r = solid.solve_load_path([&](double s) { set_diastatic_load(solid, s); },
                                                 settings.load_steps, 1);
  rep.static_fraction = r.reached, rep.newton_iterations = r.newton_iterations;
  settings.say("inflated statically to " + std::to_string(r.reached) +
               " of the diastatic pressures: " + std::to_string(r.newton_iterations) +
               " Newton iterations");
  solid.start_dynamics(settings.newmark);
  if (r.completed) return rep;
  settings.say("static inflation stopped (" + r.failure + "); the rest ramped dynamically");
  const double dt = settings.dt_ms, ramp_ms = 20, hold_ms = 10;
  for (double t = 0; t < ramp_ms + hold_ms - 1e-9;) {
    bool done = false;
    for (double sub = dt; !done && sub >= dt / 8; sub *= 0.5) {
      set_diastatic_load(solid, r.reached + (1 - r.reached) * std::min(1.0, (t + sub) / ramp_ms));
      const NewtonReport n = solid.advance(sub);
      rep.newton_iterations += n.iterations;
      if (n.converged) done = true, t += sub;
    }
    if (!done)
      throw Error("mechanics: the passive inflation to the diastatic pressures failed at " +
                  std::to_string(r.reached + (1 - r.reached) * std::min(1.0, t / ramp_ms)) +
                  " of them (static: " + r.failure + "; then dynamically at " + std::to_string(t) +
                  " ms)");
  }
  return rep;
}

std::vector<char> ventricular_nodes(const TetMesh& solid) {
  std::vector<char> in(solid.num_points(), 1);
  for (int c = 0; c < solid.num_cells(); ++c) {
    const int l = solid.labels[c];
    if (data::is_ventricular(l) || l == data::kValvePlane || l == data::kEpicardialFat) continue;
    for (int a = 0; a < solid.nodes_per_cell(); ++a) in[solid.cells(a, c)] = 0;
  }
  return in;
}

HeartUnloading unload_heart(SolidProblem& problem, const InflationSettings& settings,
                            double tolerance_mm, int max_iterations, bool ventricles_only) {
  HeartUnloading out;
  const Eigen::Matrix3Xd image = problem.mesh.points;
  const std::vector<char> movable =
      ventricles_only ? ventricular_nodes(problem.mesh) : std::vector<char>(image.cols(), 1);
  int iteration = 0;
  // The loads converge to a residual that moves no node by more than micrometres (the stiffness
  // of a coarse P2 node is tens of mN/mm) but that the thin atria reach where the beat's tolerance
  // makes Newton cycle; the beat's start is then solved to its own tolerance.
  InflationSettings loose = settings;
  loose.newton.absolute_tolerance =
      std::max(settings.newton.absolute_tolerance, kUnloadingNewtonTolerance_mN);
  auto load = [&](const SolidProblem& reference, Eigen::Matrix3Xd& loaded, std::string& failure) {
    auto solid = std::make_unique<SolidSolver>(reference, loose.newton);
    try {
      out.newton_iterations += inflate_to_diastasis(*solid, loose).newton_iterations;
    } catch (const Error& e) {
      failure = e.what();
      return false;
    }
    loaded = solid->current_points();
    Eigen::VectorXd off = (loaded - image).colwise().norm().transpose();
    int moved = 0;
    for (Eigen::Index i = 0; i < off.size(); ++i) moved += movable[i], off(i) *= movable[i];
    Eigen::Index worst = 0;
    off.maxCoeff(&worst);
    int worst_label = -1;
    for (int c = 0; c < reference.mesh.num_cells() && worst_label < 0; ++c)
      for (int a = 0; a < reference.mesh.nodes_per_cell(); ++a)
        if (reference.mesh.cells(a, c) == worst) worst_label = reference.mesh.labels[c];
    char line[200];
    std::snprintf(line, sizeof line,
                  "unloading iteration %d: the loaded reference lies within %.3f mm of the imaged "
                  "heart (node %d, label %d), %.3f mm on average over the %d nodes moved",
                  ++iteration, off(worst), static_cast<int>(worst), worst_label,
                  off.sum() / std::max(1, moved), moved);
    settings.say(line);
    out.solver = std::move(solid);
    return true;
  };
  // The valve plane and fat (tens of times softer than the myocardium) keep straight edges: their
  // mid-edge nodes' mismatch folded a sixth of the coarse fat at a corner of the reference.
  std::vector<char> straight(problem.mesh.num_cells(), 0);
  for (int c = 0; c < problem.mesh.num_cells(); ++c)
    straight[c] = problem.mesh.labels[c] == data::kValvePlane ||
                  problem.mesh.labels[c] == data::kEpicardialFat;
  out.report = unload_reference(problem, load, tolerance_mm, max_iterations, movable, straight);
  for (size_t k = 0; k < out.report.relaxation_history.size(); ++k)
    settings.say("unloading update " + std::to_string(k + 1) + ": factor " +
                 std::to_string(out.report.relaxation_history[k]) + ", restrained at " +
                 std::to_string(out.report.restrained_nodes[k]) + " nodes");
  if (!out.solver) throw Error("mechanics: unloading the heart failed: " + out.report.failure);
  problem.mesh.points = out.solver->problem().mesh.points; // a failed load's reference dropped
  // The beat's start on that reference, to the beat's Newton tolerance.
  auto beat_start = std::make_unique<SolidSolver>(problem, settings.newton);
  const SolidSolver::DynamicState loaded = out.solver->dynamic_state();
  beat_start->restore({loaded.state, {}, {}});
  set_diastatic_load(*beat_start, 1);
  const NewtonReport n = beat_start->solve_equilibrium();
  out.newton_iterations += n.iterations;
  if (!n.converged) {
    settings.say("unloading: the beat's start kept at the unloading's tolerance (" + n.failure +
                 ")");
    beat_start->restore({loaded.state, {}, {}});
  }
  beat_start->start_dynamics(settings.newmark);
  out.solver = std::move(beat_start);
  return out;
}

} // namespace beatfield

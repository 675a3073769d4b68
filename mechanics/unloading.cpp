#include "mechanics/unloading.hpp"

#include "core/error.hpp"
#include "core/mesh_measures.hpp"

#include <algorithm>
#include <array>

namespace beatfield {
namespace {

constexpr int kMaxHalvings = 20; // a node's update at 2^-20: held

} // namespace

UnloadingReport unload_reference(SolidProblem& problem, const LoadReference& load, double tolerance,
                                 int max_iterations, const std::vector<char>& movable,
                                 const std::vector<char>& straight_cells) {
  if (max_iterations < 1) throw Error("unloading: max_iterations must be at least 1");
  const Eigen::Matrix3Xd image = problem.mesh.points;
  if (!movable.empty() && movable.size() != static_cast<size_t>(image.cols()))
    throw Error("unloading: " + std::to_string(movable.size()) + " movable flags for " +
                std::to_string(image.cols()) + " nodes");
  const TetMesh& mesh = problem.mesh;
  if (!straight_cells.empty() &&
      (straight_cells.size() != static_cast<size_t>(mesh.num_cells()) || mesh.order() != 2))
    throw Error("unloading: " + std::to_string(straight_cells.size()) +
                " straight-cell flags for " + std::to_string(mesh.num_cells()) +
                " cells (of a P2 mesh)");
  // The straight cells' edges as (mid-edge node, vertex, vertex).
  std::vector<std::array<int, 3>> straight_edges;
  for (size_t c = 0; c < straight_cells.size(); ++c)
    if (straight_cells[c])
      for (int e = 0; e < 6; ++e)
        straight_edges.push_back({mesh.cells(4 + e, static_cast<int>(c)),
                                  mesh.cells(kTetEdges[e][0], static_cast<int>(c)),
                                  mesh.cells(kTetEdges[e][1], static_cast<int>(c))});
  Eigen::RowVectorXd moves = Eigen::RowVectorXd::Ones(image.cols());
  for (size_t i = 0; i < movable.size(); ++i) moves(i) = movable[i] ? 1 : 0;
  for (const auto& e : straight_edges) moves(e[0]) = 0; // follow their vertices, not measured
  UnloadingReport rep;
  Eigen::Matrix3Xd previous, loaded; // last mismatch, for the relaxation
  Eigen::RowVectorXd scale;          // per node: the fraction of the last update it took
  double omega = 1;
  for (rep.iterations = 1; rep.iterations <= max_iterations; ++rep.iterations) {
    std::string failure;
    if (!load(problem, loaded, failure)) {
      rep.failure = "loading the reference of iteration " + std::to_string(rep.iterations) +
                    " failed: " + failure;
      return rep;
    }
    const Eigen::Matrix3Xd mismatch = (image - loaded).array().rowwise() * moves.array();
    rep.max_error_mm = mismatch.colwise().norm().maxCoeff();
    rep.mean_error_mm = mismatch.colwise().norm().sum() / moves.sum();
    rep.error_history.push_back(rep.max_error_mm);
    // Nodes held back by the last update are measured apart: they lag behind by construction.
    const Eigen::RowVectorXd free =
        scale.size()
            ? Eigen::RowVectorXd((scale.array() == moves.array()).cast<double>() * moves.array())
            : moves;
    rep.max_free_error_mm = (mismatch.colwise().norm().array() * free.array()).maxCoeff();
    if (rep.max_free_error_mm < tolerance && rep.mean_error_mm < 0.1 * tolerance) {
      rep.converged = true;
      return rep;
    }
    if (rep.iterations == max_iterations) break; // keep the reference whose loaded state is known
    // Aitken's dynamic relaxation (Irons and Tuck 1969) of the fixed point: the factor that
    // would have cancelled the last two mismatches along their difference.
    // Over the nodes the last update moved by omega times their mismatch (not held back).
    if (previous.size()) {
      const Eigen::Matrix3Xd d =
          (mismatch - previous).array().rowwise() * (scale.array() == 1).cast<double>();
      const double dd = d.squaredNorm();
      if (dd > 0) omega = std::clamp(-omega * (previous.cwiseProduct(d)).sum() / dd, 0.2, 3.0);
    }
    previous = mismatch;
    // A full step can invert thin walls (a 2 mm atrial wall under a 4 mm correction): the update
    // is halved at the nodes of every cell it would invert, until none does, so that a region
    // that cannot follow does not hold back the rest.
    const Eigen::Matrix3Xd loaded_reference = problem.mesh.points;
    scale = moves;
    for (int halvings = 0;; ++halvings) {
      Eigen::Matrix3Xd update = omega * (mismatch.array().rowwise() * scale.array()).matrix();
      for (const auto& e : straight_edges)
        update.col(e[0]) = 0.5 * (update.col(e[1]) + update.col(e[2]));
      problem.mesh.points = loaded_reference + update;
      const std::vector<int> inverted = mesh_quality(problem.mesh).inverted_cells;
      if (inverted.empty()) break;
      if (halvings == kMaxHalvings) {
        problem.mesh.points = loaded_reference;
        rep.failure = "the update of iteration " + std::to_string(rep.iterations) +
                      " inverts cell " + std::to_string(inverted.front()) + " (label " +
                      std::to_string(problem.mesh.labels[inverted.front()]) + ") even where " +
                      "halved " + std::to_string(kMaxHalvings) + " times";
        return rep;
      }
      std::vector<char> halve(scale.size(), 0);
      for (int c : inverted)
        for (int a = 0; a < problem.mesh.nodes_per_cell(); ++a) halve[problem.mesh.cells(a, c)] = 1;
      for (Eigen::Index i = 0; i < scale.size(); ++i)
        if (halve[i]) scale(i) *= 0.5;
    }
    rep.restrained_nodes.push_back(static_cast<int>((scale.array() < moves.array()).count()));
    rep.relaxation_history.push_back(omega);
  }
  rep.failure = "no convergence in " + std::to_string(max_iterations) + " iterations (error " +
                std::to_string(rep.max_error_mm) + " mm)";
  return rep;
}

UnloadingReport unload_reference(SolidProblem& problem, const std::vector<double>& pressures,
                                 int load_steps, double tolerance, int max_iterations,
                                 const NewtonOptions& newton) {
  if (pressures.size() != problem.pressure_surfaces.size())
    throw Error("unloading: " + std::to_string(pressures.size()) + " pressures for " +
                std::to_string(problem.pressure_surfaces.size()) + " pressure surfaces");
  auto load = [&](const SolidProblem& reference, Eigen::Matrix3Xd& loaded, std::string& failure) {
    SolidSolver solver(reference, newton);
    const LoadPathReport r = solver.solve_load_path(
        [&](double s) {
          for (size_t k = 0; k < pressures.size(); ++k)
            solver.set_pressure(static_cast<int>(k), s * pressures[k]);
        },
        load_steps);
    loaded = solver.current_points();
    failure = r.failure;
    return r.completed;
  };
  return unload_reference(problem, load, tolerance, max_iterations);
}

} // namespace beatfield

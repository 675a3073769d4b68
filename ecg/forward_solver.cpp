#include "ecg/forward_solver.hpp"

#include "core/error.hpp"
#include "core/surface.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <map>

namespace beatfield::ecg {

ForwardSolver::ForwardSolver(const TetMesh& mesh, const CellTensor& sigma)
    : ForwardSolver(mesh, sigma, SparsityPattern(mesh.cells, mesh.num_points()),
                    extract_labelled_faces(mesh)) {}

OuterSurface outer_surface(const TetMesh& mesh, const LabelledFaces& faces) {
  std::map<int, double> area;
  for (int f = 0; f < faces.size(); ++f) {
    if (faces.neighbour_label[f] >= 0) continue;
    const Eigen::Vector3d a = mesh.points.col(faces.triangles(0, f)),
                          b = mesh.points.col(faces.triangles(1, f)),
                          c = mesh.points.col(faces.triangles(2, f));
    const double third = (b - a).cross(c - a).norm() / 6.0;
    for (int k = 0; k < 3; ++k) area[faces.triangles(k, f)] += third;
  }
  OuterSurface s;
  double total = 0;
  for (const auto& [node, a] : area) s.nodes.push_back(node), total += a;
  s.weights.resize(static_cast<Eigen::Index>(s.nodes.size()));
  for (size_t k = 0; k < s.nodes.size(); ++k) s.weights(k) = area[s.nodes[k]] / total;
  return s;
}

ForwardSolver::ForwardSolver(const TetMesh& mesh, const CellTensor& sigma,
                             const SparsityPattern& pattern, const LabelledFaces& faces)
    : ForwardSolver(mesh, sigma, pattern, outer_surface(mesh, faces)) {}

ForwardSolver::ForwardSolver(const TetMesh& mesh, const CellTensor& sigma,
                             const SparsityPattern& pattern, OuterSurface outer,
                             int kept_factor_iterations)
    : mesh_(&mesh), outer_(std::move(outer)) {
  if (mesh.order() != 1) throw Error("the forward solver works on linear (P1) tets");
  LinearSolverOptions o;
  if (kept_factor_iterations > 0) {
    // Relative to the energy norm of the potential: far below the leads' 1e-6 of their range.
    o.kind = "cholmod-kept", o.relative_tolerance = 1e-9;
    o.kept_factor_iterations = kept_factor_iterations,
    o.max_iterations = 4 * kept_factor_iterations;
  }
  solver_ = make_linear_solver(o);
  solver_->compute(grounded_conductance(sigma, pattern));
}

void ForwardSolver::update(const TetMesh& mesh, const CellTensor& sigma,
                           const SparsityPattern& pattern, bool cells_changed) {
  if (mesh.num_points() != mesh_->num_points() ||
      (!cells_changed && mesh.num_cells() != mesh_->num_cells()))
    throw Error("forward: an update needs the conductor's nodes and cells (" +
                std::to_string(mesh_->num_points()) + ", " + std::to_string(mesh_->num_cells()) +
                "), got " + std::to_string(mesh.num_points()) + ", " +
                std::to_string(mesh.num_cells()));
  mesh_ = &mesh;
  const SparseMatrix K = grounded_conductance(sigma, pattern);
  if (cells_changed) solver_->analyze(K);
  solver_->factorize(K);
}

SparseMatrix ForwardSolver::grounded_conductance(const CellTensor& sigma,
                                                 const SparsityPattern& pattern) const {
  SparseMatrix K = pattern.zero_matrix();
  assemble_stiffness(*mesh_, pattern, sigma, K);
  // Ground node 0: its row and column become the identity (the right-hand side there is 0).
  for (int j = 0; j < K.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(K, j); it; ++it)
      if (it.row() == 0 || j == 0) it.valueRef() = (it.row() == j) ? 1.0 : 0.0;
  return K;
}

int ForwardSolver::locate(const Eigen::Vector3d& x) const {
  for (int c = 0; c < mesh_->num_cells(); ++c) {
    Eigen::Matrix3d T;
    const Eigen::Vector3d p0 = mesh_->points.col(mesh_->cells(0, c));
    for (int k = 0; k < 3; ++k) T.col(k) = mesh_->points.col(mesh_->cells(k + 1, c)) - p0;
    const Eigen::Vector3d l = T.partialPivLu().solve(x - p0);
    if (l.minCoeff() >= -1e-12 && l.sum() <= 1 + 1e-12) return c;
  }
  return -1;
}

Eigen::VectorXd ForwardSolver::dipoles_mV(const std::vector<Eigen::Vector3d>& x,
                                          const std::vector<Eigen::Vector3d>& p) const {
  if (x.size() != p.size()) throw Error("forward: one moment per dipole position is required");
  Eigen::VectorXd current = Eigen::VectorXd::Zero(mesh_->num_points());
  for (size_t d = 0; d < x.size(); ++d) {
    const int c = locate(x[d]);
    if (c < 0)
      throw Error("forward: dipole at (" + std::to_string(x[d](0)) + ", " +
                  std::to_string(x[d](1)) + ", " + std::to_string(x[d](2)) +
                  ") mm lies outside the conductor");
    // Weak form of -div(p delta): sum_i N_i-gradient . p; P1 gradients are constant in the cell.
    Eigen::Matrix3d T;
    const Eigen::Vector3d p0 = mesh_->points.col(mesh_->cells(0, c));
    for (int k = 0; k < 3; ++k) T.col(k) = mesh_->points.col(mesh_->cells(k + 1, c)) - p0;
    const Eigen::Matrix3d Tinv_t =
        T.inverse().transpose(); // rows of T^-1 are gradients of N1..N3 (1/mm)
    Eigen::Vector3d g[4];
    for (int k = 0; k < 3; ++k) g[k + 1] = Tinv_t.col(k);
    g[0] = -(g[1] + g[2] + g[3]);
    for (int k = 0; k < 4; ++k)
      current(mesh_->cells(k, c)) += 1e3 * p[d].dot(g[k]); // A: p (A m) . grad N (1/m)
  }
  return currents_mV(current);
}

Eigen::VectorXd ForwardSolver::currents_mV(const Eigen::VectorXd& current_A) const {
  // K assembled in mm is 1e3 x the SI conductance matrix; phi (mV) = 1e6 K_mm^-1 I (A).
  Eigen::VectorXd rhs = 1e6 * current_A;
  rhs(0) = 0;
  Eigen::VectorXd phi;
  solver_->solve(rhs, phi);
  double mean = 0;
  for (size_t k = 0; k < outer_.nodes.size(); ++k) mean += outer_.weights(k) * phi(outer_.nodes[k]);
  return phi.array() - mean;
}

VmSource::VmSource(const TetMesh& mesh, const CellTensor& sigma_i)
    : VmSource(mesh, sigma_i, SparsityPattern(mesh.cells, mesh.num_points())) {}

VmSource::VmSource(const TetMesh& mesh, const CellTensor& sigma_i, const SparsityPattern& pattern) {
  Ki_ = pattern.zero_matrix();
  assemble_stiffness(mesh, pattern, sigma_i, Ki_);
}

Eigen::VectorXd ForwardSolver::lead_field(const Eigen::VectorXd& w) const {
  // w . phi = w^T K_g^-1 I~ = (K_g^-1 w~)^T I~ with the grounded row removed from both (the
  // surface-mean reference cancels because the weights sum to zero).
  Eigen::VectorXd rhs = w, z;
  rhs(0) = 0;
  solver_->solve(rhs, z);
  z(0) = 0;
  return 1e6 * z;
}

CellTensor label_conductivity(const TetMesh& mesh, const std::map<int, double>& sigma) {
  for (int c = 0; c < mesh.num_cells(); ++c)
    if (!sigma.count(mesh.labels[c]))
      throw Error("no conductivity given for label " + std::to_string(mesh.labels[c]) + " (cell " +
                  std::to_string(c) + ")");
  return [&mesh, sigma](int c) -> Eigen::Matrix3d {
    return sigma.at(mesh.labels[c]) * Eigen::Matrix3d::Identity();
  };
}

} // namespace beatfield::ecg

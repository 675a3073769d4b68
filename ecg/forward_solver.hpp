#pragma once
#include "core/assembly.hpp"
#include "core/fe_operators.hpp"
#include "core/linear_solver.hpp"
#include "core/surface.hpp"
#include "core/tet_mesh.hpp"

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace beatfield::ecg {

// The conductor's outer surface: its nodes and their shares of its area, the weights of the
// zero-mean reference.
struct OuterSurface {
  std::vector<int> nodes;
  Eigen::VectorXd weights; // per node, summing to 1
};
OuterSurface outer_surface(const TetMesh& conductor, const LabelledFaces& faces);

// Extracellular potential in a volume conductor of P1 tets (mm; conductivity in S/m):
// div(sigma grad phi) = div(J_source) with no current through the outer boundary. The conductance
// matrix is assembled and factorised once (CHOLMOD); the singular Neumann problem is closed by
// grounding one node, and potentials are re-referenced to zero area-weighted mean over the outer
// surface, so only the source changes per solve.
class ForwardSolver {
public:
  ForwardSolver(const TetMesh& conductor, const CellTensor& sigma_S_per_m);
  // The same with the conductor's pattern and labelled faces already built (a caller that needs
  // them too builds them once).
  ForwardSolver(const TetMesh& conductor, const CellTensor& sigma_S_per_m,
                const SparsityPattern& pattern, const LabelledFaces& faces);
  // The same with the outer surface known (a moved heart in a fixed torso keeps it).
  // `kept_factor_iterations` > 0: update() keeps the last factorization as the preconditioner of
  // CG on the new matrix until a solve takes more than that many iterations.
  ForwardSolver(const TetMesh& conductor, const CellTensor& sigma_S_per_m,
                const SparsityPattern& pattern, OuterSurface outer, int kept_factor_iterations = 0);
  // A conductor with the same cells (the constructor's `pattern`) at new node positions or with
  // new conductivities: assembled anew and factorized (or solved on the kept factor), the
  // symbolic analysis and the outer surface's weights kept (the torso does not move).
  // `cells_changed`: the same nodes with other cells (a layer mended by flips) and `pattern`
  // theirs; the kept factor still preconditions, and a new analysis comes with the next
  // factorization. `conductor` must outlive this object.
  void update(const TetMesh& conductor, const CellTensor& sigma_S_per_m,
              const SparsityPattern& pattern, bool cells_changed = false);

  // Potential (mV) at every node for current dipoles at x (mm) with moments p (A m).
  Eigen::VectorXd dipoles_mV(const std::vector<Eigen::Vector3d>& x_mm,
                             const std::vector<Eigen::Vector3d>& p_Am) const;
  // Potential (mV) for nodal source currents (A, summing to zero), e.g. from -K_i Vm.
  Eigen::VectorXd currents_mV(const Eigen::VectorXd& current_A) const;
  // Nodes on the outer surface (the body surface of a torso).
  const std::vector<int>& surface_nodes() const { return outer_.nodes; }
  // Cell containing x, or -1 (linear search).
  int locate(const Eigen::Vector3d& x_mm) const;
  // Reciprocity: for node weights w (summing to zero, e.g. a lead over electrode nodes) the lead
  // field z with  w . phi = z . I  for every source current I; one solve per lead.
  Eigen::VectorXd lead_field(const Eigen::VectorXd& node_weights) const;
  // CG iterations of the last solve on a kept factorization (1 after a fresh one).
  int last_solve_iterations() const { return solver_->last_iterations(); }

private:
  SparseMatrix grounded_conductance(const CellTensor& sigma, const SparsityPattern& pattern) const;

  const TetMesh* mesh_;
  std::unique_ptr<LinearSolver> solver_;
  OuterSurface outer_;
};

// Source currents (A) of a transmembrane potential on the conductor's nodes: -div(sigma_i grad Vm)
// in weak form, -int sigma_i grad Vm . grad N_i, with sigma_i zero outside the myocardium. The
// matrix is assembled once; each time step costs one sparse product.
class VmSource {
public:
  VmSource(const TetMesh& conductor, const CellTensor& sigma_i_S_per_m);
  VmSource(const TetMesh& conductor, const CellTensor& sigma_i_S_per_m,
           const SparsityPattern& pattern);
  Eigen::VectorXd currents_A(const Eigen::VectorXd& vm_mV) const { return -1e-6 * (Ki_ * vm_mV); }

private:
  SparseMatrix Ki_; // mm geometry: 1e3 x SI; with mV -> V (1e-3) the factor is 1e-6
};

// Conductivity per cell label (isotropic), as a CellTensor; Error naming a label without a value.
CellTensor label_conductivity(const TetMesh& mesh,
                              const std::map<int, double>& sigma_by_label_S_per_m);

} // namespace beatfield::ecg

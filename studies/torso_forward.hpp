#pragma once
#include "core/config.hpp"
#include "core/surface.hpp"
#include "data/heart_model.hpp"
#include "ecg/forward_solver.hpp"

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>

namespace beatfield {

// Myocardial intra- and extracellular conductivities (S/m) along and across the fibres. The
// monodomain values (harmonic means) come from the CV calibration; the ratio sigma_e / sigma_i
// per direction is that of the Niederer et al. 2011 benchmark (0.62 / 0.17 along, 0.24 / 0.019
// across), which fixes sigma_i = sigma_m (1 + sigma_i / sigma_e) and sigma_e.
struct BidomainConductivity {
  double intra_along, intra_across, extra_along, extra_across;
};
BidomainConductivity bidomain_from_monodomain(double sigma_m_along, double sigma_m_across);

// A torso conductor's body surface: its triangles (point i at conductor node nodes[i]), the
// zero-mean reference's weights, and the nodes of the nine lead electrodes (the body-surface nodes
// nearest the model's electrodes, RA, LA, LL, V1-V6).
struct BodySurface {
  SurfaceMesh surface;
  std::vector<int> nodes;
  ecg::OuterSurface outer;
  std::vector<int> electrode_nodes;
  // The same in another numbering of the conductor's nodes (new_of_old[i] >= 0 for every node).
  BodySurface renumbered(const std::vector<int>& new_of_old) const;
};
BodySurface body_surface(const data::HeartModel& model, const TetMesh& conductor,
                         const LabelledFaces& faces);

// The extracellular forward problem on a model's fixed conductor: anisotropic sigma_i + sigma_e
// in the myocardium (along the model's fibres), [conductivity] values elsewhere; one
// factorization, then per frame a source assembly from Vm and one solve. Gives the nine lead
// electrodes (nearest body-surface nodes of the model's electrodes) and the BSPM on every
// body-surface node referenced to Wilson's central terminal.
class TorsoForward {
public:
  // `atria` (the atrial myocardium's values) defaults to `ventricles`.
  TorsoForward(const data::HeartModel& model, const Config& config,
               const BidomainConductivity& ventricles,
               const std::optional<BidomainConductivity>& atria = std::nullopt);
  // The same on another conductor of the model (the heart moved, the layer remeshed) with its
  // own map from EP nodes; it must outlive this object. `body`: its body surface when known (the
  // torso did not move), else extracted.
  TorsoForward(const data::HeartModel& model, const TetMesh& conductor,
               std::vector<int> ep_to_conductor, const Config& config,
               const BidomainConductivity& ventricles,
               const std::optional<BidomainConductivity>& atria = std::nullopt,
               const BodySurface* body = nullptr);
  struct Frame {
    Eigen::Matrix<double, 9, 1> electrodes_mV; // RA, LA, LL, V1-V6
    Eigen::VectorXd bspm_mV;                   // body-surface nodes, referenced to the WCT
    int solve_iterations = 1; // CG iterations on a kept factorization (1: a direct solve)
  };
  // The conductor's cells moved (the layer carried along, not remeshed): the same sparsity, so
  // only assembly and the numeric factorization are redone, or none while the last factorization
  // preconditions CG in few iterations (`forward.kept_factor_iterations`). `cells_changed`: the
  // carried layer was mended by flips, so the pattern is rebuilt (the kept factor still serves).
  // `conductor` must outlive this object.
  void update(const TetMesh& conductor, bool cells_changed = false);
  // Vm (mV) on the EP mesh's nodes.
  Frame solve(const Eigen::VectorXd& vm_ep_mV) const;
  const SurfaceMesh& body_surface() const { return body_.surface; }
  const BodySurface& body() const { return body_; }
  double setup_seconds() const { return setup_s_; }

private:
  struct CellConductivities {
    std::vector<Eigen::Matrix3d> bulk, intra; // sigma_i + sigma_e, sigma_i (S/m) per cell
  };
  CellConductivities conductivities(const TetMesh& conductor) const;

  const TetMesh* conductor_;
  std::map<int, double> passive_; // S/m per label outside the myocardium
  BidomainConductivity ventricles_;
  std::optional<BidomainConductivity> atria_;
  SparsityPattern pattern_;
  std::vector<int> ep_to_conductor_;
  std::unique_ptr<ecg::ForwardSolver> solver_;
  std::unique_ptr<ecg::VmSource> source_;
  BodySurface body_;
  double setup_s_ = 0;
};

} // namespace beatfield

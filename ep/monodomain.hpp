#pragma once
#include "core/assembly.hpp"
#include "core/fe_operators.hpp"
#include "core/io/state_file.hpp"
#include "core/linear_solver.hpp"
#include "core/tet_mesh.hpp"
#include "ep/ionic_model.hpp"
#include "ep/stimulus.hpp"

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace beatfield::ep {

struct MonodomainSettings {
  double dt_ms = 0.02;
  double theta = 0.5;                // 1: backward Euler, 0.5: Crank-Nicolson
  std::string splitting = "godunov"; // godunov (ionic, then diffusion) or strang (half, full, half)
  bool lumped_mass = false;
  double chi_per_mm = 140; // surface-to-volume ratio
  double cm_uF_per_cm2 = 1;
  double activation_threshold_mV = 0; // upward crossing that counts as activation (Niederer 2011)
  // Longer steps at rest: once no node's potential changed faster than rest_rate_mV_per_ms over
  // the last step and every node is below the activation threshold, steps of rest_dt_ms (when
  // above dt_ms) while no stimulus acts within them.
  double rest_dt_ms = 0;
  double rest_rate_mV_per_ms = 0.05;
  LinearSolverOptions solver{"cg", 1e-6, 10000};
};

// Cells of one ionic model on a set of mesh nodes, with optional per-node conductance factors
// (heterogeneity maps): scalings[name][k] applies to nodes[k]; and the state every cell starts
// from (a paced limit-cycle state; empty: the model's initial state). With external_troponin
// (strong coupling) a tension model's troponin binding, given by set_troponin_rate, replaces the
// model's own troponin buffer.
struct IonicRegion {
  const IonicModel* model = nullptr;
  std::vector<int> nodes; // empty: every node (a single region)
  std::map<std::string, std::vector<double>> scalings;
  std::vector<double> initial_state;
  bool external_troponin = false;
};

// chi Cm dV/dt = div(sigma grad V) - chi I_ion + I_stim on a P1 tet mesh with no-flux boundaries
// (mm, ms, mV; sigma in S/m). Operator splitting: a Rush-Larsen ionic step at the nodes, then the
// theta scheme (M + theta dt K) V' = (M - (1 - theta) dt K) V*. The diffusion matrix is built
// and analysed once; its values are refactorised only when the geometry or conductivity changes.
class MonodomainSolver {
public:
  // Regions must cover every node exactly once.
  MonodomainSolver(const TetMesh& mesh, const CellTensor& sigma_S_per_m,
                   std::vector<IonicRegion> regions, MonodomainSettings settings);
  MonodomainSolver(const TetMesh& mesh, const CellTensor& sigma_S_per_m, const IonicModel& model,
                   MonodomainSettings settings)
      : MonodomainSolver(mesh, sigma_S_per_m, {IonicRegion{&model, {}, {}, {}}},
                         std::move(settings)) {}
  void add_stimulus(const Stimulus& s);
  // Strong coupling: per node, the rate (1/ms) at which the bound fraction of troponin C changes,
  // used by the next steps at the nodes of regions with external_troponin (others ignore it).
  void set_troponin_rate(const Eigen::VectorXd& rate_per_ms);
  // Nodes of the regions with external troponin, ascending.
  std::vector<int> troponin_coupled_nodes() const;
  // Advance by dt, or at rest by the rest step where that ends by `limit_ms`.
  void step(double limit_ms = std::numeric_limits<double>::infinity());
  void advance_to(double t_ms);

  double time_ms() const { return t_ms_; }
  // What evolves (time, Vm, every cell's state, activation and APD bookkeeping) as arrays named
  // prefix.*, to restart a run; load needs the same mesh, regions and models.
  void save_state(io::StateArrays& out, const std::string& prefix) const;
  void load_state(const io::StateArrays& in, const std::string& prefix);
  int num_nodes() const { return n_; }
  const Eigen::VectorXd& potential_mV() const { return v_; }
  // Cytosolic calcium (mM), or zeros for models without calcium.
  Eigen::VectorXd calcium_mM() const;
  // First upward crossing of the activation threshold per node (ms, linearly interpolated); NaN
  // until activated.
  const Eigen::VectorXd& activation_ms() const { return activation_; }
  // APD90 per node (ms): from activation to the first fall below 90% repolarisation between the
  // resting potential (the model's initial V) and the peak since activation; NaN until then.
  Eigen::VectorXd apd90_ms() const { return repolarisation_ - activation_; }
  // Diffusion-solve seconds and ionic seconds spent so far (for benchmarks).
  double diffusion_seconds() const { return diffusion_s_; }
  double ionic_seconds() const { return ionic_s_; }
  double mean_solver_iterations() const {
    return steps_ ? static_cast<double>(iterations_) / steps_ : 0.0;
  }

private:
  void ionic_step(double dt);
  // The theta scheme over dt_ms (the rest step's system is built at its first use).
  void diffusion_step(double dt_ms);

  struct Region {
    const IonicModel* model;
    std::vector<int> nodes;
    std::vector<double> states, i_ion, i_stim; // SoA over the region's nodes, state 0 = V
    std::vector<std::vector<double>> scale;    // per scalable parameter (empty: factor 1)
    std::vector<const double*> scale_ptr;
    std::vector<double> troponin_rate; // per region node, 1/ms; empty unless external troponin
  };

  const TetMesh& mesh_;
  MonodomainSettings cfg_;
  int n_;
  std::vector<Region> regions_;
  Eigen::VectorXd v_;          // potential at every node (mV)
  std::vector<double> i_stim_; // per node, uA/uF
  SparseMatrix K_, M_;         // diffusion (scaled by 1 / (chi Cm)) and mass
  SparseMatrix A_, B_;         // A = M + theta dt K, B = M - (1 - theta) dt K
  std::unique_ptr<LinearSolver> solver_;
  SparseMatrix rest_A_, rest_B_; // the same for the rest step
  std::unique_ptr<LinearSolver> rest_solver_;
  bool resting_ = false; // the last step found the tissue at rest: the next may be a rest step
  Eigen::VectorXd rhs_, v_next_, v_old_, activation_, repolarisation_, peak_, rest_;
  std::vector<std::pair<Stimulus, std::vector<int>>> stimuli_;
  double t_ms_ = 0, diffusion_s_ = 0, ionic_s_ = 0;
  long steps_ = 0, iterations_ = 0;
};

// Conductivity tensor from fibre direction f: sigma_l f f^T + sigma_t (I - f f^T) (S/m).
Eigen::Matrix3d transversely_isotropic(const Eigen::Vector3d& fibre, double sigma_l,
                                       double sigma_t);
// Monodomain conductivity of one direction from intra- and extracellular values (harmonic mean).
inline double harmonic_mean(double sigma_i, double sigma_e) {
  return sigma_i * sigma_e / (sigma_i + sigma_e);
}

} // namespace beatfield::ep

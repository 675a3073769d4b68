#include "ep/monodomain.hpp"

#include "core/error.hpp"
#include "core/stopwatch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace beatfield::ep {

Eigen::Matrix3d transversely_isotropic(const Eigen::Vector3d& fibre, double sigma_l,
                                       double sigma_t) {
  const Eigen::Vector3d f = fibre.normalized();
  return sigma_t * Eigen::Matrix3d::Identity() + (sigma_l - sigma_t) * f * f.transpose();
}

MonodomainSolver::MonodomainSolver(const TetMesh& mesh, const CellTensor& sigma,
                                   std::vector<IonicRegion> regions, MonodomainSettings settings)
    : mesh_(mesh), cfg_(std::move(settings)), n_(mesh.num_points()) {
  if (mesh.order() != 1) throw Error("the monodomain solver works on linear (P1) tets");
  if (!(cfg_.theta >= 0.5 && cfg_.theta <= 1)) throw Error("monodomain theta must lie in [0.5, 1]");
  if (cfg_.splitting != "godunov" && cfg_.splitting != "strang")
    throw Error("unknown operator splitting '" + cfg_.splitting + "' (godunov, strang)");
  // sigma / (chi Cm) in mm^2/ms from S/m, 1/mm and uF/cm^2.
  const double scale = 1e2 / (cfg_.chi_per_mm * cfg_.cm_uF_per_cm2);
  SparsityPattern pattern(mesh.cells, n_);
  SparseMatrix K = pattern.zero_matrix(), M = pattern.zero_matrix();
  assemble_stiffness(
      mesh, pattern, [&](int c) -> Eigen::Matrix3d { return scale * sigma(c); }, K);
  if (cfg_.lumped_mass) {
    const Eigen::VectorXd m = lumped_mass(mesh);
    for (int j = 0; j < M.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(M, j); it; ++it)
        if (it.row() == j) it.valueRef() = m(j);
  } else {
    assemble_mass(mesh, pattern, M);
  }
  A_ = M + cfg_.theta * cfg_.dt_ms * K;
  B_ = M - (1 - cfg_.theta) * cfg_.dt_ms * K;
  if (cfg_.rest_dt_ms > cfg_.dt_ms) K_ = std::move(K), M_ = std::move(M);
  solver_ = make_linear_solver(cfg_.solver);
  solver_->compute(A_);
  v_.resize(n_);
  peak_.resize(n_);
  std::vector<int> owner(n_, -1);
  for (auto& spec : regions) {
    if (!spec.model) throw Error("monodomain: an ionic region has no model");
    Region r{spec.model, std::move(spec.nodes), {}, {}, {}, {}, {}, {}};
    if (r.nodes.empty()) {
      if (regions.size() != 1)
        throw Error("monodomain: only a single ionic region may omit its node list");
      r.nodes.resize(n_);
      for (int i = 0; i < n_; ++i) r.nodes[i] = i;
    }
    const int nr = static_cast<int>(r.nodes.size());
    for (int i : r.nodes) {
      if (i < 0 || i >= n_)
        throw Error("monodomain: region node " + std::to_string(i) + " is not in the mesh");
      if (owner[i] >= 0)
        throw Error("monodomain: node " + std::to_string(i) + " belongs to two ionic regions");
      owner[i] = 1;
    }
    const std::vector<double> y0 =
        spec.initial_state.empty() ? r.model->initial_state() : spec.initial_state;
    if (static_cast<int>(y0.size()) != r.model->num_states())
      throw Error("monodomain: initial state of " + r.model->id() + " has " +
                  std::to_string(y0.size()) + " values for " +
                  std::to_string(r.model->num_states()) + " states");
    r.states.resize(static_cast<size_t>(nr) * y0.size());
    for (size_t k = 0; k < y0.size(); ++k) std::fill_n(r.states.begin() + k * nr, nr, y0[k]);
    for (int i : r.nodes) v_(i) = y0[0], peak_(i) = y0[0];
    r.i_ion.assign(nr, 0.0);
    r.i_stim.assign(nr, 0.0);
    const std::vector<std::string> names = r.model->scalable_parameters();
    r.scale.resize(names.size());
    for (const auto& [name, factors] : spec.scalings) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end())
        throw Error("monodomain: model " + r.model->id() + " has no scalable parameter '" + name +
                    "'");
      if (static_cast<int>(factors.size()) != nr)
        throw Error("monodomain: scaling '" + name + "' has " + std::to_string(factors.size()) +
                    " values for " + std::to_string(nr) + " region nodes");
      r.scale[it - names.begin()] = factors;
    }
    for (const auto& f : r.scale) r.scale_ptr.push_back(f.empty() ? nullptr : f.data());
    if (spec.external_troponin) {
      if (r.model->troponin_total_mM() <= 0)
        throw Error("monodomain: model " + r.model->id() +
                    " has no troponin buffer for a tension model to take over (strong coupling)");
      r.troponin_rate.assign(nr, 0.0);
    }
    regions_.push_back(std::move(r));
  }
  for (int i = 0; i < n_; ++i)
    if (owner[i] < 0)
      throw Error("monodomain: node " + std::to_string(i) + " belongs to no ionic region");
  rest_ = v_;
  i_stim_.assign(n_, 0.0);
  activation_ = Eigen::VectorXd::Constant(n_, std::numeric_limits<double>::quiet_NaN());
  repolarisation_ = activation_;
  v_next_ = potential_mV();
}

void MonodomainSolver::save_state(io::StateArrays& out, const std::string& prefix) const {
  out.put(prefix + ".t_ms", t_ms_);
  out.put(prefix + ".vm_mV", v_);
  out.put(prefix + ".activation_ms", activation_);
  out.put(prefix + ".repolarisation_ms", repolarisation_);
  out.put(prefix + ".peak_mV", peak_);
  out.put(prefix + ".resting", resting_ ? 1.0 : 0.0);
  for (size_t k = 0; k < regions_.size(); ++k) {
    out.put(prefix + ".region" + std::to_string(k) + "_states", regions_[k].states);
    if (!regions_[k].troponin_rate.empty())
      out.put(prefix + ".region" + std::to_string(k) + "_troponin_rate", regions_[k].troponin_rate);
  }
}

void MonodomainSolver::load_state(const io::StateArrays& in, const std::string& prefix) {
  t_ms_ = in.scalar(prefix + ".t_ms");
  v_ = in.vector(prefix + ".vm_mV", n_);
  activation_ = in.vector(prefix + ".activation_ms", n_);
  repolarisation_ = in.vector(prefix + ".repolarisation_ms", n_);
  peak_ = in.vector(prefix + ".peak_mV", n_);
  // Saved before rest steps existed: the first step finds out.
  resting_ = in.contains(prefix + ".resting") && in.scalar(prefix + ".resting") > 0;
  for (size_t k = 0; k < regions_.size(); ++k) {
    Region& r = regions_[k];
    r.states = in.get(prefix + ".region" + std::to_string(k) + "_states",
                      static_cast<long>(r.states.size()));
    if (!r.troponin_rate.empty())
      r.troponin_rate = in.get(prefix + ".region" + std::to_string(k) + "_troponin_rate",
                               static_cast<long>(r.troponin_rate.size()));
  }
}

std::vector<int> MonodomainSolver::troponin_coupled_nodes() const {
  std::vector<int> nodes;
  for (const Region& r : regions_)
    if (!r.troponin_rate.empty()) nodes.insert(nodes.end(), r.nodes.begin(), r.nodes.end());
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}

void MonodomainSolver::set_troponin_rate(const Eigen::VectorXd& rate) {
  if (rate.size() != n_)
    throw Error("monodomain: troponin rate has " + std::to_string(rate.size()) + " values for " +
                std::to_string(n_) + " nodes");
  for (Region& r : regions_)
    for (size_t k = 0; k < r.troponin_rate.size(); ++k) r.troponin_rate[k] = rate(r.nodes[k]);
}

void MonodomainSolver::add_stimulus(const Stimulus& s) {
  stimuli_.emplace_back(s, s.select(mesh_));
}

void MonodomainSolver::ionic_step(double dt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::fill(i_stim_.begin(), i_stim_.end(), 0.0);
  // Volume current (uA/cm^3) to membrane current (uA/uF): divide by chi (1/cm) Cm; negative
  // depolarises in the cell-model convention.
  const double to_membrane = 1.0 / (10.0 * cfg_.chi_per_mm * cfg_.cm_uF_per_cm2);
  for (const auto& [s, nodes] : stimuli_)
    if (s.active(t_ms_ + 0.5 * dt))
      for (int i : nodes) i_stim_[i] -= s.strength_uA_per_cm3 * to_membrane;
  for (Region& r : regions_) {
    const int nr = static_cast<int>(r.nodes.size());
    double* v = r.states.data();
#pragma omp parallel for schedule(static) if (nr > 4096)
    for (int k = 0; k < nr; ++k) v[k] = v_(r.nodes[k]), r.i_stim[k] = i_stim_[r.nodes[k]];
    r.model->step(nr, dt, r.states.data(), r.i_stim.data(), r.i_ion.data(), r.scale_ptr.data(),
                  r.troponin_rate.empty() ? nullptr : r.troponin_rate.data());
#pragma omp parallel for schedule(static) if (nr > 4096)
    for (int k = 0; k < nr; ++k)
      v_(r.nodes[k]) = v[k] - dt * (r.i_ion[k] + r.i_stim[k]) / cfg_.cm_uF_per_cm2;
  }
  ionic_s_ += seconds_since(t0);
}

void MonodomainSolver::diffusion_step(double dt) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool rest = dt != cfg_.dt_ms;
  if (rest && !rest_solver_) {
    rest_A_ = M_ + cfg_.theta * dt * K_;
    rest_B_ = M_ - (1 - cfg_.theta) * dt * K_;
    rest_solver_ = make_linear_solver(cfg_.solver);
    rest_solver_->compute(rest_A_);
  }
  LinearSolver& solver = rest ? *rest_solver_ : *solver_;
  rhs_ = (rest ? rest_B_ : B_) * v_;
  // Warm start from the post-reaction potential: A ~ M for small dt, so it is within O(dt D) of the
  // answer.
  v_next_ = v_;
  solver.solve(rhs_, v_next_);
  v_.swap(v_next_);
  diffusion_s_ += seconds_since(t0);
  ++steps_;
  iterations_ += solver.last_iterations();
}

void MonodomainSolver::step(double limit_ms) {
  double dt = cfg_.dt_ms;
  if (resting_ && cfg_.rest_dt_ms > dt && t_ms_ + cfg_.rest_dt_ms <= limit_ms + 1e-9 * dt &&
      std::none_of(stimuli_.begin(), stimuli_.end(), [&](const auto& s) {
        return s.first.acts_within(t_ms_, t_ms_ + cfg_.rest_dt_ms);
      }))
    dt = cfg_.rest_dt_ms;
  v_old_ = v_; // member buffer: no allocation per step
  const Eigen::VectorXd& v_old = v_old_;
  if (cfg_.splitting == "strang") {
    ionic_step(0.5 * dt);
    diffusion_step(dt);
    ionic_step(0.5 * dt);
  } else {
    ionic_step(dt);
    diffusion_step(dt);
  }
  const Eigen::VectorXd& v = v_;
  double fastest = 0, highest = -std::numeric_limits<double>::infinity(); // mV/ms, mV
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(v(i)))
      throw Error("monodomain: non-finite potential at node " + std::to_string(i) +
                  ", t = " + std::to_string(t_ms_) + " ms (time step too large?)");
    fastest = std::max(fastest, std::abs(v(i) - v_old(i)) / dt), highest = std::max(highest, v(i));
    if (std::isnan(activation_(i))) {
      const double up = cfg_.activation_threshold_mV;
      if (v_old(i) < up && v(i) >= up)
        activation_(i) = t_ms_ + dt * (up - v_old(i)) / (v(i) - v_old(i));
    } else if (std::isnan(repolarisation_(i))) {
      peak_(i) = std::max(peak_(i), v(i));
      const double level = peak_(i) - 0.9 * (peak_(i) - rest_(i));
      if (v_old(i) >= level && v(i) < level)
        repolarisation_(i) = t_ms_ + dt * (v_old(i) - level) / (v_old(i) - v(i));
    }
  }
  // A plateau can be nearly flat too: rest needs every node below the activation threshold.
  resting_ = fastest < cfg_.rest_rate_mV_per_ms && highest < cfg_.activation_threshold_mV;
  t_ms_ += dt;
}

void MonodomainSolver::advance_to(double t) {
  while (t_ms_ < t - 1e-9 * cfg_.dt_ms) step(t);
}

Eigen::VectorXd MonodomainSolver::calcium_mM() const {
  Eigen::VectorXd ca = Eigen::VectorXd::Zero(n_);
  for (const Region& r : regions_) {
    const int k = r.model->calcium_index(), nr = static_cast<int>(r.nodes.size());
    if (k < 0) continue;
    for (int j = 0; j < nr; ++j) ca(r.nodes[j]) = r.states[static_cast<size_t>(k) * nr + j];
  }
  return ca;
}

} // namespace beatfield::ep

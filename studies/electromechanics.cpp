#include "studies/electromechanics.hpp"

#include "core/error.hpp"
#include "core/stopwatch.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace beatfield {

namespace {
// EP and mechanics clocks agree to this: they sum different steps (0.05 and 2 ms), whose rounding
// parts them by more than 1e-9 ms within four beats, far below an EP step.
constexpr double kClockTolerance_ms = 1e-6;

std::vector<int> all_nodes(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}
} // namespace

ElectromechanicalBeat::ElectromechanicalBeat(ep::MonodomainSolver& ep,
                                             const ep::TensionModel& tension,
                                             const ElectromechanicalMapping& mapping,
                                             SolidSolver& solid,
                                             mechanics::CavityCirculationCoupling& coupling,
                                             ElectromechanicsSettings settings)
    : ElectromechanicalBeat(ep, {{&tension, all_nodes(ep.num_nodes())}}, mapping, solid, coupling,
                            settings) {}

ElectromechanicalBeat::ElectromechanicalBeat(ep::MonodomainSolver& ep,
                                             std::vector<TensionRegion> regions,
                                             const ElectromechanicalMapping& mapping,
                                             SolidSolver& solid,
                                             mechanics::CavityCirculationCoupling& coupling,
                                             ElectromechanicsSettings settings)
    : ep_(ep), mapping_(mapping), solid_(solid), coupling_(coupling), settings_(settings) {
  if (std::abs(ep.time_ms() - coupling.time_ms()) > kClockTolerance_ms)
    throw Error("electromechanics: EP at " + std::to_string(ep.time_ms()) +
                " ms and mechanics at " + std::to_string(coupling.time_ms()) + " ms");
  const int n = ep.num_nodes();
  std::vector<int> owner(n, -1);
  for (auto& where : regions) {
    for (int i : where.nodes) {
      if (i < 0 || i >= n || owner[i] >= 0)
        throw Error("electromechanics: EP node " + std::to_string(i) +
                    " is outside the mesh or in two tension regions");
      owner[i] = static_cast<int>(regions_.size());
    }
    Region r;
    const int m = static_cast<int>(where.nodes.size()), k = where.model->num_states();
    const std::vector<double> y0 = where.model->initial_state();
    r.states.resize(static_cast<size_t>(m) * k);
    for (int s = 0; s < k; ++s)
      std::fill_n(r.states.begin() + static_cast<ptrdiff_t>(s) * m, m, y0[s]);
    r.cai.resize(m), r.stretch.resize(m), r.rate.resize(m), r.tension.assign(m, 0.0);
    r.where = std::move(where);
    regions_.push_back(std::move(r));
  }
  for (int i = 0; i < n; ++i)
    if (owner[i] < 0)
      throw Error("electromechanics: EP node " + std::to_string(i) + " has no tension model");
  // Strongly coupled nodes start with their troponin at equilibrium with the cell's calcium
  // (one steady state per distinct value: the cells start from a few paced states).
  std::vector<int> index_in_region(n);
  for (const Region& r : regions_)
    for (size_t j = 0; j < r.where.nodes.size(); ++j) index_in_region[r.where.nodes[j]] = j;
  const Eigen::VectorXd cai = ep.calcium_mM();
  std::map<std::pair<int, double>, std::vector<double>> rest;
  for (int i : ep.troponin_coupled_nodes()) {
    Region& r = regions_[owner[i]];
    const ep::TensionModel& m = *r.where.model;
    if (m.troponin_index() < 0)
      throw Error("electromechanics: EP node " + std::to_string(i) +
                  " leaves its troponin to the tension model, but " + m.id() +
                  " has no troponin state (strong coupling needs land2017)");
    strongly_coupled_ = true;
    auto it = rest.find({owner[i], cai[i]});
    if (it == rest.end())
      it = rest.emplace(std::pair{owner[i], cai[i]}, m.steady_state(cai[i], 1.0)).first;
    const size_t m_nodes = r.where.nodes.size();
    for (size_t k = 0; k < it->second.size(); ++k)
      r.states[k * m_nodes + index_in_region[i]] = it->second[k];
  }
  tension_ = Eigen::VectorXd::Zero(n);
  troponin_rate_ = Eigen::VectorXd::Zero(n);
  stretch_ = Eigen::VectorXd::Ones(n);
  stretch_rate_ = Eigen::VectorXd::Zero(n);
  tension_per_stretch_ = Eigen::VectorXd::Zero(n);
}

void ElectromechanicalBeat::save_state(io::StateArrays& out) const {
  ep_.save_state(out, "ep");
  coupling_.save_state(out, "mechanics");
  for (size_t k = 0; k < regions_.size(); ++k)
    out.put("tension.region" + std::to_string(k) + "_states", regions_[k].states);
  out.put("tension.kPa", tension_);
  out.put("steps.first_cut", first_cut_);
  out.put("steps.at_first_cut", steps_at_first_cut_);
}

void ElectromechanicalBeat::load_state(const io::StateArrays& in) {
  ep_.load_state(in, "ep");
  coupling_.load_state(in, "mechanics");
  for (size_t k = 0; k < regions_.size(); ++k)
    regions_[k].states = in.get("tension.region" + std::to_string(k) + "_states",
                                static_cast<long>(regions_[k].states.size()));
  tension_ = in.vector("tension.kPa", tension_.size());
  first_cut_ = static_cast<int>(in.scalar("steps.first_cut"));
  steps_at_first_cut_ = static_cast<int>(in.scalar("steps.at_first_cut"));
  if (std::abs(ep_.time_ms() - coupling_.time_ms()) > kClockTolerance_ms)
    throw Error("electromechanics: the saved EP (" + std::to_string(ep_.time_ms()) +
                " ms) and mechanics (" + std::to_string(coupling_.time_ms()) +
                " ms) are at different times");
}

void ElectromechanicalBeat::update_fibre_kinematics() {
  const Eigen::VectorXd u = solid_.displacement(), v = solid_.velocity();
  mapping_.fibre_kinematics(Eigen::Map<const Eigen::Matrix3Xd>(u.data(), 3, u.size() / 3),
                            Eigen::Map<const Eigen::Matrix3Xd>(v.data(), 3, v.size() / 3), stretch_,
                            stretch_rate_);
}

void ElectromechanicalBeat::advance_tension(const Eigen::VectorXd& cai, double dt) {
  const bool lagged = settings_.stretch_rate == ElectromechanicsSettings::StretchRate::lagged;
  for (Region& r : regions_) {
    const std::vector<int>& nodes = r.where.nodes;
    for (size_t j = 0; j < nodes.size(); ++j)
      r.cai[j] = cai[nodes[j]], r.stretch[j] = settings_.reference_stretch * stretch_[nodes[j]],
      r.rate[j] = lagged ? settings_.reference_stretch * stretch_rate_[nodes[j]] : 0.0;
    const int m = static_cast<int>(nodes.size()), trpn = r.where.model->troponin_index();
    if (strongly_coupled_ && trpn >= 0)
      for (int j = 0; j < m; ++j) troponin_rate_[nodes[j]] = r.states[trpn * m + j];
    r.where.model->step(m, dt, r.cai.data(), r.stretch.data(), r.rate.data(), r.states.data(),
                        r.tension.data());
    for (int j = 0; j < m; ++j) tension_[nodes[j]] = r.tension[j];
    // Strong coupling: the calcium troponin took up over this step leaves the cytosol over the
    // next one.
    if (strongly_coupled_ && trpn >= 0)
      for (int j = 0; j < m; ++j)
        troponin_rate_[nodes[j]] = (r.states[trpn * m + j] - troponin_rate_[nodes[j]]) / dt;
  }
  if (strongly_coupled_) ep_.set_troponin_rate(troponin_rate_);
}

ElectromechanicalStep ElectromechanicalBeat::step() {
  ElectromechanicalStep rep;
  const double t0 = coupling_.time_ms(), t1 = t0 + settings_.dt_ms;
  // Fibre kinematics of the mechanics at the step's start, held over the EP sub-steps.
  {
    const auto start = std::chrono::steady_clock::now();
    update_fibre_kinematics();
    rep.tension_s += seconds_since(start);
  }
  Eigen::VectorXd calcium_time = Eigen::VectorXd::Zero(ep_.num_nodes()); // mM ms
  double span_ms = 0; // EP time since the last tension step
  while (ep_.time_ms() < t1 - kClockTolerance_ms) {
    const double before = ep_.time_ms();
    auto start = std::chrono::steady_clock::now();
    ep_.step(t1);
    rep.ep_s += seconds_since(start);
    start = std::chrono::steady_clock::now();
    const double h = ep_.time_ms() - before;
    calcium_time += h * ep_.calcium_mM();
    span_ms += h;
    if (span_ms >= settings_.tension_dt_ms - kClockTolerance_ms ||
        ep_.time_ms() >= t1 - kClockTolerance_ms) {
      advance_tension(calcium_time / span_ms, span_ms);
      calcium_time.setZero(), span_ms = 0;
    }
    rep.tension_s += seconds_since(start);
  }
  const bool implicit = settings_.stretch_rate == ElectromechanicsSettings::StretchRate::implicit;
  const auto start = std::chrono::steady_clock::now();
  if (implicit) {
    // The models see s lambda: d T / d lambda_solid = s d T / d (s lambda).
    for (Region& r : regions_) {
      const std::vector<int>& nodes = r.where.nodes;
      std::vector<double> response(nodes.size());
      r.where.model->stretch_change_response(static_cast<int>(nodes.size()), settings_.dt_ms,
                                             r.stretch.data(), r.states.data(), response.data());
      for (size_t j = 0; j < nodes.size(); ++j)
        tension_per_stretch_[nodes[j]] = settings_.reference_stretch * response[j];
    }
    solid_.set_active_tension(mapping_.tension_at_gauss_points(tension_),
                              mapping_.tension_at_gauss_points(tension_per_stretch_),
                              solid_.fibre_stretch());
  } else {
    solid_.set_active_tension(mapping_.tension_at_gauss_points(tension_));
  }
  // The mechanics step, retried in halves on failure from the step's start; a failed whole step
  // costs minutes of Newton on the built-in heart, so the division that worked is kept.
  const mechanics::CavityCirculationCoupling::Snapshot saved = coupling_.snapshot();
  const int first = std::min(first_cut_, settings_.max_step_cuts);
  for (int cut = first; cut <= settings_.max_step_cuts; ++cut) {
    if (cut > first) coupling_.restore(saved);
    const int parts = 1 << cut;
    const double dt = settings_.dt_ms / parts;
    rep.cuts = cut;
    rep.converged = true;
    for (int p = 0; p < parts && rep.converged; ++p) {
      const auto r = coupling_.step(dt, settings_.volume_tolerance_mL);
      rep.newton_iterations += r.iterations, rep.circulation_s += r.circulation_s;
      if (!r.converged) rep.converged = false, rep.failure = r.failure;
    }
    if (rep.converged) break;
  }
  if (rep.converged && rep.cuts > first)
    first_cut_ = rep.cuts, steps_at_first_cut_ = 0;
  else if (rep.converged && first > 0 && ++steps_at_first_cut_ >= kStepsBeforeCoarsening)
    first_cut_ = first - 1, steps_at_first_cut_ = 0;
  rep.mechanics_s = seconds_since(start) - rep.circulation_s;
  if (rep.converged && implicit) {
    // The models take the stretch change the mechanics solved with.
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::VectorXd before = stretch_;
    update_fibre_kinematics();
    for (Region& r : regions_) {
      const std::vector<int>& nodes = r.where.nodes;
      std::vector<double> change(nodes.size());
      for (size_t j = 0; j < nodes.size(); ++j)
        r.stretch[j] = settings_.reference_stretch * stretch_[nodes[j]],
        change[j] = settings_.reference_stretch * (stretch_[nodes[j]] - before[nodes[j]]);
      r.where.model->apply_stretch_change(static_cast<int>(nodes.size()), settings_.dt_ms,
                                          r.stretch.data(), change.data(), r.states.data(),
                                          r.tension.data());
      for (size_t j = 0; j < nodes.size(); ++j) tension_[nodes[j]] = r.tension[j];
    }
    rep.tension_s += seconds_since(t0);
  }
  if (!rep.converged)
    rep.failure = "mechanics step at " + std::to_string(coupling_.time_ms()) + " ms failed after " +
                  std::to_string(rep.cuts) + " cuts: " + rep.failure;
  return rep;
}

} // namespace beatfield

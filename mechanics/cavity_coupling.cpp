#include "mechanics/cavity_coupling.hpp"

#include "core/error.hpp"
#include "core/stiff_ode.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace beatfield::mechanics {

CavityCirculationCoupling::CavityCirculationCoupling(SolidSolver& solid,
                                                     std::vector<FeChamber> chambers,
                                                     ClosedLoopCirculation loop, double t0)
    : solid_(solid), chambers_(std::move(chambers)), loop_(std::move(loop)), t_(t0) {
  if (chambers_.empty()) throw Error("cavity coupling: no finite-element chamber");
  y_ = loop_.initial_state();
  const std::vector<double> v = fe_volumes();
  p_.resize(chambers_.size());
  for (size_t k = 0; k < chambers_.size(); ++k) {
    y_[chambers_[k].chamber] = v[k];
    p_[k] = solid_.pressure(chambers_[k].pressure_surface) / kKpaPerMmHg;
  }
}

std::vector<double> CavityCirculationCoupling::fe_volumes() const {
  const Eigen::Matrix3Xd x = solid_.current_points();
  std::vector<double> v;
  for (const FeChamber& c : chambers_) v.push_back(1e-3 * cavity_volume_mm3(c.cavity, x));
  return v;
}

void CavityCirculationCoupling::restore(const Snapshot& s) {
  solid_.restore(s.solid);
  y_ = s.y, p_ = s.p, compliance_ = s.compliance, t_ = s.t_ms;
  load_solid(p_);
}

double CavityCirculationCoupling::fe_volume_mL(int k) const {
  return fe_volumes().at(k);
}

ClosedLoopCirculation::Pressures
CavityCirculationCoupling::pressures_with(const std::vector<double>& y, double t,
                                          const std::vector<double>& fe_p) const {
  ClosedLoopCirculation::Pressures p = loop_.elastance_pressures(y.data(), t);
  for (size_t k = 0; k < chambers_.size(); ++k) p[chambers_[k].chamber] = fe_p[k];
  return p;
}

ClosedLoopCirculation::Pressures CavityCirculationCoupling::chamber_pressures() const {
  return pressures_with(y_, t_, p_);
}

std::vector<double> CavityCirculationCoupling::advance_0d(double dt,
                                                          const std::vector<double>& fe_p) const {
  StiffOde ode(
      [&](double t, const double* y, double* d) {
        const std::vector<double> yy(y, y + ClosedLoopCirculation::kNumStates);
        loop_.rhs(y, pressures_with(yy, t, fe_p), d);
      },
      y_, t_, 1e-9, 1e-9, dt);
  ode.advance_to(t_ + dt);
  return {ode.state(), ode.state() + ode.size()};
}

void CavityCirculationCoupling::load_solid(const std::vector<double>& fe_p) {
  for (size_t k = 0; k < chambers_.size(); ++k)
    solid_.set_pressure(chambers_[k].pressure_surface, fe_p[k] * kKpaPerMmHg);
}

CavityCirculationCoupling::StepReport CavityCirculationCoupling::step(double dt, double tol,
                                                                      int max_iterations) {
  const int m = static_cast<int>(chambers_.size());
  const SolidSolver::DynamicState start = solid_.dynamic_state();
  StepReport rep;
  // R(P) = V_FE(P) - V_0D(P), each evaluation one Newmark step from the step's start, Newton
  // starting from the previous evaluation's end state.
  Eigen::VectorXd last_end;
  auto residual = [&](const std::vector<double>& p, std::vector<double>& y_end,
                      Eigen::VectorXd& r) {
    solid_.restore(start);
    load_solid(p);
    NewtonReport nr = solid_.advance(dt, last_end.size() ? &last_end : nullptr);
    if (!nr.converged && last_end.size()) { // the warm start can be worse than the step's start
      solid_.restore(start);
      nr = solid_.advance(dt);
    }
    if (!nr.converged) {
      rep.failure = "solid step: " + nr.failure;
      return false;
    }
    last_end = solid_.dynamic_state().state;
    y_end = advance_0d(dt, p);
    const std::vector<double> v = fe_volumes();
    r.resize(m);
    for (int k = 0; k < m; ++k) r[k] = v[k] - y_end[chambers_[k].chamber];
    return true;
  };
  std::vector<double> p = p_, y_end;
  Eigen::VectorXd r, r_trial;
  auto fail = [&] { // back to the step's start
    solid_.restore(start);
    load_solid(p_);
    return rep;
  };
  if (!residual(p, y_end, r)) return fail();
  if (compliance_.empty()) { // first step: finite-difference cavity compliance
    compliance_.assign(m, 0.0);
    for (int k = 0; k < m; ++k) {
      std::vector<double> q = p, y_q;
      q[k] += 0.5; // mmHg
      if (!residual(q, y_q, r_trial)) return fail();
      const std::vector<double> v = fe_volumes();
      residual(p, y_end, r); // back at p
      compliance_[k] = std::max((v[k] - fe_volumes()[k]) / 0.5, 1e-6);
    }
  }
  for (rep.iterations = 1; rep.iterations <= max_iterations; ++rep.iterations) {
    rep.volume_mismatch_mL = r.cwiseAbs().maxCoeff();
    if (rep.volume_mismatch_mL < tol) {
      rep.converged = true;
      break;
    }
    // dV_0D/dP by finite differences of the 0D step (cheap next to a solid step).
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, m);
    for (int k = 0; k < m; ++k) {
      std::vector<double> q = p;
      q[k] += 1e-3;
      const std::vector<double> yq = advance_0d(dt, q);
      for (int i = 0; i < m; ++i)
        J(i, k) = -(yq[chambers_[i].chamber] - y_end[chambers_[i].chamber]) / 1e-3;
      J(k, k) += compliance_[k];
    }
    const Eigen::VectorXd dp = -J.partialPivLu().solve(r);
    const std::vector<double> v_before = fe_volumes();
    for (int k = 0; k < m; ++k) p[k] += dp[k];
    if (!residual(p, y_end, r)) return fail();
    // Secant update of each chamber's compliance from the FE volume change.
    const std::vector<double> v_after = fe_volumes();
    for (int k = 0; k < m; ++k)
      if (std::abs(dp[k]) > 1e-6)
        compliance_[k] = std::max((v_after[k] - v_before[k]) / dp[k], 1e-6);
  }
  if (!rep.converged) {
    rep.failure = "cavity pressures did not converge (volume mismatch " +
                  std::to_string(rep.volume_mismatch_mL) + " mL)";
    return fail();
  }
  p_ = p, y_ = y_end, t_ += dt;
  return rep;
}

HemodynamicSample CavityCirculationCoupling::sample() const {
  HemodynamicSample s;
  s.t_ms = t_;
  const ClosedLoopCirculation::Pressures p = chamber_pressures();
  for (int c = 0; c < 4; ++c) s.volume_mL[c] = y_[c], s.pressure_mmHg[c] = p[c];
  s.aortic_mmHg = y_[ClosedLoopCirculation::PSysAr];
  s.pulmonary_artery_mmHg = y_[ClosedLoopCirculation::PPulAr];
  s.flows = loop_.valve_flows(y_.data(), p);
  s.atria_active = loop_.params().la.activation(t_, loop_.params().period_ms) > 0;
  return s;
}

} // namespace beatfield::mechanics

#include "mechanics/cavity_coupling.hpp"

#include "core/error.hpp"
#include "core/stiff_ode.hpp"
#include "core/stopwatch.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace beatfield::mechanics {

CavityCirculationCoupling::CavityCirculationCoupling(SolidSolver& solid,
                                                     std::vector<FeChamber> chambers,
                                                     ClosedLoopCirculation loop, double t0,
                                                     std::vector<double> initial_state)
    : solid_(solid), chambers_(std::move(chambers)), loop_(std::move(loop)), t_(t0) {
  if (chambers_.empty()) throw Error("cavity coupling: no finite-element chamber");
  set_circulation_state(initial_state.empty() ? loop_.initial_state() : std::move(initial_state));
  p_.resize(chambers_.size());
  for (size_t k = 0; k < chambers_.size(); ++k)
    p_[k] = solid_.pressure(chambers_[k].pressure_surface) / kKpaPerMmHg;
}

void CavityCirculationCoupling::set_circulation_state(std::vector<double> y) {
  if (y.size() != ClosedLoopCirculation::kNumStates)
    throw Error("cavity coupling: the circulation's state has " + std::to_string(y.size()) +
                " values, not " + std::to_string(ClosedLoopCirculation::kNumStates));
  const std::vector<double> v = fe_volumes();
  for (size_t k = 0; k < chambers_.size(); ++k) y[chambers_[k].chamber] = v[k];
  y_ = std::move(y);
}

std::vector<double> CavityCirculationCoupling::fe_volumes() const {
  const Eigen::Matrix3Xd x = solid_.current_points();
  std::vector<double> v;
  for (const FeChamber& c : chambers_) v.push_back(1e-3 * cavity_volume_mm3(c.cavity, x));
  return v;
}

void CavityCirculationCoupling::restore(const Snapshot& s) {
  solid_.restore(s.solid);
  y_ = s.y, p_ = s.p, t_ = s.t_ms;
  load_solid(p_);
}

void CavityCirculationCoupling::save_state(io::StateArrays& out, const std::string& prefix) const {
  const Snapshot s = snapshot();
  out.put(prefix + ".displacement", s.solid.state);
  out.put(prefix + ".velocity", s.solid.velocity);
  out.put(prefix + ".acceleration", s.solid.acceleration);
  out.put(prefix + ".circulation", s.y);
  out.put(prefix + ".pressures_mmHg", s.p);
  out.put(prefix + ".t_ms", s.t_ms);
}

void CavityCirculationCoupling::load_state(const io::StateArrays& in, const std::string& prefix) {
  const long n = solid_.num_dofs();
  Snapshot s;
  s.solid = {in.vector(prefix + ".displacement", n), in.vector(prefix + ".velocity", n),
             in.vector(prefix + ".acceleration", n)};
  s.y = in.get(prefix + ".circulation", static_cast<long>(y_.size()));
  s.p = in.get(prefix + ".pressures_mmHg", static_cast<long>(p_.size()));
  s.t_ms = in.scalar(prefix + ".t_ms");
  restore(s);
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

CavityCirculationCoupling::StepReport CavityCirculationCoupling::step(double dt,
                                                                      double tolerance_mL) {
  const int m = static_cast<int>(chambers_.size());
  StepReport rep;
  VolumeCoupling c;
  for (const FeChamber& ch : chambers_)
    c.surfaces.push_back(ch.pressure_surface), c.cavities.push_back(&ch.cavity);
  c.tolerance_mm3 = 1e3 * tolerance_mL;
  // The 0D volumes after the step at FE pressures p (kPa), dV/dp by finite differences of the 0D
  // step (cheap next to an assembly).
  c.target = [&](const Eigen::VectorXd& p_kPa, Eigen::VectorXd& v_mm3, Eigen::MatrixXd& dv_dp) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<double> p(m);
    for (int k = 0; k < m; ++k) p[k] = p_kPa[k] / kKpaPerMmHg;
    const std::vector<double> y = advance_0d(dt, p);
    v_mm3.resize(m), dv_dp.resize(m, m);
    for (int i = 0; i < m; ++i) v_mm3[i] = 1e3 * y[chambers_[i].chamber];
    constexpr double dp_mmHg = 1e-3;
    for (int k = 0; k < m; ++k) {
      std::vector<double> q = p;
      q[k] += dp_mmHg;
      const std::vector<double> yq = advance_0d(dt, q);
      for (int i = 0; i < m; ++i)
        dv_dp(i, k) =
            1e3 * (yq[chambers_[i].chamber] - y[chambers_[i].chamber]) / (dp_mmHg * kKpaPerMmHg);
    }
    rep.circulation_s += seconds_since(t0);
  };
  Eigen::VectorXd p(m);
  for (int k = 0; k < m; ++k) p[k] = p_[k] * kKpaPerMmHg;
  const NewtonReport nr = solid_.advance_with_volumes(dt, c, p);
  rep.iterations = nr.iterations;
  if (!nr.converged) {
    rep.failure = "solid step with the cavity pressures: " + nr.failure;
    load_solid(p_);
    return rep;
  }
  rep.converged = true;
  for (int k = 0; k < m; ++k) p_[k] = p[k] / kKpaPerMmHg;
  const auto final_0d = std::chrono::steady_clock::now();
  y_ = advance_0d(dt, p_);
  rep.circulation_s += seconds_since(final_0d);
  const std::vector<double> v = fe_volumes();
  for (int k = 0; k < m; ++k)
    rep.volume_mismatch_mL =
        std::max(rep.volume_mismatch_mL, std::abs(v[k] - y_[chambers_[k].chamber]));
  t_ += dt;
  return rep;
}

HemodynamicSample CavityCirculationCoupling::sample() const {
  HemodynamicSample s;
  s.t_ms = t_;
  const ClosedLoopCirculation::Pressures p = chamber_pressures();
  for (int c = 0; c < 4; ++c) s.volume_mL[c] = y_[c], s.pressure_mmHg[c] = p[c];
  s.aortic_mmHg = y_[ClosedLoopCirculation::PSysAr];
  s.pulmonary_artery_mmHg = y_[ClosedLoopCirculation::PPulAr];
  s.systemic_venous_mmHg = y_[ClosedLoopCirculation::PSysVen];
  s.pulmonary_venous_mmHg = y_[ClosedLoopCirculation::PPulVen];
  s.flows = loop_.valve_flows(y_.data(), p);
  s.atria_active = loop_.params().la.activation(t_, loop_.params().period_ms) > 0;
  s.ventricles_active = loop_.params().lv.activation(t_, loop_.params().period_ms) > 0;
  return s;
}

} // namespace beatfield::mechanics

#pragma once
#include <functional>
#include <memory>
#include <vector>

namespace beatfield {

// A small stiff ODE system integrated with SUNDIALS CVODE (BDF, dense Newton with a
// difference-quotient Jacobian): a single cell, a lumped circulation. The right-hand side is
// called as rhs(t, y, dydt). Errors of CVODE are thrown as Error naming the failed call.
class StiffOde {
public:
  using Rhs = std::function<void(double t, const double* y, double* dydt)>;
  StiffOde(Rhs rhs, const std::vector<double>& y0, double t0, double rtol, double atol,
           double max_step);
  ~StiffOde();
  StiffOde(const StiffOde&) = delete;
  StiffOde& operator=(const StiffOde&) = delete;

  // Integrates to t without stepping past it.
  void advance_to(double t);
  // Restarts the integrator at the current time and state: after a discontinuity of the
  // right-hand side or a change of the state through mutable_state().
  void restart();
  double time() const;
  const double* state() const;
  double* mutable_state();
  int size() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace beatfield

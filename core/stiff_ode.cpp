#include "core/stiff_ode.hpp"

#include "core/error.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <string>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace beatfield {
namespace {

void check(int flag, const char* what) {
  if (flag < 0)
    throw Error(std::string("CVODE: ") + what + " failed (flag " + std::to_string(flag) + ")");
}

} // namespace

struct StiffOde::Impl {
  Rhs rhs;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  double t = 0;
  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
  static int call(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
    static_cast<Impl*>(self)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
  }
};

StiffOde::StiffOde(Rhs rhs, const std::vector<double>& y0, double t0, double rtol, double atol,
                   double max_step)
    : impl_(std::make_unique<Impl>()) {
  Impl& c = *impl_;
  const int n = static_cast<int>(y0.size());
  c.rhs = std::move(rhs);
  c.t = t0;
  check(SUNContext_Create(nullptr, &c.ctx), "context");
  c.y = N_VNew_Serial(n, c.ctx);
  for (int k = 0; k < n; ++k) N_VGetArrayPointer(c.y)[k] = y0[k];
  c.mem = CVodeCreate(CV_BDF, c.ctx);
  check(CVodeInit(c.mem, Impl::call, t0, c.y), "init");
  check(CVodeSStolerances(c.mem, rtol, atol), "tolerances");
  check(CVodeSetUserData(c.mem, &c), "user data");
  c.A = SUNDenseMatrix(n, n, c.ctx);
  c.ls = SUNLinSol_Dense(c.y, c.A, c.ctx);
  check(CVodeSetLinearSolver(c.mem, c.ls, c.A), "linear solver");
  check(CVodeSetMaxNumSteps(c.mem, 1000000), "max steps");
  check(CVodeSetMaxStep(c.mem, max_step), "max step");
}

StiffOde::~StiffOde() = default;

void StiffOde::advance_to(double t) {
  Impl& c = *impl_;
  if (t <= c.t) return;
  check(CVodeSetStopTime(c.mem, t), "stop time");
  double reached = c.t;
  while (reached < t) check(CVode(c.mem, t, c.y, &reached, CV_NORMAL), "step");
  c.t = reached;
}

void StiffOde::restart() {
  check(CVodeReInit(impl_->mem, impl_->t, impl_->y), "reinit");
}

double StiffOde::time() const {
  return impl_->t;
}
const double* StiffOde::state() const {
  return N_VGetArrayPointer(impl_->y);
}
double* StiffOde::mutable_state() {
  return N_VGetArrayPointer(impl_->y);
}
int StiffOde::size() const {
  return static_cast<int>(N_VGetLength(impl_->y));
}

} // namespace beatfield

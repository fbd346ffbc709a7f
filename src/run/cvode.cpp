#include "run/cvode.hpp"
#include "run/singular_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <fmt/format.h>

namespace maggi::run {

namespace {

// The model's kernels with this run's parameters and inputs, counting evaluations (as
// integrate.cpp's Evaluator does for the Odeint methods).
struct CvodeUser {
  const Problem& pb;
  const Kernels<double>& k;
  std::vector<double> p, u, jac;  // jac: the emitted row-major d(xdot)/dx
  RunStats& stats;
  Stabilizer<double>& stab;
  std::vector<double> projected;  // projection workspace (n_state)
  std::string last_error;
  std::string last_nonfinite;  // the last right-hand side that was not finite at a finite state
};

int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto& c = *static_cast<CvodeUser*>(data);
  ++c.stats.rhs_evals;
  c.pb.update_inputs(t, c.u.data());
  c.k.rhs(t, N_VGetArrayPointer(y), c.p.data(), c.u.data(), N_VGetArrayPointer(ydot));
  c.stab.correct_rhs(t, N_VGetArrayPointer(y), c.u.data(), N_VGetArrayPointer(ydot));
  const double* f = N_VGetArrayPointer(ydot);
  for (sunindextype i = 0, n = N_VGetLength(ydot); i < n; ++i)
    if (!std::isfinite(f[i])) {
      // recoverable: CVODE retries with a smaller step; if it gives up, this says why
      c.last_nonfinite = nonfinite_rhs_message(c.pb, double(t), N_VGetArrayPointer(y), f);
      return 1;
    }
  return 0;
}

// SUNDIALS' dense matrices are column-major; the emitted jacobian is row-major.
int cv_jac(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* data, N_Vector, N_Vector,
           N_Vector) {
  auto& c = *static_cast<CvodeUser*>(data);
  ++c.stats.jacobian_evals;
  const sunindextype n = SUNDenseMatrix_Rows(J);
  c.pb.update_inputs(t, c.u.data());
  c.k.jacobian(t, N_VGetArrayPointer(y), c.p.data(), c.u.data(), c.jac.data());
  c.stab.correct_jacobian(t, N_VGetArrayPointer(y), c.u.data(), c.jac.data());
  for (sunindextype j = 0; j < n; ++j) {
    double* col = SUNDenseMatrix_Column(J, j);
    for (sunindextype i = 0; i < n; ++i) col[i] = c.jac[std::size_t(i * n + j)];
  }
  return 0;
}

// CVODE's projection (after the nonlinear solve, before the error test): corr = P(ycur) - ycur
// with our projection P (Gauss-Newton to rounding level, so epsProj, CVODE's tolerance for an
// iterative projection, is met whatever it is), and err projected onto the tangent space.
int cv_project(sunrealtype t, N_Vector ycur, N_Vector corr, sunrealtype /*epsProj*/, N_Vector err, void* data) {
  auto& c = *static_cast<CvodeUser*>(data);
  const double* y = N_VGetArrayPointer(ycur);
  const sunindextype n = N_VGetLength(ycur);
  std::copy(y, y + n, c.projected.begin());
  try {
    c.stab.project(t, c.projected.data());
    if (err) c.stab.project_tangent(t, c.projected.data(), N_VGetArrayPointer(err));
  } catch (const IntegrationError& e) {
    c.last_error = e.what();
    return 1;  // recoverable: CVODE retries with a smaller step
  }
  double* d = N_VGetArrayPointer(corr);
  for (sunindextype i = 0; i < n; ++i) d[i] = c.projected[std::size_t(i)] - y[i];
  return 0;
}

void cv_error(int /*code*/, const char* /*module*/, const char* /*function*/, char* msg, void* data) {
  static_cast<CvodeUser*>(data)->last_error = msg ? msg : "";
}

// Owners of the SUNDIALS objects (freed in reverse order of creation).
struct Sundials {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  ~Sundials() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void check(int flag, const char* call) {
  if (flag < 0) throw IntegrationError(fmt::format("CVODE setup failed: {} returned {}", call, flag), 0);
}

}  // namespace

void integrate_cvode(const Problem& pb, const RunSettings& rs, Trajectory<double>& out, RunStats& stats,
                     Stabilizer<double>& stab) {
  const bool bdf = rs.method == Method::cvode_bdf;  // else Adams-Moulton, orders 1..12
  const int n = pb.model->n_state;
  const std::vector<double>& times = pb.times;
  if (rs.step > 0) throw IntegrationError(fmt::format("{} has no fixed-step mode", name_of(rs.method)), pb.t0());

  if (stab.projection() && !bdf)
    throw IntegrationError("cvode_adams cannot project onto the constraint manifold: SUNDIALS 6.4's projection "
                           "(CVodeSetProjFn) supports BDF only; use cvode_bdf, an Odeint method, or "
                           "stabilization: baumgarte",
                           pb.t0());
  CvodeUser user{pb, pb.model->kernels<double>(), pb.p, pb.u, std::vector<double>(std::size_t(n) * std::size_t(n)),
                 stats, stab, std::vector<double>(std::size_t(n)), {}, {}};
  Sundials s;
  check(SUNContext_Create(nullptr, &s.ctx), "SUNContext_Create");
  s.y = N_VNew_Serial(n, s.ctx);
  if (!s.y) throw IntegrationError("CVODE: N_VNew_Serial failed", pb.t0());
  double* y = N_VGetArrayPointer(s.y);
  for (int i = 0; i < n; ++i) y[i] = pb.x0[std::size_t(i)];

  s.mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, s.ctx);
  if (!s.mem) throw IntegrationError("CVODE: CVodeCreate failed", pb.t0());
  check(CVodeSetErrHandlerFn(s.mem, cv_error, &user), "CVodeSetErrHandlerFn");
  check(CVodeInit(s.mem, cv_rhs, times.front(), s.y), "CVodeInit");
  check(CVodeSetUserData(s.mem, &user), "CVodeSetUserData");
  check(CVodeSStolerances(s.mem, rs.rtol, rs.atol), "CVodeSStolerances");
  check(CVodeSetMaxNumSteps(s.mem, rs.max_steps), "CVodeSetMaxNumSteps");
  if (rs.max_step > 0) check(CVodeSetMaxStep(s.mem, rs.max_step), "CVodeSetMaxStep");
  check(CVodeSetStopTime(s.mem, times.back()), "CVodeSetStopTime");
  // Newton iteration with a dense LU of I - gamma J, J the emitted analytic jacobian, for both
  // families. For Adams this needs fewer right-hand sides than fixed-point iteration on the free
  // sled (measured at max error 1e-12: 552 rhs + 8 jacobians vs 1151 rhs): a Newton iterate
  // converges in one or two rhs, CVODE keeps J for up to 20 steps, and the jacobian's own
  // evaluations are counted apart (jacobian_evals).
  s.A = SUNDenseMatrix(n, n, s.ctx);
  s.ls = SUNLinSol_Dense(s.y, s.A, s.ctx);
  if (!s.A || !s.ls) throw IntegrationError("CVODE: dense matrix or solver allocation failed", pb.t0());
  check(CVodeSetLinearSolver(s.mem, s.ls, s.A), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(s.mem, cv_jac), "CVodeSetJacFn");
  if (stab.projection()) check(CVodeSetProjFn(s.mem, cv_project), "CVodeSetProjFn");

  out.n_state = n;
  out.t.resize(times.size());
  out.x.resize(times.size() * std::size_t(n));
  SingularSetMonitor<double> singular(pb);
  const auto record = [&](std::size_t k, double t) {
    double* r = out.row(k);
    for (int i = 0; i < n; ++i) {
      r[i] = y[i];
      if (!std::isfinite(r[i]))
        throw IntegrationError(fmt::format("the solution is no longer finite at t = {:.6g} "
                                           "(unstable step size or a singular model)", t),
                               t);
    }
    // CVODE's interpolant between projected steps is only as close to the manifold as its error
    if (stab.projection()) stab.project(t, r);
    singular.check(t, r);
    out.t[k] = t;  // last: set once the row passed every check (integrate keeps those on failure)
    if (rs.progress) rs.progress(t);
  };
  record(0, times.front());
  long steps = 0;
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (!rs.dense) check(CVodeSetStopTime(s.mem, times[k]), "CVodeSetStopTime");
    // CVODE's mxstep counts the steps of one call (to the next output): what is left of the run's
    // limit, so that max_steps bounds the whole run as it does for the other methods
    check(CVodeSetMaxNumSteps(s.mem, std::max(1L, rs.max_steps - steps)), "CVodeSetMaxNumSteps");
    double t = times[k - 1];
    const int flag = CVode(s.mem, times[k], s.y, &t, CV_NORMAL);
    CVodeGetNumSteps(s.mem, &steps);
    if (flag == CV_TOO_MUCH_WORK || steps > rs.max_steps)
      throw IntegrationError(
          fmt::format("step limit ({}) reached at t = {:.6g}; {}{}", rs.max_steps, t,
                      bdf ? "cvode_bdf is already an implicit method: the equations may be singular or not finite "
                            "near there, or max_steps too small"
                          : "the problem may be stiff (try cvode_bdf or rosenbrock4) or max_steps too small",
                      user.last_nonfinite.empty() ? "" : "; last " + user.last_nonfinite),
          t);
    if (flag < 0) {
      const std::unique_ptr<char, void (*)(void*)> name(CVodeGetReturnFlagName(flag), std::free);
      throw IntegrationError(fmt::format("{} failed at t = {:.6g} ({}): {}{}", name_of(rs.method), t,
                                         name ? name.get() : "?", user.last_error,
                                         user.last_nonfinite.empty() ? "" : "; last " + user.last_nonfinite),
                             t);
    }
    record(k, times[k]);
  }
  long err_fails = 0, conv_fails = 0;
  CVodeGetNumErrTestFails(s.mem, &err_fails);
  CVodeGetNumNonlinSolvConvFails(s.mem, &conv_fails);
  stats.steps += steps;
  stats.rejected = std::max(0L, stats.rejected) + err_fails + conv_fails;
}

}  // namespace maggi::run

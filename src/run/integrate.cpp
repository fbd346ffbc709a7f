#include "run/integrate.hpp"
#include "run/cvode.hpp"
#include "run/detail/hermite.hpp"
#include "run/singular_monitor.hpp"
#include "run/stabilization.hpp"

#ifndef BOOST_UBLAS_NDEBUG
#define BOOST_UBLAS_NDEBUG 1
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_controller.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_dense_output.hpp>
#include <fmt/format.h>

namespace maggi::run {

std::string describe(const RunSettings& rs) {
  if (rs.step > 0) return fmt::format("{}, fixed step <= {:g}", name_of(rs.method), rs.step);
  const char* how = rs.method == Method::rkf78 ? "steps onto each output time" : "dense output";
  return fmt::format("{}, rtol {:g}, atol {:g}{} ({})", name_of(rs.method), rs.rtol, rs.atol,
                     rs.max_step > 0 ? fmt::format(", max step {:g}", rs.max_step) : std::string(), how);
}

namespace {
template <class S>
S max_step_of(const RunSettings& rs, const std::vector<S>& times) {
  if (rs.max_step > 0) return S(rs.max_step);
  S h = 0;
  if (rs.free_steps && rs.method == Method::rkf78 && !(rs.step > 0))
    for (std::size_t k = 1; k < times.size(); ++k) h = std::max(h, times[k] - times[k - 1]);
  return h;
}
}  // namespace

double max_step_for(const RunSettings& rs, const std::vector<double>& times) {
  return max_step_of(rs, times);
}

namespace odeint = boost::numeric::odeint;
namespace ublas = boost::numeric::ublas;

namespace {

// The model's kernels with this run's parameters and inputs, counting evaluations; with
// Baumgarte stabilization the rhs and its Jacobian carry the stabilizing terms.
template <class S> struct Evaluator {
  const Problem& pb;
  const Kernels<S>& k;
  std::vector<S> p, u;
  std::vector<S> fa, fb;  // workspace for df/dt
  RunStats& stats;
  Stabilizer<S>& stab;

  Evaluator(const Problem& problem, RunStats& s, Stabilizer<S>& st)
      : pb(problem), k(problem.model->kernels<S>()), p(problem.p.begin(), problem.p.end()),
        u(problem.u.begin(), problem.u.end()), fa(std::size_t(problem.model->n_state)),
        fb(fa.size()), stats(s), stab(st) {}

  void f(S t, const S* x, S* xdot) {
    ++stats.rhs_evals;
    pb.update_inputs(t, u.data());
    k.rhs(t, x, p.data(), u.data(), xdot);
    for (int i = 0; i < pb.model->n_state; ++i)
      if (!std::isfinite(xdot[i])) {
        const std::string why = nonfinite_rhs_message(pb, t, x, xdot);
        if (!why.empty()) throw IntegrationError(why, double(t));
        break;
      }
    stab.correct_rhs(t, x, u.data(), xdot);
  }
  // J = d(xdot)/dx (row-major, the emitted analytic Jacobian); dfdt by central differences
  // unless the problem is autonomous
  void jac(S t, const S* x, S* J, S* dfdt) {
    ++stats.jacobian_evals;
    const int n = pb.model->n_state;
    pb.update_inputs(t, u.data());
    k.jacobian(t, x, p.data(), u.data(), J);
    stab.correct_jacobian(t, x, u.data(), J);
    if (pb.autonomous) {
      std::fill(dfdt, dfdt + n, S(0));
      return;
    }
    const S h = std::cbrt(std::numeric_limits<S>::epsilon()) * std::max(S(1), std::abs(t));
    f(t + h, x, fa.data());
    f(t - h, x, fb.data());
    for (int i = 0; i < n; ++i) dfdt[i] = (fa[std::size_t(i)] - fb[std::size_t(i)]) / (2 * h);
  }
};

template <class S, class State> struct OdeSystem {
  Evaluator<S>* e;
  void operator()(const State& x, State& dxdt, S t) const { e->f(t, &x[0], &dxdt[0]); }
};

template <class S> struct OdeJacobian {
  Evaluator<S>* e;
  void operator()(const ublas::vector<S>& x, ublas::matrix<S>& J, const S& t,
                  ublas::vector<S>& dfdt) const {
    // ublas::matrix is row-major with contiguous storage
    e->jac(t, &x[0], &J.data()[0], &dfdt[0]);
  }
};

// Records states on the grid, reports progress, stops on non-finite values and at the
// formulation's singular set.
template <class S> struct Recorder {
  Trajectory<S>& out;
  const RunSettings& rs;
  SingularSetMonitor<S> singular;
  std::size_t k = 0;
  template <class State> void operator()(const State& x, S t) {
    S* r = out.row(k);
    for (int i = 0; i < out.n_state; ++i) {
      r[i] = x[std::size_t(i)];
      if (!std::isfinite(r[i]))
        throw IntegrationError(fmt::format("the solution is no longer finite at t = {:.6g} "
                                           "(unstable step size or a singular model)", double(t)),
                               double(t));
    }
    singular.check(t, r);
    out.t[k] = t;  // last: a row whose time is set passed every check (integrate keeps those on failure)
    ++k;
    if (rs.progress) rs.progress(double(t));
  }
};

template <class S> S time_tolerance(S t) {
  return 64 * std::numeric_limits<S>::epsilon() * std::max(S(1), std::abs(t));
}

void check_steps(long steps, const RunSettings& rs, double t) {
  if (steps > rs.max_steps)
    throw IntegrationError(fmt::format("step limit ({}) reached at t = {:.6g}; the problem may be "
                                       "stiff (try rosenbrock4) or max_steps too small",
                                       rs.max_steps, t),
                           t);
}

// Hairer, Norsett & Wanner I, Sec. II.4: a first step from the scale of x0, f0 and f'.
template <class S, class State, class Sys>
S initial_step(Sys& sys, const State& x0, S t0, S t_end, const RunSettings& rs) {
  const std::size_t n = x0.size();
  State f0 = x0, x1 = x0, f1 = x0;
  sys(x0, f0, t0);
  S d0 = 0, d1 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const S sc = S(rs.atol) + S(rs.rtol) * std::abs(x0[i]);
    d0 += (x0[i] / sc) * (x0[i] / sc);
    d1 += (f0[i] / sc) * (f0[i] / sc);
  }
  d0 = std::sqrt(d0 / S(n)), d1 = std::sqrt(d1 / S(n));
  const S h0 = (d0 < S(1e-5) || d1 < S(1e-5)) ? S(1e-6) : S(0.01) * d0 / d1;
  for (std::size_t i = 0; i < n; ++i) x1[i] = x0[i] + h0 * f0[i];
  sys(x1, f1, t0 + h0);
  S d2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const S sc = S(rs.atol) + S(rs.rtol) * std::abs(x0[i]);
    d2 += ((f1[i] - f0[i]) / sc) * ((f1[i] - f0[i]) / sc);
  }
  d2 = std::sqrt(d2 / S(n)) / h0;
  const S dm = std::max(d1, d2);
  const S h1 = dm <= S(1e-15) ? std::max(S(1e-6), h0 * S(1e-3))
                              : std::pow(S(0.01) / dm, S(1) / S((order_of(rs.method) ? order_of(rs.method) : 8) + 1));
  return std::min({S(100) * h0, h1, t_end - t0});
}

// Fixed steps: each output interval cut into equal steps no longer than rs.step; with projection,
// each step's end state is projected onto the constraint manifold (a one-step method needs no
// restart after it).
template <class S, class Stepper, class Sys, class State>
void run_fixed(Stepper& st, Sys sys, State& x, const std::vector<S>& times, Recorder<S>& rec,
               RunStats& stats, const RunSettings& rs, Stabilizer<S>& stab) {
  rec(x, times[0]);
  for (std::size_t k = 1; k < times.size(); ++k) {
    const S a = times[k - 1], len = times[k] - a;
    // The step count as a double first: len / step may exceed any integer (step: 1e-300), and
    // converting such a value would be undefined; past the step limit the run stops here.
    const double steps_here = std::max(1.0, std::ceil(double(len / S(rs.step)) - 1e-9));
    if (!(steps_here <= double(rs.max_steps - stats.steps)))
      throw IntegrationError(fmt::format("step limit ({}) reached at t = {:.6g}: step {:g} needs {:.3g} steps over "
                                         "this output interval",
                                         rs.max_steps, double(a), rs.step, steps_here),
                             double(a));
    const long n = long(steps_here);
    const S h = len / S(n);
    for (long j = 0; j < n; ++j) {
      st.do_step(sys, x, a + S(j) * h, h);
      if (stab.projection()) stab.project(j + 1 == n ? times[k] : a + S(j + 1) * h, &x[0]);
      check_steps(++stats.steps, rs, double(a + S(j) * h));
    }
    rec(x, times[k]);
  }
}

// Error-controlled steps that land on every output time. With projection each accepted step is
// projected; `restart` then drops what the stepper carries over from the unprojected state (the
// FSAL derivative of controlled dopri5; the others recompute theirs in every try_step).
struct NoRestart {
  void operator()() const {}
};
template <class S, class Stepper, class Sys, class State, class Restart = NoRestart>
void run_controlled(Stepper& st, Sys sys, State& x, const std::vector<S>& times, Recorder<S>& rec,
                    RunStats& stats, const RunSettings& rs, S dt, Stabilizer<S>& stab,
                    Restart restart = {}) {
  stats.rejected = 0;
  S t = times[0];
  rec(x, t);
  for (std::size_t k = 1; k < times.size(); ++k) {
    const S t_next = times[k];
    while (t_next - t > time_tolerance(t_next)) {
      const bool cut = dt >= t_next - t;
      S h = cut ? t_next - t : dt;
      if (st.try_step(sys, x, t, h) == odeint::success) {
        ++stats.steps;
        if (stab.projection() && stab.project(t, &x[0])) restart();
        dt = cut ? std::max(dt, h) : h;
        check_steps(stats.steps, rs, double(t));
      } else {
        ++stats.rejected;
        dt = h;
        if (dt < time_tolerance(t))
          throw IntegrationError(fmt::format("step size underflow at t = {:.6g}", double(t)), double(t));
      }
    }
    t = t_next;
    rec(x, t);
  }
}

// Dense output: free steps, states interpolated at the output times; the last step ends on t_end.
// With projection: the outputs interpolated inside a step are projected (the interpolant is only
// as close to the manifold as its own error), then the step's end state is, and the stepper is
// re-initialized from it when that moved it (its interpolation data and FSAL derivative belong to
// the unprojected state).
template <class S, class Stepper, class Sys, class State>
void run_dense(Stepper& st, Sys sys, State& x, const std::vector<S>& times, Recorder<S>& rec,
               RunStats& stats, const RunSettings& rs, S dt, Stabilizer<S>& stab) {
  const S t_last = times.back();
  st.initialize(x, times[0], dt);
  rec(x, times[0]);
  std::size_t k = 1;
  while (k < times.size()) {
    if (st.current_time() + st.current_time_step() > t_last)
      st.initialize(st.current_state(), st.current_time(), t_last - st.current_time());
    st.do_step(sys);
    ++stats.steps;
    check_steps(stats.steps, rs, double(st.current_time()));
    if (st.current_time_step() < time_tolerance(st.current_time()))
      throw IntegrationError(fmt::format("step size underflow at t = {:.6g}", double(st.current_time())),
                             double(st.current_time()));
    while (k < times.size() && times[k] <= st.current_time() + time_tolerance(times[k])) {
      st.calc_state(times[k], x);
      if (stab.projection()) stab.project(times[k], &x[0]);
      rec(x, times[k]);
      ++k;
    }
    if (k < times.size() && stab.projection()) {
      std::copy(st.current_state().begin(), st.current_state().end(), x.begin());
      if (stab.project(st.current_time(), &x[0])) st.initialize(x, st.current_time(), st.current_time_step());
    }
  }
}

// Free steps (RunSettings::free_steps): `step` advances (t, x) by one accepted step and leaves
// dxdt = f(t, x) at the new node; the outputs are the Hermite interpolant through the last m
// nodes (detail/hermite.hpp), taken once the interval holding them is central in the window.
// With projection each node is projected (and f recomputed there) and so are the outputs.
template <class S, class Sys, class State, class Step>
void run_free(Sys sys, State& x, const std::vector<S>& times, Recorder<S>& rec, const RunSettings& rs,
              Stabilizer<S>& stab, Step step) {
  detail::HermiteWindow<S> win(detail::hermite_nodes(order_of(rs.method)), int(x.size()));
  State dxdt = x, y = x;
  S t = times.front();
  const S t_end = times.back();
  rec(x, t);
  sys(x, dxdt, t);
  win.add(t, &x[0], &dxdt[0]);
  std::size_t k = 1;
  const auto emit = [&](bool finished) {
    const S until = win.ready_until(finished);
    for (; k < times.size() && times[k] <= until + time_tolerance(times[k]); ++k) {
      if (finished && k + 1 == times.size()) {
        rec(x, times[k]);  // t_end is the last node
        continue;
      }
      win.evaluate(times[k], &y[0]);
      if (stab.projection()) stab.project(times[k], &y[0]);
      rec(y, times[k]);
    }
  };
  while (t_end - t > time_tolerance(t_end)) {
    step(x, dxdt, t);
    if (stab.projection() && stab.project(t, &x[0])) sys(x, dxdt, t);
    win.add(t, &x[0], &dxdt[0]);
    emit(false);
  }
  emit(true);
}

// Fixed free steps: N equal steps of at most rs.step over [t0, t_end]; `fsal` steppers update
// dxdt themselves.
template <bool fsal, class S, class Stepper, class Sys, class State>
void run_free_fixed(Stepper& st, Sys sys, State& x, const std::vector<S>& times, Recorder<S>& rec,
                    RunStats& stats, const RunSettings& rs, Stabilizer<S>& stab) {
  const S t0 = times.front(), len = times.back() - t0;
  const long n = std::max(1L, long(std::ceil(double(len / S(rs.step)) - 1e-9)));
  const S h = len / S(n);
  long j = 0;
  run_free(sys, x, times, rec, rs, stab, [&](State& xs, State& dxdt, S& t) {
    st.do_step(sys, xs, dxdt, t, h);
    t = ++j == n ? times.back() : t0 + S(j) * h;
    if (!fsal) sys(xs, dxdt, t);
    ++stats.steps;
    check_steps(stats.steps, rs, double(t));
  });
}

// Error-controlled free steps (rkf78): the derivative at the node is the one try_step starts from.
template <class S, class Stepper, class Sys, class State>
void run_free_controlled(Stepper& st, Sys sys, State& x, const std::vector<S>& times, Recorder<S>& rec,
                         RunStats& stats, const RunSettings& rs, S dt, Stabilizer<S>& stab) {
  stats.rejected = 0;
  const S t_end = times.back();
  run_free(sys, x, times, rec, rs, stab, [&](State& xs, State& dxdt, S& t) {
    for (;;) {
      const bool cut = dt >= t_end - t;
      S h = cut ? t_end - t : dt;
      if (st.try_step(sys, xs, dxdt, t, h) == odeint::success) {
        ++stats.steps;
        if (cut) t = t_end;
        dt = cut ? std::max(dt, h) : h;
        check_steps(stats.steps, rs, double(t));
        break;
      }
      ++stats.rejected;
      dt = h;
      if (dt < time_tolerance(t))
        throw IntegrationError(fmt::format("step size underflow at t = {:.6g}", double(t)), double(t));
    }
    sys(xs, dxdt, t);
  });
}

template <class S, class State>
void explicit_method(Evaluator<S>& ev, const RunSettings& rs, State& x, const std::vector<S>& times,
                     Recorder<S>& rec, RunStats& stats) {
  Stabilizer<S>& stab = ev.stab;
  using Sys = OdeSystem<S, State>;
  Sys sys{&ev};
  // H: Odeint's max_dt (0: none); the first step is cut to it too, so no try is refused for length
  const S H = max_step_of(rs, times);
  const auto dt0 = [&] {
    const S h = initial_step<S>(sys, x, times.front(), times.back(), rs);
    return H > 0 ? std::min(h, H) : h;
  };
  const S atol = S(rs.atol), rtol = S(rs.rtol);
  switch (rs.method) {
    case Method::rk4: {
      odeint::runge_kutta4<State, S, State, S> st;
      if (rs.free_steps)
        run_free_fixed<false>(st, sys, x, times, rec, stats, rs, stab);
      else
        run_fixed(st, sys, x, times, rec, stats, rs, stab);
      return;
    }
    case Method::dopri5: {
      using Dopri = odeint::runge_kutta_dopri5<State, S, State, S>;
      if (rs.step > 0 && rs.free_steps) {
        Dopri st;
        run_free_fixed<true>(st, sys, x, times, rec, stats, rs, stab);
      } else if (rs.step > 0) {
        Dopri st;
        run_fixed(st, sys, x, times, rec, stats, rs, stab);
      } else if (rs.dense || rs.free_steps) {
        auto st = odeint::make_dense_output(atol, rtol, H, Dopri());
        run_dense(st, sys, x, times, rec, stats, rs, dt0(), stab);
      } else {
        auto st = odeint::make_controlled(atol, rtol, H, Dopri());
        run_controlled(st, sys, x, times, rec, stats, rs, dt0(), stab, [&st] { st.reset(); });
      }
      return;
    }
    case Method::rkf78: {
      using Rkf = odeint::runge_kutta_fehlberg78<State, S, State, S>;
      if (rs.step > 0 && rs.free_steps) {
        Rkf st;
        run_free_fixed<false>(st, sys, x, times, rec, stats, rs, stab);
      } else if (rs.step > 0) {
        Rkf st;
        run_fixed(st, sys, x, times, rec, stats, rs, stab);
      } else if (rs.free_steps) {
        auto st = odeint::make_controlled(atol, rtol, H, Rkf());
        run_free_controlled(st, sys, x, times, rec, stats, rs, dt0(), stab);
      } else {
        auto st = odeint::make_controlled(atol, rtol, H, Rkf());
        run_controlled(st, sys, x, times, rec, stats, rs, dt0(), stab);
      }
      return;
    }
    case Method::bulirsch_stoer: {
      if (rs.step > 0) throw IntegrationError("bulirsch_stoer has no fixed-step mode", double(times.front()));
      if (rs.dense || rs.free_steps) {
        // control_interpolation: the error of the dense-output polynomial is controlled too
        odeint::bulirsch_stoer_dense_out<State, S, State, S> st(atol, rtol, S(1), S(1), H, true);
        run_dense(st, sys, x, times, rec, stats, rs, dt0(), stab);
      } else {
        odeint::bulirsch_stoer<State, S, State, S> st(atol, rtol, S(1), S(1), H);
        run_controlled(st, sys, x, times, rec, stats, rs, dt0(), stab);
      }
      return;
    }
    case Method::rosenbrock4:
    case Method::cvode_adams:
    case Method::cvode_bdf: break;
  }
}

template <class S>
void rosenbrock_method(Evaluator<S>& ev, const RunSettings& rs, ublas::vector<S>& x,
                       const std::vector<S>& times, Recorder<S>& rec, RunStats& stats) {
  using State = ublas::vector<S>;
  Stabilizer<S>& stab = ev.stab;
  OdeSystem<S, State> sys{&ev};
  auto system = std::make_pair(sys, OdeJacobian<S>{&ev});
  const S atol = S(rs.atol), rtol = S(rs.rtol);
  using Ros = odeint::rosenbrock4<S>;
  if (rs.step > 0) {
    Ros st;
    run_fixed(st, system, x, times, rec, stats, rs, stab);
    return;
  }
  const S H = max_step_of(rs, times);
  const S dt = H > 0 ? std::min(initial_step<S>(sys, x, times.front(), times.back(), rs), H)
                     : initial_step<S>(sys, x, times.front(), times.back(), rs);
  if (rs.dense || rs.free_steps) {
    odeint::rosenbrock4_dense_output<odeint::rosenbrock4_controller<Ros>> st(
        odeint::rosenbrock4_controller<Ros>(atol, rtol, H));
    run_dense(st, system, x, times, rec, stats, rs, dt, stab);
  } else {
    odeint::rosenbrock4_controller<Ros> st(atol, rtol, H);
    run_controlled(st, system, x, times, rec, stats, rs, dt, stab);
  }
}

}  // namespace

template <class S>
RunStats integrate(const Problem& pb, const RunSettings& rs, Trajectory<S>& out) {
  const int n = pb.model->n_state;
  const std::size_t nt = pb.times.size();
  out.n_state = n;
  // NaN marks a row not (yet) recorded: on failure the rows up to it are kept, the rest cut off
  out.t.assign(nt, std::numeric_limits<S>::quiet_NaN());
  out.x.resize(nt * std::size_t(n));
  // the grid and the initial state in S (the double values, so both precisions solve one problem)
  std::vector<S> times(pb.times.begin(), pb.times.end());
  RunStats stats;
  Stabilizer<S> stab(pb, rs);
  Evaluator<S> ev(pb, stats, stab);
  Recorder<S> rec{out, rs, SingularSetMonitor<S>(pb)};
  if (rs.method == Method::rk4 && !(rs.step > 0))
    throw IntegrationError("rk4 needs a fixed step size", pb.t0());

  const auto start = std::chrono::steady_clock::now();
  try {
    if (is_cvode(rs.method)) {
      if constexpr (std::is_same_v<S, double>)
        integrate_cvode(pb, rs, out, stats, stab);
      else
        throw IntegrationError(fmt::format("{} runs in double only (SUNDIALS' realtype)", name_of(rs.method)),
                               pb.t0());
    } else if (rs.method == Method::rosenbrock4) {
      ublas::vector<S> x(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) x[std::size_t(i)] = S(pb.x0[std::size_t(i)]);
      rosenbrock_method(ev, rs, x, times, rec, stats);
    } else {
      std::vector<S> x(pb.x0.begin(), pb.x0.end());
      explicit_method(ev, rs, x, times, rec, stats);
    }
  } catch (const IntegrationError&) {
    std::size_t kept = 0;
    while (kept < out.t.size() && !std::isnan(out.t[kept])) ++kept;
    out.t.resize(kept);
    out.x.resize(kept * std::size_t(n));
    throw;
  }
  stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stab.baumgarte()) stats.baumgarte_alpha = stab.alpha();
  stats.projections = stab.projections(), stats.projection_iterations = stab.iterations();
  return stats;
}

template RunStats integrate<double>(const Problem&, const RunSettings&, Trajectory<double>&);
template RunStats integrate<long double>(const Problem&, const RunSettings&,
                                         Trajectory<long double>&);

}  // namespace maggi::run

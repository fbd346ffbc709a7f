// Drift control (issue 6): Baumgarte stabilization of the right-hand side and projection onto
// the constraint manifold after each accepted step, for both state layouts:
//   maggi / hadamard: x = [q, speeds], q' = kinematics(x). The velocity constraints hold by
//     construction (q' is built from the independent speeds), so only the holonomic rows
//     f(q, t) = 0 drift, at position level.
//   null_space: x = [q, q'], q'' from the acceleration-level constraints a q'' + (a q' + a_t)' = 0.
//     Both the positions (f) and the velocities (r = a q' + a_t, every row) drift.
// Notation: a = constraint_matrix (m x n), F = its holonomic rows (df/dq), f = position_residuals,
// B^+ = B^T (B B^T)^-1 the minimum-norm right inverse of a full-row-rank B.
//
// Header only and C++17 (integrate.cpp is compiled as C++17 for uBLAS); one workspace per run,
// nothing allocated per call.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "run/integrate.hpp"

namespace maggi::run {

// The Baumgarte gain alpha (1/time) of a run: the scene's `alpha` if given, else
//   alpha = 1 / (2 dt),  dt = max(output interval, fixed step)
// (the fixed steps divide each output interval, so dt is the output interval unless a step is
// longer). The stabilized constraint dynamics are f' = -alpha f (maggi layout) or
// f'' + 2 alpha f' + alpha^2 f = 0 (null space: a double eigenvalue -alpha, critically damped).
// Two limits bound alpha:
//  - stability: the eigenvalue -alpha needs h alpha inside the method's real stability interval
//    (rk4 [-2.79, 0], dopri5 [-3.31, 0]); h <= dt gives h alpha <= 1/2, well inside, and resolved
//    (rk4's amplification at -0.5 is 0.6068 vs exp(-0.5) = 0.6065);
//  - accuracy, the tighter one: the stage states of a step leave the manifold by O(h^2 |q'|^2 f'')
//    (the curvature of f), which the correction multiplies by alpha^2 (null space) or alpha, so the
//    truncation error grows with alpha. Measured on the null-space pendulum, rk4 at h = T/400 over
//    50 periods: alpha = 1/(2h) = 93.5 leaves |r| = 3.6e-4, worse than no stabilization (3.2e-6);
//    alpha = 1, 1.87 (this rule), 5, 20 give 1.5e-8, 9.8e-9, 3.8e-8, 2.8e-6 (position 2.8e-8, 7.0e-9,
//    7.6e-9, 8.0e-8; free 1.7e-4).
// So alpha belongs to the time scale of the motion, not to the step: the output interval is the
// scale the user resolves (T/8 for the pendulum scenes: alpha = 1.87 /s, about 0.6 of the pendulum's
// 2.9 rad/s). With outputs much denser than the motion needs, set alpha (e.g. the inverse of the
// shortest physical period).
inline double baumgarte_gain(const Problem& pb, const RunSettings& rs) {
  if (rs.baumgarte_alpha > 0) return rs.baumgarte_alpha;
  const double dt_out = pb.times.size() > 1 ? pb.times[1] - pb.times[0] : pb.t_end() - pb.t0();
  const double dt = std::max(dt_out, rs.step);
  return dt > 0 ? 0.5 / dt : 0;
}

inline const char* gain_rule(const RunSettings& rs) {
  return rs.baumgarte_alpha > 0 ? "the scene's alpha" : "1/(2 dt), dt the output interval";
}

template <class S> class Stabilizer {
 public:
  Stabilizer(const Problem& pb, const RunSettings& rs)
      : pb_(pb), k_(pb.model->kernels<S>()), method_(rs.stabilization),
        n_(pb.model->n_coordinates), m_(pb.model->n_constraints), nh_(pb.model->n_holonomic),
        null_space_(pb.model->formulation_kind == "null_space"), p_(pb.p.begin(), pb.p.end()),
        u_(pb.u.begin(), pb.u.end()) {
    if (method_ == Stabilization::none) return;
    // what there is to correct: holonomic rows (positions), and in the null space every row's velocity
    active_ = nh_ > 0 || (null_space_ && m_ > 0);
    if (!active_) return;
    if (!k_.constraint_matrix || (nh_ > 0 && !k_.position_residuals))
      throw IntegrationError(fmt::format("stabilization needs the header's constraint_matrix and position_residuals "
                                         "(model '{}' has none: a hand-written header?)",
                                         pb.model->name),
                             pb.t0());
    alpha_ = S(baumgarte_gain(pb, rs));
    const std::size_t n = std::size_t(n_), m = std::size_t(std::max(m_, 1));
    a_.resize(m * n), b_.resize(m * n), f_.resize(m), r_.resize(m), rhs_.resize(m), y_.resize(m);
    g_.resize(m * m), dq_.resize(n), col_.resize(m);
    const std::size_t ns = std::size_t(pb.model->n_state);
    xs_.resize(ns), cp_.resize(ns), cm_.resize(ns);
  }

  bool active() const { return active_; }
  bool baumgarte() const { return active_ && method_ == Stabilization::baumgarte; }
  bool projection() const { return active_ && method_ == Stabilization::projection; }
  double alpha() const { return double(alpha_); }
  long projections() const { return projections_; }
  long iterations() const { return iterations_; }

  // Baumgarte: adds the stabilizing terms to xdot = rhs(t, x) (u: the inputs at t).
  //   maggi layout: q' += -alpha F^+ f. Then f' = F q' + f_t = (0 by construction) - alpha F F^+ f
  //     = -alpha f; the speeds' equations are untouched (the constraint rows are not theirs).
  //   null space:   q'' += -a^+ (2 alpha r + alpha^2 f~), f~ = f on the holonomic rows, 0 elsewhere.
  //     The unstabilized q'' gives r' = 0 exactly (it solves a q'' = -(a' q' + a_t')), so now
  //     r' = -2 alpha r - alpha^2 f~: a holonomic row (r = f') obeys f'' + 2 alpha f' + alpha^2 f = 0,
  //     critically damped; a velocity-form row obeys r' = -2 alpha r. The correction lies in the
  //     row space of a, so the null-space component of q'' (the dynamics proper) is unchanged.
  void correct_rhs(S t, const S* x, const S* u, S* xdot) {
    if (!baumgarte()) return;
    k_.constraint_matrix(t, x, p_.data(), u, a_.data());
    if (nh_ > 0) k_.position_residuals(t, x, p_.data(), u, f_.data());
    if (!null_space_) {
      gather_holonomic_rows();
      factor(b_.data(), nh_, t);
      for (int j = 0; j < nh_; ++j) rhs_[std::size_t(j)] = alpha_ * f_[std::size_t(j)];
      solve(b_.data(), nh_, rhs_.data(), dq_.data());
      for (int i = 0; i < n_; ++i) xdot[i] -= dq_[std::size_t(i)];
      return;
    }
    k_.constraint_residuals(t, x, p_.data(), u, r_.data());
    for (int j = 0; j < m_; ++j) rhs_[std::size_t(j)] = 2 * alpha_ * r_[std::size_t(j)];
    for (int j = 0; j < nh_; ++j) rhs_[std::size_t(row(j))] += alpha_ * alpha_ * f_[std::size_t(j)];
    factor(a_.data(), m_, t);
    solve(a_.data(), m_, rhs_.data(), dq_.data());
    for (int i = 0; i < n_; ++i) xdot[n_ + i] -= dq_[std::size_t(i)];
  }

  // The Baumgarte terms' Jacobian for the implicit methods (rosenbrock4, CVODE's Newton), added
  // to the emitted one: central differences of the correction alone, column by column (2 n_state
  // evaluations of a, f, r, no rhs). Not analytic because the terms' exact derivative needs da/dq
  // (null space: d r/dq = (da/dq) q'), which the kernels do not give. A Jacobian without the
  // correction's terms costs rosenbrock4 its order: on the null-space pendulum over 50 periods at
  // rtol 1e-8 it took 80 509 steps with the emitted Jacobian alone, 2.7 M with the analytic terms
  // but not that one, 23 000 with these differences (21 415 unstabilized). Step
  // cbrt(eps) max(1, |x_j|): truncation and rounding errors of the central difference balance there.
  void correct_jacobian(S t, const S* x, const S* u, S* J) {
    if (!baumgarte()) return;
    const int ns = pb_.model->n_state;
    std::copy_n(x, ns, xs_.data());
    for (int j = 0; j < ns; ++j) {
      const S xj = xs_[std::size_t(j)];
      const S h = std::cbrt(std::numeric_limits<S>::epsilon()) * std::max(S(1), std::abs(xj));
      xs_[std::size_t(j)] = xj + h;
      std::fill(cp_.begin(), cp_.end(), S(0));
      correct_rhs(t, xs_.data(), u, cp_.data());
      xs_[std::size_t(j)] = xj - h;
      std::fill(cm_.begin(), cm_.end(), S(0));
      correct_rhs(t, xs_.data(), u, cm_.data());
      xs_[std::size_t(j)] = xj;
      for (int i = 0; i < ns; ++i) J[i * ns + j] += (cp_[std::size_t(i)] - cm_[std::size_t(i)]) / (2 * h);
    }
  }

  // Projection onto the constraint manifold (after an accepted step). Positions by Gauss-Newton
  // on f: q <- q - F^+ f (the minimum-norm step, i.e. towards the nearest point of the manifold),
  // until the distance estimate max_k |f_k| / |F_k| is at rounding level, 16 eps (1 + |q|_inf): from
  // a drift of one step (<= the integration tolerance) Newton's quadratic convergence gets there in
  // one or two iterations; 10 without convergence is an error. Then, in the null space, the
  // velocities by the least-squares correction q' <- q' - a^+ (a q' + a_t) at the new q (linear in
  // q': exact in one step). The maggi layout's speeds need none. Returns whether x moved.
  bool project(S t, S* x) {
    if (!projection()) return false;
    pb_.update_inputs(t, u_.data());
    bool moved = false;
    if (nh_ > 0) {
      constexpr int kMaxIterations = 10;
      const S eps = std::numeric_limits<S>::epsilon();
      bool converged = false;
      for (int it = 0; it <= kMaxIterations; ++it) {
        k_.position_residuals(t, x, p_.data(), u_.data(), f_.data());
        k_.constraint_matrix(t, x, p_.data(), u_.data(), a_.data());
        gather_holonomic_rows();
        S qmax = 0, dist = 0;
        for (int i = 0; i < n_; ++i) qmax = std::max(qmax, std::abs(x[i]));
        for (int j = 0; j < nh_; ++j) {
          S norm = 0;
          for (int i = 0; i < n_; ++i) norm += b_[std::size_t(j * n_ + i)] * b_[std::size_t(j * n_ + i)];
          dist = std::max(dist, std::abs(f_[std::size_t(j)]) / std::sqrt(norm));
        }
        if (!(dist > 16 * eps * (1 + qmax))) {
          converged = dist == dist;  // false for NaN
          break;
        }
        if (it == kMaxIterations) break;
        factor(b_.data(), nh_, t);
        solve(b_.data(), nh_, f_.data(), dq_.data());
        for (int i = 0; i < n_; ++i) x[i] -= dq_[std::size_t(i)];
        ++iterations_;
        moved = true;
      }
      if (!converged)
        throw IntegrationError(fmt::format("the projection onto the constraint manifold did not converge at "
                                           "t = {:.6g} in {} Gauss-Newton iterations",
                                           double(t), kMaxIterations),
                               double(t));
    }
    if (null_space_ && m_ > 0) {
      k_.constraint_matrix(t, x, p_.data(), u_.data(), a_.data());
      k_.constraint_residuals(t, x, p_.data(), u_.data(), r_.data());
      factor(a_.data(), m_, t);
      solve(a_.data(), m_, r_.data(), dq_.data());
      for (int i = 0; i < n_; ++i) x[n_ + i] -= dq_[std::size_t(i)];
      moved = true;
    }
    if (moved) ++projections_;
    return moved;
  }

  // Orthogonal projection of an error estimate e onto the tangent space of the manifold at x
  // (CVODE's err): e_q -= F^+ F e_q, and in the null space e_q' -= a^+ a e_q'.
  void project_tangent(S t, const S* x, S* e) {
    if (!projection()) return;
    pb_.update_inputs(t, u_.data());
    k_.constraint_matrix(t, x, p_.data(), u_.data(), a_.data());
    if (nh_ > 0) {
      gather_holonomic_rows();
      factor(b_.data(), nh_, t);
      remove_row_space(b_.data(), nh_, e);
    }
    if (null_space_ && m_ > 0) {
      factor(a_.data(), m_, t);
      remove_row_space(a_.data(), m_, e + n_);
    }
  }

 private:
  int row(int j) const { return pb_.model->holonomic_rows[std::size_t(j)]; }

  void gather_holonomic_rows() {
    for (int j = 0; j < nh_; ++j)
      std::copy_n(a_.data() + std::size_t(row(j) * n_), n_, b_.data() + std::size_t(j * n_));
  }

  // Cholesky factor of G = B B^T (k x k) in g_. The rows must be independent: a pivot below
  // 1e3 k eps max_i G_ii means B's condition number exceeds ~1/sqrt(1e3 k eps) (about 1e6 in
  // double), where B^+ amplifies rounding by more than the corrections are worth.
  void factor(const S* B, int k, S t) {
    const std::size_t kk = std::size_t(k);
    S gmax = 0;
    for (std::size_t i = 0; i < kk; ++i)
      for (std::size_t j = 0; j <= i; ++j) {
        S s = 0;
        for (int c = 0; c < n_; ++c) s += B[i * std::size_t(n_) + std::size_t(c)] * B[j * std::size_t(n_) + std::size_t(c)];
        g_[i * kk + j] = s;
        if (i == j) gmax = std::max(gmax, s);
      }
    for (std::size_t j = 0; j < kk; ++j) {
      S d = g_[j * kk + j];
      for (std::size_t c = 0; c < j; ++c) d -= g_[j * kk + c] * g_[j * kk + c];
      if (!(d > S(1e3) * S(k) * std::numeric_limits<S>::epsilon() * gmax))
        throw IntegrationError(fmt::format("stabilization: the constraint rows of model '{}' are dependent at "
                                           "t = {:.6g} (a a^T is singular), so the correction is not defined",
                                           pb_.model->name, double(t)),
                               double(t));
      d = std::sqrt(d);
      g_[j * kk + j] = d;
      for (std::size_t i = j + 1; i < kk; ++i) {
        S s = g_[i * kk + j];
        for (std::size_t c = 0; c < j; ++c) s -= g_[i * kk + c] * g_[j * kk + c];
        g_[i * kk + j] = s / d;
      }
    }
  }

  // dq = B^+ b = B^T (B B^T)^-1 b with the factor from factor(B, k).
  void solve(const S* B, int k, const S* b, S* dq) {
    const std::size_t kk = std::size_t(k);
    for (std::size_t i = 0; i < kk; ++i) {  // L y = b
      S s = b[i];
      for (std::size_t c = 0; c < i; ++c) s -= g_[i * kk + c] * y_[c];
      y_[i] = s / g_[i * kk + i];
    }
    for (std::size_t i = kk; i-- > 0;) {  // L^T z = y
      S s = y_[i];
      for (std::size_t c = i + 1; c < kk; ++c) s -= g_[c * kk + i] * y_[c];
      y_[i] = s / g_[i * kk + i];
    }
    for (int c = 0; c < n_; ++c) {
      S s = 0;
      for (std::size_t i = 0; i < kk; ++i) s += B[i * std::size_t(n_) + std::size_t(c)] * y_[i];
      dq[c] = s;
    }
  }

  // v -= B^+ B v
  void remove_row_space(const S* B, int k, S* v) {
    for (int i = 0; i < k; ++i) {
      S s = 0;
      for (int c = 0; c < n_; ++c) s += B[std::size_t(i * n_ + c)] * v[c];
      col_[std::size_t(i)] = s;
    }
    solve(B, k, col_.data(), dq_.data());
    for (int c = 0; c < n_; ++c) v[c] -= dq_[std::size_t(c)];
  }

  const Problem& pb_;
  const Kernels<S>& k_;
  Stabilization method_;
  int n_, m_, nh_;
  bool null_space_;
  bool active_ = false;
  S alpha_ = 0;
  std::vector<S> p_, u_;
  std::vector<S> a_, b_, f_, r_, rhs_, y_, g_, dq_, col_;
  std::vector<S> xs_, cp_, cm_;  // correct_jacobian's shifted state and corrections
  long projections_ = 0, iterations_ = 0;
};

}  // namespace maggi::run

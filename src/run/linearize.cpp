#include "run/linearize.hpp"

#include <fmt/format.h>
#include <ginac/ginac.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "parse/detail/expr_parser.hpp"
#include "parse/parse.hpp"

namespace maggi::run {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using cplx = std::complex<double>;

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool finite(const MatrixXd& M) {
  return M.allFinite();
}

}  // namespace

// The reduction's structure, fixed at the scene's point (a sweep keeps it and checks it).
struct Structure {
  std::vector<int> dependent;    // model state indices the constraint rows fix
  std::vector<int> independent;  // the others, in model order
  std::vector<int> kept;         // positions in `independent` of the reduced state
  std::vector<int> cyclic;       // model coordinate indices dropped
};

struct Linearizer::Impl {
  std::shared_ptr<const CompiledModel> m;
  std::string scene_path, model_path;
  OperatingPointSpec op;
  SourceLoc at;  // the operating_point: key (or the scene)
  OperatingPoint base;
  std::vector<int> solve;  // coordinates solved by Newton (empty: chosen by pivoting)
  std::vector<int> free;   // states the steady-motion solver completes
  std::optional<std::vector<int>> cyclic_request;
  struct Condition {
    GiNaC::ex e;
    std::string text;
    SourceLoc at;
  };
  std::vector<Condition> conditions;
  GiNaC::symbol tsym{"t"};
  std::vector<GiNaC::symbol> state_syms, rate_syms, param_syms, input_syms;
  double tolerance = 1e-9;
  Structure st;
  bool have_structure = false;
  int nq = 0, ns = 0, nx = 0, nu = 0, nh = 0, nc = 0;
  bool null_space = false;

  // ---- kernels ----------------------------------------------------------------------------
  VectorXd rhs(const OperatingPoint& P) const {
    VectorXd f(nx);
    m->kernels<double>().rhs(P.t, P.x.data(), P.p.data(), P.u.data(), f.data());
    return f;
  }
  VectorXd qdot(const OperatingPoint& P) const {
    VectorXd qd(nq);
    m->kernels<double>().kinematics(P.t, P.x.data(), P.p.data(), P.u.data(), qd.data());
    return qd;
  }

  // d out / d (x or u) by the fourth-order central stencil (f(+2h) ... f(-2h)), in long double
  // where the model has long-double kernels: with h = 2e-4 max(1, |v|) the truncation error is
  // ~h^4/30 |f^(5)| ~ 1e-17 and the rounding eps_80/h ~ 1e-15 relative (double: h = 1e-3, ~1e-13).
  // which = 0: columns over x, 1: over u. kernel: Kernels member to difference.
  template <class S>
  MatrixXd differences(typename Kernels<S>::Vector k, const OperatingPoint& P, int nout, int which,
                       int ncols) const {
    std::vector<S> x(P.x.begin(), P.x.end()), p(P.p.begin(), P.p.end()), u(P.u.begin(), P.u.end());
    std::vector<S> f1(std::size_t(std::max(nout, 1))), f2 = f1, f3 = f1, f4 = f1;
    const S rel = sizeof(S) > sizeof(double) ? S(2e-4) : S(1e-3);
    MatrixXd D(nout, ncols);
    for (int j = 0; j < ncols; ++j) {
      std::vector<S>& v = which == 0 ? x : u;
      const S v0 = v[std::size_t(j)];
      const S h = rel * std::max(S(1), std::abs(v0));
      const S t = S(P.t);
      v[std::size_t(j)] = v0 + 2 * h, k(t, x.data(), p.data(), u.data(), f1.data());
      v[std::size_t(j)] = v0 + h, k(t, x.data(), p.data(), u.data(), f2.data());
      v[std::size_t(j)] = v0 - h, k(t, x.data(), p.data(), u.data(), f3.data());
      v[std::size_t(j)] = v0 - 2 * h, k(t, x.data(), p.data(), u.data(), f4.data());
      v[std::size_t(j)] = v0;
      for (int i = 0; i < nout; ++i) {
        const std::size_t ii = std::size_t(i);
        D(i, j) = double((-f1[ii] + 8 * f2[ii] - 8 * f3[ii] + f4[ii]) / (12 * h));
      }
    }
    return D;
  }
  // the same through whichever precision the model has; member: pointer to the Kernels member
  template <class M80, class M64>
  MatrixXd differences_of(M80 member_f80, M64 member_f64, const OperatingPoint& P, int nout, int which,
                          int ncols, std::string* how) const {
    const auto& k80 = m->kernels<long double>();
    if (k80.*member_f80) {
      if (how) *how = "long-double fourth-order central differences";
      return differences<long double>(k80.*member_f80, P, nout, which, ncols);
    }
    if (how) *how = "fourth-order central differences (double)";
    return differences<double>(m->kernels<double>().*member_f64, P, nout, which, ncols);
  }

  MatrixXd jacobian(const OperatingPoint& P, std::string* how) const {
    const auto& k = m->kernels<double>();
    if (m->analytic_jacobian && k.jacobian) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(nx, nx);
      k.jacobian(P.t, P.x.data(), P.p.data(), P.u.data(), J.data());
      if (how) *how = "the header's jacobian (" + m->jacobian_kind + ")";
      return J;
    }
    std::string d;
    MatrixXd J = differences_of(&Kernels<long double>::rhs, &Kernels<double>::rhs, P, nx, 0, nx, &d);
    if (how) *how = d + " of rhs (the header's jacobian is " + m->jacobian_kind + ")";
    return J;
  }
  MatrixXd input_jacobian(const OperatingPoint& P, std::string* how) const {
    if (nu == 0) {
      if (how) *how = "no inputs";
      return MatrixXd(nx, 0);
    }
    const auto& k = m->kernels<double>();
    const bool differenced =
        m->input_jacobian_kind.empty() || m->input_jacobian_kind.find("difference") != std::string::npos;
    if (k.input_jacobian && !differenced) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> B(nx, nu);
      k.input_jacobian(P.t, P.x.data(), P.p.data(), P.u.data(), B.data());
      if (how) *how = "the header's input_jacobian (" + m->input_jacobian_kind + ")";
      return B;
    }
    std::string d;
    MatrixXd B = differences_of(&Kernels<long double>::rhs, &Kernels<double>::rhs, P, nx, 1, nu, &d);
    if (how) *how = d + " of rhs in the inputs (the shim's input_jacobian is " + m->input_jacobian_kind + ")";
    return B;
  }

  // Constraint rows on the state as G dx = 0 (rows: the holonomic f_k(q) = 0, then, in the null
  // space where the state does not enforce them, every velocity row r = a q' + a_t = 0).
  MatrixXd constraint_gradient(const OperatingPoint& P) const {
    const int nv = null_space ? nc : 0;
    MatrixXd G = MatrixXd::Zero(nh + nv, nx);
    if (nh + nv == 0) return G;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> a(nc, nq);
    m->kernels<double>().constraint_matrix(P.t, P.x.data(), P.p.data(), P.u.data(), a.data());
    for (int k = 0; k < nh; ++k) G.row(k).head(nq) = a.row(m->holonomic_rows[std::size_t(k)]);  // df/dq
    if (nv) {
      // dr/dq' = a exactly; dr/dq by differences of a q' + a_t in q (the exact one needs da/dq)
      const MatrixXd drdq = differences_of(&Kernels<long double>::constraint_residuals,
                                           &Kernels<double>::constraint_residuals, P, nc, 0, nq, nullptr);
      G.block(nh, 0, nc, nq) = drdq;
      G.block(nh, nq, nc, nq) = a;
    }
    return G;
  }

  // ---- holonomic coordinates by Newton ------------------------------------------------------
  VectorXd position_residuals(const OperatingPoint& P) const {
    VectorXd f(nh);
    m->kernels<double>().position_residuals(P.t, P.x.data(), P.p.data(), P.u.data(), f.data());
    return f;
  }
  MatrixXd holonomic_matrix(const OperatingPoint& P) const {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> a(nc, nq);
    m->kernels<double>().constraint_matrix(P.t, P.x.data(), P.p.data(), P.u.data(), a.data());
    MatrixXd F(nh, nq);
    for (int k = 0; k < nh; ++k) F.row(k) = a.row(m->holonomic_rows[std::size_t(k)]);
    return F;
  }

  // The model file's name and line of holonomic row k (for messages), else "holonomic row k".
  // Read once, in make(): parsing the model is symbolic work (GiNaC), which a linearizer on a
  // sweep's worker thread must not do.
  std::vector<std::pair<std::string, SourceLoc>> row_names;
  void read_row_names() {
    Diagnostics quiet;
    if (auto spec = maggi::parse_model(model_path, quiet))
      for (const auto& h : spec->holonomic_constraints)
        row_names.emplace_back(h.name.empty() ? fmt::format("'{}'", h.expr.text) : "'" + h.name + "'",
                               h.expr.loc);
  }
  std::pair<std::string, SourceLoc> holonomic_row_name(int k) const {
    if (k < int(row_names.size())) return row_names[std::size_t(k)];
    return {fmt::format("holonomic row {}", k + 1), SourceLoc{}};
  }

  bool solve_holonomic(OperatingPoint& P, Diagnostics& diags, int* iterations, std::vector<int>* which,
                       const std::string& context) const {
    if (nh == 0) return true;
    std::vector<int> idx = solve;
    if (idx.empty()) {  // the coordinates with the largest pivots of df/dq at the guess
      const MatrixXd F = holonomic_matrix(P);
      Eigen::ColPivHouseholderQR<MatrixXd> qr(F);
      for (int k = 0; k < nh; ++k) idx.push_back(int(qr.colsPermutation().indices()(k)));
      std::sort(idx.begin(), idx.end());
    }
    if (which) *which = idx;
    const double eps = std::numeric_limits<double>::epsilon();
    int worst = 0;
    double dist = 0;
    for (int it = 0; it <= 50; ++it) {
      const VectorXd f = position_residuals(P);
      const MatrixXd F = holonomic_matrix(P);
      double qn = 0;
      for (int i = 0; i < nq; ++i) qn = std::max(qn, std::abs(P.x[std::size_t(i)]));
      dist = 0;
      for (int k = 0; k < nh; ++k) {
        const double d = std::abs(f(k)) / std::max(F.row(k).norm(), 1e-300);
        if (!(d <= dist)) dist = d, worst = k;  // NaN counts as worst
      }
      if (dist <= 16 * eps * (1 + qn)) {
        if (iterations) *iterations = it;
        return true;
      }
      MatrixXd Fs(nh, int(idx.size()));
      for (std::size_t j = 0; j < idx.size(); ++j) Fs.col(Eigen::Index(j)) = F.col(idx[j]);
      Eigen::FullPivLU<MatrixXd> lu(Fs);
      if (!f.allFinite() || lu.rank() < nh) break;
      const VectorXd d = lu.solve(f);
      for (std::size_t j = 0; j < idx.size(); ++j) P.x[std::size_t(idx[j])] -= d(Eigen::Index(j));
    }
    std::vector<std::string> names;
    for (int i : idx) names.push_back(m->state_names[std::size_t(i)]);
    const auto [row, loc] = holonomic_row_name(worst);
    diags.error(
        at,
        fmt::format("{}Newton on the holonomic constraints did not converge: row {}{} is off by "
                    "{:.3g} (distance |f|/|df/dq|) solving for {}",
                    context, row, loc.line ? fmt::format(" ({}:{})", loc.file, loc.line) : "", dist,
                    join(names)),
        "give a guess closer to the constraint manifold under operating_point: coordinates:, or name the "
        "coordinates to solve for under solve: (the rows must be independent in them)");
    return false;
  }

  // ---- structure: dependent states (tangent space), cyclic coordinates ---------------------
  // V: (nx x n_independent) basis of the tangent space of the constraint rows, dx = V dz with
  // dz the independent states' perturbation (so the reduced state keeps the model's names).
  bool tangent_basis(const MatrixXd& G, const std::vector<int>& dep, const std::vector<int>& ind, MatrixXd& V,
                     double* conditioning) const {
    const int nd = int(dep.size());
    V = MatrixXd::Zero(nx, Eigen::Index(ind.size()));
    for (std::size_t j = 0; j < ind.size(); ++j) V(ind[j], Eigen::Index(j)) = 1;
    if (nd == 0) return true;
    MatrixXd Gd(G.rows(), nd), Gi(G.rows(), Eigen::Index(ind.size()));
    for (int j = 0; j < nd; ++j) Gd.col(j) = G.col(dep[std::size_t(j)]);
    for (std::size_t j = 0; j < ind.size(); ++j) Gi.col(Eigen::Index(j)) = G.col(ind[j]);
    Eigen::FullPivLU<MatrixXd> lu(Gd);
    if (lu.rank() < nd || !Gd.allFinite()) return false;
    if (conditioning) *conditioning = lu.rcond();
    const MatrixXd Vd = -lu.solve(Gi);
    for (int j = 0; j < nd; ++j) V.row(dep[std::size_t(j)]) = Vd.row(j);
    return true;
  }

  // A_z = J(ind, :) V: the Jacobian of the dynamics of the independent states on the manifold,
  // z' = f_ind(z, dep(z)) (exact whether or not the point is an equilibrium).
  static MatrixXd rows_of(const MatrixXd& M, const std::vector<int>& rows) {
    MatrixXd R(Eigen::Index(rows.size()), M.cols());
    for (std::size_t i = 0; i < rows.size(); ++i) R.row(Eigen::Index(i)) = M.row(rows[i]);
    return R;
  }

  bool choose_structure(const OperatingPoint& P, Diagnostics& diags) {
    Structure s;
    const MatrixXd G = constraint_gradient(P);
    std::vector<bool> is_dep(std::size_t(nx), false);
    // holonomic rows fix coordinates: the Newton set (or the largest pivots of df/dq)
    if (nh) {
      std::vector<int> idx = solve;
      if (idx.empty()) {
        Eigen::ColPivHouseholderQR<MatrixXd> qr(G.topLeftCorner(nh, nq));
        for (int k = 0; k < nh; ++k) idx.push_back(int(qr.colsPermutation().indices()(k)));
      }
      for (int i : idx) is_dep[std::size_t(i)] = true;
    }
    // velocity rows (null space) fix speeds: the largest pivots of a = dr/dq'
    if (null_space && nc) {
      Eigen::ColPivHouseholderQR<MatrixXd> qr(G.block(nh, nq, nc, nq));
      for (int k = 0; k < nc; ++k) is_dep[std::size_t(nq + qr.colsPermutation().indices()(k))] = true;
    }
    for (int i = 0; i < nx; ++i) (is_dep[std::size_t(i)] ? s.dependent : s.independent).push_back(i);
    MatrixXd V;
    if (!tangent_basis(G, s.dependent, s.independent, V, nullptr)) {
      diags.error(at, "the constraint rows are dependent at the operating point (no tangent-space basis)",
                  "the point lies on a singular set of the constraints; move it, or name solve: coordinates");
      return false;
    }
    const MatrixXd Az = rows_of(jacobian(P, nullptr), s.independent) * V;
    if (!finite(Az)) return report_nonfinite(P, diags, "");
    // cyclic: coordinates whose columns vanish in the rows of the states still kept (iterated:
    // dropping x, y leaves the heading's column empty once only their rates depended on it)
    const double tol = 1e-9 * std::max(1.0, Az.cwiseAbs().maxCoeff());
    std::vector<bool> keep(s.independent.size(), true);
    const auto column_max = [&](std::size_t c) {
      double mx = 0;
      for (std::size_t i = 0; i < keep.size(); ++i)
        if (keep[i]) mx = std::max(mx, std::abs(Az(Eigen::Index(i), Eigen::Index(c))));
      return mx;
    };
    if (cyclic_request) {
      for (int c : *cyclic_request) {
        const auto it = std::find(s.independent.begin(), s.independent.end(), c);
        if (it == s.independent.end()) {
          diags.error(at,
                      fmt::format("cyclic coordinate '{}' is fixed by a constraint row here",
                                  m->state_names[std::size_t(c)]),
                      "list only independent coordinates under cyclic:");
          return false;
        }
        keep[std::size_t(it - s.independent.begin())] = false;
      }
      for (int c : *cyclic_request) {
        const std::size_t j =
            std::size_t(std::find(s.independent.begin(), s.independent.end(), c) - s.independent.begin());
        if (column_max(j) > tol) {
          diags.error(
              at,
              fmt::format("'{}' is listed as cyclic but the dynamics of the other states depend on it "
                          "(largest |d(rate)/d({})| = {:.3g})",
                          m->state_names[std::size_t(c)], m->state_names[std::size_t(c)], column_max(j)),
              "drop it from cyclic: (or omit cyclic: to detect them)");
          return false;
        }
        s.cyclic.push_back(c);
      }
    } else {
      for (bool changed = true; changed;) {
        changed = false;
        for (std::size_t j = 0; j < keep.size(); ++j)
          if (keep[j] && s.independent[j] < nq && column_max(j) <= tol) keep[j] = false, changed = true;
      }
      for (std::size_t j = 0; j < keep.size(); ++j)
        if (!keep[j]) s.cyclic.push_back(s.independent[j]);
    }
    for (std::size_t j = 0; j < keep.size(); ++j)
      if (keep[j]) s.kept.push_back(int(j));
    st = std::move(s);
    have_structure = true;
    return true;
  }

  bool report_nonfinite(const OperatingPoint& P, Diagnostics& diags, const std::string& context) const {
    const MatrixXd J = jacobian(P, nullptr);
    std::vector<std::string> bad;
    for (int i = 0; i < nx && bad.size() < 4; ++i)
      for (int j = 0; j < nx && bad.size() < 4; ++j)
        if (!std::isfinite(J(i, j)))
          bad.push_back(fmt::format("d({}')/d({}) = {}", m->state_names[std::size_t(i)],
                                    m->state_names[std::size_t(j)], J(i, j)));
    const VectorXd f = rhs(P);
    for (int i = 0; i < nx && bad.size() < 6; ++i)
      if (!std::isfinite(f(i))) bad.push_back(fmt::format("{}' = {}", m->state_names[std::size_t(i)], f(i)));
    diags.error(at,
                context + "the Jacobian is not finite at the operating point (" +
                    (bad.empty() ? std::string("in the reduced rows") : join(bad)) +
                    "): no eigenvalues reported",
                m->n_pivots ? "the point may lie on the formulation's singular set (" + join(m->pivot_names) +
                                  "): try formulation: null_space"
                            : "check the parameters (masses and inertias positive) and the point");
    return false;
  }

  // ---- steady motion -----------------------------------------------------------------------
  std::vector<double> condition_values(const OperatingPoint& P) const {
    std::vector<double> out;
    if (conditions.empty()) return out;
    GiNaC::exmap sub;
    const VectorXd qd = qdot(P);
    sub[tsym] = P.t;
    for (int i = 0; i < nx; ++i) sub[state_syms[std::size_t(i)]] = P.x[std::size_t(i)];
    for (int i = 0; i < nq; ++i) sub[rate_syms[std::size_t(i)]] = qd(i);
    for (std::size_t i = 0; i < param_syms.size(); ++i) sub[param_syms[i]] = P.p[i];
    for (std::size_t i = 0; i < input_syms.size(); ++i) sub[input_syms[i]] = P.u[i];
    for (const auto& c : conditions) {
      const GiNaC::ex v = c.e.subs(sub).evalf();
      out.push_back(GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double()
                                                   : std::numeric_limits<double>::quiet_NaN());
    }
    return out;
  }

  // The rates of the reduced states (and the conditions): zero at a steady motion.
  VectorXd steady_residual(const OperatingPoint& P) const {
    const VectorXd f = rhs(P);
    const auto cv = condition_values(P);
    VectorXd r(Eigen::Index(st.kept.size() + cv.size()));
    for (std::size_t i = 0; i < st.kept.size(); ++i)
      r(Eigen::Index(i)) = f(st.independent[std::size_t(st.kept[i])]);
    for (std::size_t i = 0; i < cv.size(); ++i) r(Eigen::Index(st.kept.size() + i)) = cv[i];
    return r;
  }
  double steady_scale(const OperatingPoint& P) const {
    double s = 1;
    for (double v : P.x) s = std::max(s, std::abs(v));
    const VectorXd f = rhs(P);
    if (f.allFinite()) s = std::max(s, f.cwiseAbs().maxCoeff());
    return s;
  }

  // Gauss-Newton with Levenberg damping in the free values on the steady residual; the holonomic
  // coordinates are re-solved at every evaluation.
  bool solve_steady(OperatingPoint& P, Diagnostics& diags, int* iterations,
                    const std::string& context) const {
    const int nf = int(free.size());
    const auto residual = [&](OperatingPoint& Q) -> VectorXd {
      Diagnostics quiet;
      if (!solve_holonomic(Q, quiet, nullptr, nullptr, "")) return VectorXd::Constant(1, std::nan(""));
      return steady_residual(Q);
    };
    VectorXd r = residual(P);
    double mu = 1e-8;
    int it = 0;
    const double target = 1e-3 * tolerance * steady_scale(P);
    for (; it < 100 && r.allFinite() && r.cwiseAbs().maxCoeff() > target; ++it) {
      MatrixXd Jr(r.size(), nf);
      for (int j = 0; j < nf; ++j) {
        OperatingPoint a = P, b = P;
        const double v = P.x[std::size_t(free[std::size_t(j)])], h = 1e-6 * std::max(1.0, std::abs(v));
        a.x[std::size_t(free[std::size_t(j)])] = v + h;
        b.x[std::size_t(free[std::size_t(j)])] = v - h;
        Jr.col(j) = (residual(a) - residual(b)) / (2 * h);
      }
      bool accepted = false;
      for (int tries = 0; tries < 30 && !accepted; ++tries) {
        MatrixXd N = Jr.transpose() * Jr;
        N.diagonal() += mu * (N.diagonal().array() + 1e-300).matrix();
        const VectorXd step = N.ldlt().solve(-Jr.transpose() * r);
        OperatingPoint Q = P;
        for (int j = 0; j < nf; ++j) Q.x[std::size_t(free[std::size_t(j)])] += step(j);
        const VectorXd rq = residual(Q);
        if (rq.allFinite() && rq.norm() < r.norm()) {
          P = Q, r = rq, accepted = true;
          mu = std::max(mu / 10, 1e-12);
        } else {
          mu *= 10;
        }
      }
      if (!accepted) break;
    }
    if (iterations) *iterations = it;
    const double scale = steady_scale(P);
    if (r.allFinite() && r.cwiseAbs().maxCoeff() <= tolerance * scale) {
      Diagnostics quiet;
      solve_holonomic(P, quiet, nullptr, nullptr, "");
      return true;
    }
    std::vector<std::string> names;
    for (int i : free) names.push_back(m->state_names[std::size_t(i)]);
    diags.error(at,
                fmt::format("{}the steady-motion solver found no steady motion in {} after {} iterations: "
                            "largest residual {:.3g} (tolerance {:.3g})",
                            context, join(names), it, r.allFinite() ? r.cwiseAbs().maxCoeff() : NAN,
                            tolerance * scale),
                "free: needs as many independent steady conditions as unknowns: add conditions: (e.g. a turn "
                "radius) or fix more values, and give a guess near the motion");
    return false;
  }

  bool check_steady(const OperatingPoint& P, LinearSystem& L, Diagnostics& diags,
                    const std::string& context) const {
    const VectorXd r = steady_residual(P);
    const double scale = steady_scale(P);
    L.steady_residual = r.size() ? r.cwiseAbs().maxCoeff() : 0;
    L.steady_tolerance = tolerance * scale;
    if (r.allFinite() && L.steady_residual <= L.steady_tolerance) return true;
    std::vector<std::string> parts;
    for (Eigen::Index i = 0; i < r.size(); ++i)
      if (!(std::abs(r(i)) <= L.steady_tolerance)) {
        if (std::size_t(i) < st.kept.size())
          parts.push_back(fmt::format(
              "d({})/dt = {:.6g}",
              m->state_names[std::size_t(st.independent[std::size_t(st.kept[std::size_t(i)])])], r(i)));
        else
          parts.push_back(
              fmt::format("condition '{}' = {:.6g}", conditions[std::size_t(i) - st.kept.size()].text, r(i)));
      }
    diags.error(
        at,
        fmt::format("{}the operating point is not a steady motion: {} (residual {:.3g}, tolerance {:.3g} = "
                    "{:g} x {:.3g})",
                    context, join(parts), L.steady_residual, L.steady_tolerance, tolerance, scale),
        "give a point where the non-cyclic states do not change, or list the unknown values under free: so "
        "the steady-motion solver completes them");
    return false;
  }

  // ---- the linear system at a completed point, with the structure fixed -------------------
  bool build(const OperatingPoint& P, LinearSystem& L, Diagnostics& diags, const std::string& context) const {
    const MatrixXd J = jacobian(P, &L.jacobian_source);
    const MatrixXd B = input_jacobian(P, &L.input_jacobian_source);
    if (!finite(J) || !rhs(P).allFinite()) return report_nonfinite(P, diags, context);
    if (!finite(B)) {
      diags.error(at, context + "the input Jacobian d(xdot)/du is not finite at the operating point",
                  "check the inputs");
      return false;
    }
    const MatrixXd G = constraint_gradient(P);
    MatrixXd V;
    if (!finite(G) || !tangent_basis(G, st.dependent, st.independent, V, nullptr)) {
      diags.error(at,
                  context + "the constraint rows cannot be solved for the dependent states " +
                      names_of(st.dependent) + " here",
                  "the point is on a singular set of the constraints");
      return false;
    }
    const MatrixXd JV = J * V;
    const MatrixXd Az = rows_of(JV, st.independent);
    const MatrixXd Bz = rows_of(B, st.independent);
    // the dropped coordinates must stay cyclic (a sweep may reach a point where they are not)
    const double tol = 1e-9 * std::max(1.0, Az.cwiseAbs().maxCoeff());
    for (int c : st.cyclic) {
      const Eigen::Index j =
          Eigen::Index(std::find(st.independent.begin(), st.independent.end(), c) - st.independent.begin());
      for (int k : st.kept)
        if (std::abs(Az(k, j)) > tol) {
          diags.error(
              at,
              fmt::format("{}the dynamics depend on the cyclic coordinate '{}' here (d({})'/d({}) = {:.3g})",
                          context, m->state_names[std::size_t(c)],
                          m->state_names[std::size_t(st.independent[std::size_t(k)])],
                          m->state_names[std::size_t(c)], Az(k, j)),
              "the motion is not a relative equilibrium in that coordinate; list it out of cyclic:");
          return false;
        }
    }
    const Eigen::Index n = Eigen::Index(st.kept.size());
    L.A.resize(n, n);
    L.B.resize(n, nu);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) L.A(i, j) = Az(st.kept[std::size_t(i)], st.kept[std::size_t(j)]);
      L.B.row(i) = Bz.row(st.kept[std::size_t(i)]);
    }
    // how far J V leaves the tangent space (0 at an equilibrium; a steady motion of moving cyclic
    // coordinates may turn it, which the independent-state rows above account for)
    if (V.cols() > 0 && G.rows() > 0) {
      const MatrixXd off = G * JV;
      L.invariance_defect = off.norm() / std::max(1e-300, JV.norm() * std::max(1.0, G.norm()));
    }
    L.basis.resize(nx, n);
    for (Eigen::Index j = 0; j < n; ++j) L.basis.col(j) = V.col(st.kept[std::size_t(j)]);
    L.point = P;
    L.states.clear();
    L.state_names.clear();
    for (int k : st.kept) {
      L.states.push_back(st.independent[std::size_t(k)]);
      L.state_names.push_back(m->state_names[std::size_t(st.independent[std::size_t(k)])]);
    }
    L.input_names = m->input_names;
    L.cyclic.clear();
    for (int c : st.cyclic) L.cyclic.push_back(m->state_names[std::size_t(c)]);
    L.cyclic_detected = !cyclic_request;
    L.eliminated.clear();
    for (int d : st.dependent) L.eliminated.push_back(m->state_names[std::size_t(d)]);
    L.free.clear();
    for (int f : free) L.free.push_back(m->state_names[std::size_t(f)]);
    return true;
  }

  std::string names_of(const std::vector<int>& idx) const {
    std::vector<std::string> v;
    for (int i : idx) v.push_back(m->state_names[std::size_t(i)]);
    return join(v);
  }

  // Newton, steady solve, check and build at P (structure fixed unless choose is set).
  bool at_point(OperatingPoint& P, LinearSystem& L, Diagnostics& diags, bool choose,
                const std::string& context) {
    std::vector<int> solved;
    if (!solve_holonomic(P, diags, &L.newton_iterations, &solved, context)) return false;
    L.solved.clear();
    for (int i : solved) L.solved.push_back(m->state_names[std::size_t(i)]);
    if (choose && !choose_structure(P, diags)) return false;
    if (!free.empty() && !solve_steady(P, diags, &L.steady_iterations, context)) return false;
    if (choose && !free.empty() && !choose_structure(P, diags)) return false;  // at the solution
    if (!check_steady(P, L, diags, context)) return false;
    return build(P, L, diags, context);
  }
};

Linearizer::Linearizer(std::unique_ptr<Impl> impl) : m_(impl->m), impl_(std::move(impl)) {}
Linearizer::~Linearizer() = default;
Linearizer::Linearizer(Linearizer&&) noexcept = default;
Linearizer& Linearizer::operator=(Linearizer&&) noexcept = default;

std::optional<Linearizer> Linearizer::make(const Scene& scene, const Problem& pb, Diagnostics& diags) {
  auto I = std::make_unique<Impl>();
  const CompiledModel& m = *pb.model;
  I->m = pb.model;
  I->scene_path = scene.path;
  I->model_path = scene.model_path;
  I->op = scene.operating_point.value_or(OperatingPointSpec{});
  I->at = scene.operating_point ? scene.operating_point->at : scene.at;
  I->base = {pb.t0(), pb.x0, pb.p, pb.u};
  I->nq = m.n_coordinates, I->ns = m.n_speeds, I->nx = m.n_state, I->nu = m.n_inputs;
  I->nh = m.n_holonomic, I->nc = m.n_constraints;
  I->null_space = m.formulation_kind == "null_space";
  I->tolerance = I->op.tolerance;
  const std::size_t before = diags.all().size();
  if (!pb.time_inputs.empty())
    diags.error(I->at, "linearize needs constant inputs: the scene gives inputs as functions of t",
                "give the inputs' values at the operating point under operating_point: inputs:");
  if (I->nh && (!m.f64.position_residuals || !m.f64.constraint_matrix))
    diags.error(
        I->at,
        "the model's header has no position_residuals/constraint_matrix: the holonomic rows cannot be solved",
        "generate the header with residuals (linearize asks for them; a --header must have them)");
  if (I->null_space && I->nc && (!m.f64.constraint_residuals || !m.f64.constraint_matrix))
    diags.error(I->at,
                "the null-space header has no constraint_residuals/constraint_matrix: no tangent space",
                "generate the header with residuals");
  const auto coordinate = [&](const NamedValue& nv, const char* section) {
    const int i = m.index_of_state(nv.name);
    if (i < 0 || i >= m.n_coordinates) {
      diags.error(
          nv.at, fmt::format("'{}' under {}: is not a coordinate of model {}", nv.name, section, m.name),
          "the coordinates are " +
              join(std::vector<std::string>(m.state_names.begin(), m.state_names.begin() + m.n_coordinates)));
      return -1;
    }
    return i;
  };
  for (const auto& nv : I->op.coordinates) coordinate(nv, "coordinates");
  for (const auto& nv : I->op.speeds) {
    const int i = m.index_of_state(nv.name);
    if (i < m.n_coordinates)
      diags.error(nv.at, fmt::format("'{}' under speeds: is not a speed of model {}", nv.name, m.name),
                  "the speeds are " + join(std::vector<std::string>(m.state_names.begin() + m.n_coordinates,
                                                                    m.state_names.end())));
  }
  for (const auto& nv : I->op.solve)
    if (const int i = coordinate(nv, "solve"); i >= 0) I->solve.push_back(i);
  if (!I->op.solve.empty() && int(I->op.solve.size()) != I->nh)
    diags.error(I->op.solve.front().at,
                fmt::format("solve: names {} coordinates but the model has {} holonomic rows",
                            I->op.solve.size(), I->nh),
                "name one coordinate per holonomic row (or omit solve: to choose by pivoting)");
  for (const auto& nv : I->op.free) {
    const int i = m.index_of_state(nv.name);
    if (i < 0)
      diags.error(nv.at, fmt::format("'{}' under free: is not a state of model {}", nv.name, m.name),
                  "free: lists coordinates or speeds whose values the steady-motion solver completes");
    else if (std::find(I->solve.begin(), I->solve.end(), i) != I->solve.end())
      diags.error(nv.at, fmt::format("'{}' is both solved by the holonomic rows and free", nv.name),
                  "name it once");
    else
      I->free.push_back(i);
  }
  if (I->op.cyclic_given) {
    I->cyclic_request.emplace();
    for (const auto& nv : I->op.cyclic)
      if (const int i = coordinate(nv, "cyclic"); i >= 0) I->cyclic_request->push_back(i);
  }
  // conditions: expressions in the states, the coordinate rates q', parameters, inputs, t
  if (!I->op.conditions.empty()) {
    maggi::detail::ExprContext ctx;
    using Kind = maggi::detail::SymbolEntry::Kind;
    ctx.symbols["t"] = {Kind::time, I->tsym, {}};
    ctx.symbols["pi"] = {Kind::constant, GiNaC::Pi, {}};
    for (int i = 0; i < I->nx; ++i) {
      const std::string& n = m.state_names[std::size_t(i)];
      I->state_syms.emplace_back(n);
      if (i < I->nq) {
        I->rate_syms.emplace_back(n + "'");
        ctx.symbols[n] = {Kind::coordinate, I->state_syms.back(), I->rate_syms.back()};
      } else {
        ctx.symbols[n] = {Kind::parameter, I->state_syms.back(), {}};
      }
    }
    for (const auto& n : m.parameter_names) {
      I->param_syms.emplace_back(n);
      ctx.symbols[n] = {Kind::parameter, I->param_syms.back(), {}};
    }
    for (const auto& n : m.input_names) {
      I->input_syms.emplace_back(n);
      ctx.symbols[n] = {Kind::input, I->input_syms.back(), {}};
    }
    for (const auto& c : I->op.conditions) {
      auto r = maggi::detail::parse_expression(c.text, ctx);
      if (auto* e = std::get_if<maggi::detail::ExprError>(&r)) {
        SourceLoc loc = c.at;
        loc.col += e->offset;
        diags.error(loc, "bad condition: " + e->message,
                    e->hint.empty()
                        ? "conditions are expressions in the states, rates q', parameters and inputs"
                        : e->hint);
      } else {
        I->conditions.push_back({std::get<GiNaC::ex>(r), c.text, c.at});
      }
    }
  }
  if (I->free.empty() && !I->conditions.empty())
    diags.error(I->op.conditions.front().at, "conditions: without free: values have nothing to solve for",
                "list the unknown values under free:");
  const bool errors = std::any_of(diags.all().begin() + std::ptrdiff_t(before), diags.all().end(),
                                  [](const Diagnostic& d) { return d.severity == Severity::error; });
  if (errors) return std::nullopt;
  if (I->nh) I->read_row_names();
  return Linearizer(std::move(I));
}

std::optional<LinearSystem> Linearizer::linearize(Diagnostics& diags) {
  auto L = linearize_at(impl_->base, diags);
  if (L) impl_->base = L->point;
  return L;
}

std::optional<LinearSystem> Linearizer::linearize_at(OperatingPoint P, Diagnostics& diags) {
  LinearSystem L;
  if (!impl_->at_point(P, L, diags, true, "")) return std::nullopt;
  return L;
}

bool Linearizer::thread_safe() const {
  return impl_->conditions.empty();
}

// ---- modes ----------------------------------------------------------------------------------

std::vector<Mode> modes_of(const LinearSystem& sys) {
  std::vector<Mode> out;
  const Eigen::Index n = sys.A.rows();
  if (n == 0) return out;
  Eigen::EigenSolver<MatrixXd> es(sys.A, true);
  const Eigen::VectorXcd lam = es.eigenvalues();
  const Eigen::MatrixXcd vec = es.eigenvectors();
  const double scale = std::max(1.0, lam.cwiseAbs().maxCoeff());
  const double zero = 1e-8 * scale;  // rounding of A (and sqrt(eps) where eigenvalues coalesce)
  for (Eigen::Index k = 0; k < n; ++k) {
    const cplx l = lam(k);
    if (l.imag() < -zero) continue;  // the conjugate of a listed one
    Mode md;
    md.lambda = std::abs(l.imag()) <= zero ? cplx(l.real(), 0) : l;
    md.pair = std::abs(l.imag()) > zero;
    Eigen::VectorXcd v = vec.col(k);
    Eigen::Index imax = 0;
    v.cwiseAbs().maxCoeff(&imax);
    if (std::abs(v(imax)) > 0) v /= v(imax);
    md.vector = v;
    for (Eigen::Index i = 0; i < n; ++i)
      if (std::abs(v(i)) >= 0.1) md.dominant.emplace_back(sys.state_names[std::size_t(i)], std::abs(v(i)));
    std::sort(md.dominant.begin(), md.dominant.end(),
              [](const auto& a, const auto& b) { return a.second > b.second; });
    const double re = md.lambda.real();
    if (std::abs(md.lambda) <= zero) {
      md.kind = "zero";
    } else if (!md.pair) {
      md.kind = re < 0 ? "stable real" : "unstable real";
      md.time_constant = 1 / std::abs(re);
    } else {
      md.omega_n = std::abs(md.lambda);
      md.omega_d = std::abs(md.lambda.imag());
      md.zeta = -re / md.omega_n;
      md.kind = std::abs(re) <= zero ? "undamped oscillation"
                : re < 0             ? "damped oscillation"
                                     : "growing oscillation";
      if (std::abs(re) > zero) md.time_constant = 1 / std::abs(re);
    }
    out.push_back(std::move(md));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Mode& a, const Mode& b) { return a.lambda.real() > b.lambda.real(); });
  return out;
}

// ---- second-order form ----------------------------------------------------------------------

std::optional<SecondOrderForm> second_order_form(const LinearSystem& sys, const CompiledModel& m,
                                                 std::string* why) {
  std::vector<Eigen::Index> qi, si;
  for (std::size_t i = 0; i < sys.states.size(); ++i)
    (sys.states[i] < m.n_coordinates ? qi : si).push_back(Eigen::Index(i));
  if (qi.size() != si.size()) {
    if (why)
      *why = fmt::format(
          "the reduced state has {} coordinates and {} speeds (a nonholonomic system has more speeds "
          "than coordinates): no second-order form",
          qi.size(), si.size());
    return std::nullopt;
  }
  const Eigen::Index n = Eigen::Index(qi.size());
  MatrixXd Aqq(n, n), Aqs(n, n), Asq(n, n), Ass(n, n), Bs(n, sys.B.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      Aqq(i, j) = sys.A(qi[std::size_t(i)], qi[std::size_t(j)]);
      Aqs(i, j) = sys.A(qi[std::size_t(i)], si[std::size_t(j)]);
      Asq(i, j) = sys.A(si[std::size_t(i)], qi[std::size_t(j)]);
      Ass(i, j) = sys.A(si[std::size_t(i)], si[std::size_t(j)]);
    }
    Bs.row(i) = sys.B.row(si[std::size_t(i)]);
  }
  Eigen::FullPivLU<MatrixXd> lu(Aqs);
  if (n > 0 && lu.rank() < n) {
    if (why)
      *why =
          "the reduced coordinates' rates do not determine the reduced speeds (d(q_r')/d(w_r) is singular)";
    return std::nullopt;
  }
  // q' = Aqq q + Aqs w  =>  w = Aqs^-1 (q' - Aqq q); w' = Asq q + Ass w + Bs u, so
  // q'' = (Aqq + Aqs Ass Aqs^-1) q' + Aqs (Asq - Ass Aqs^-1 Aqq) q + Aqs Bs u
  const MatrixXd Ai = n > 0 ? lu.inverse() : MatrixXd(0, 0);
  const MatrixXd Cu = Aqq + Aqs * Ass * Ai;
  const MatrixXd Ku = Aqs * (Asq - Ass * Ai * Aqq);
  const MatrixXd Fu = Aqs * Bs;
  SecondOrderForm f;
  for (Eigen::Index i : qi) f.coordinates.push_back(sys.state_names[std::size_t(i)]);
  f.M = MatrixXd::Identity(n, n);
  // M: the Hessian of T in the reduced speeds (T is quadratic in them: a second difference with
  // a unit step is exact up to rounding), carried to q_r' = Aqs w_r
  const auto& k80 = m.kernels<long double>();
  const auto& k64 = m.kernels<double>();
  if (k64.kinetic_energy && n > 0) {
    const OperatingPoint& P = sys.point;
    // along the tangent-space directions of the reduced speeds (in the null space they also move
    // the dependent speeds; they never move coordinates)
    MatrixXd H(n, n);
    {
      const auto T2 = [&](Eigen::Index i, Eigen::Index j, double a, double b) {
        std::vector<long double> x(P.x.begin(), P.x.end()), p(P.p.begin(), P.p.end()),
            u(P.u.begin(), P.u.end());
        for (Eigen::Index r = 0; r < sys.basis.rows(); ++r)
          x[std::size_t(r)] += a * sys.basis(r, si[std::size_t(i)]) + b * sys.basis(r, si[std::size_t(j)]);
        if (k80.kinetic_energy) return k80.kinetic_energy((long double)P.t, x.data(), p.data(), u.data());
        std::vector<double> xd(x.begin(), x.end());
        return (long double)k64.kinetic_energy(P.t, xd.data(), P.p.data(), P.u.data());
      };
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j) {
          const double h = 1;
          H(i, j) =
              double((T2(i, j, h, h) - T2(i, j, h, -h) - T2(i, j, -h, h) + T2(i, j, -h, -h)) / (4 * h * h));
        }
      f.M = Ai.transpose() * H * Ai;
      f.mass_from_kinetic_energy = true;
    }
  }
  f.C = -f.M * Cu;
  f.K = -f.M * Ku;
  f.F = f.M * Fu;
  return f;
}

// ---- sweeps ---------------------------------------------------------------------------------

std::optional<SweepSpec> parse_sweep(const std::string& text, std::string* error) {
  SweepSpec s;
  const auto eq = text.find('=');
  const auto c1 = text.find(':', eq == std::string::npos ? 0 : eq);
  const auto c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  if (eq == std::string::npos || c1 == std::string::npos || c2 == std::string::npos || eq == 0) {
    *error = "--sweep takes NAME=a:b:n (e.g. spin_rate=0:20:201)";
    return std::nullopt;
  }
  s.name = text.substr(0, eq);
  char* end = nullptr;
  const std::string as = text.substr(eq + 1, c1 - eq - 1), bs = text.substr(c1 + 1, c2 - c1 - 1),
                    ns = text.substr(c2 + 1);
  s.a = std::strtod(as.c_str(), &end);
  bool ok = !as.empty() && *end == '\0';
  s.b = std::strtod(bs.c_str(), &end);
  ok = ok && !bs.empty() && *end == '\0';
  const long n = std::strtol(ns.c_str(), &end, 10);
  ok = ok && !ns.empty() && *end == '\0' && n >= 2 && std::isfinite(s.a) && std::isfinite(s.b) && s.a != s.b;
  if (!ok) {
    *error = "--sweep " + text + ": expected NAME=a:b:n with numbers a != b and a whole n >= 2";
    return std::nullopt;
  }
  s.n = int(n);
  return s;
}

std::vector<cplx> sorted_eigenvalues(const MatrixXd& A) {
  std::vector<cplx> lam;
  if (A.rows() == 0) return lam;
  Eigen::EigenSolver<MatrixXd> es(A, false);
  for (Eigen::Index i = 0; i < A.rows(); ++i) lam.push_back(es.eigenvalues()(i));
  std::sort(lam.begin(), lam.end(),
            [](cplx a, cplx b) { return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag(); });
  return lam;
}

double stability_tolerance(const std::vector<cplx>& lambda) {
  double s = 1;
  for (const cplx& z : lambda) s = std::max(s, std::abs(z));
  return 1e-6 * s;
}

Stability stability_of(const std::vector<cplx>& lambda) {
  const double tol = stability_tolerance(lambda);
  double re = -std::numeric_limits<double>::infinity();
  for (const cplx& z : lambda) re = std::max(re, z.real());
  return re > tol ? Stability::unstable : re < -tol ? Stability::stable : Stability::marginal;
}

const char* name_of(Stability s) {
  return s == Stability::stable ? "stable" : s == Stability::unstable ? "unstable" : "marginal";
}

namespace {

std::vector<cplx> eigenvalues(const MatrixXd& A) {
  std::vector<cplx> v;
  if (A.rows() == 0) return v;
  Eigen::EigenSolver<MatrixXd> es(A, false);
  for (Eigen::Index i = 0; i < A.rows(); ++i) v.push_back(es.eigenvalues()(i));
  return v;
}

// Order `now` so that entry b continues branch b: greedy matching on the distance to the
// linear prediction 2 prev - prevprev (exact assignment is not needed at sweep resolution).
std::vector<cplx> continue_branches(const std::vector<cplx>& now, const std::vector<cplx>& prev,
                                    const std::vector<cplx>* prevprev) {
  const std::size_t n = now.size();
  std::vector<cplx> pred = prev;
  if (prevprev)
    for (std::size_t b = 0; b < n; ++b) pred[b] = 2.0 * prev[b] - (*prevprev)[b];
  std::vector<std::tuple<double, std::size_t, std::size_t>> d;
  for (std::size_t b = 0; b < n; ++b)
    for (std::size_t i = 0; i < n; ++i) d.emplace_back(std::abs(now[i] - pred[b]), b, i);
  std::sort(d.begin(), d.end());
  std::vector<cplx> out(n);
  std::vector<bool> bt(n, false), it(n, false);
  for (const auto& [dist, b, i] : d)
    if (!bt[b] && !it[i]) bt[b] = it[i] = true, out[b] = now[i];
  return out;
}

// z^k coefficient of prod (z - lambda_i): a smooth function of the matrix even where
// eigenvalues coalesce (the individual ones then move like sqrt of the perturbation).
double charpoly_coefficient(const std::vector<cplx>& lam, std::size_t k) {
  std::vector<cplx> c{1.0};
  for (const cplx& l : lam) {
    std::vector<cplx> d(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) d[i + 1] += c[i], d[i] -= l * c[i];
    c = std::move(d);
  }
  return k < c.size() ? c[k].real() : 0;
}

// Brent's method (Brent 1973, zeroin) on a bracket [a, b] with f(a) f(b) <= 0, to |b - a| <=
// 2 (4 eps |b| + xtol).
template <class F>
double brent(F f, double a, double b, double fa, double fb, double xtol) {
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 200; ++it) {
    if ((fb > 0) == (fc > 0)) c = a, fc = fa, d = e = b - a;
    if (std::abs(fc) < std::abs(fb)) a = b, b = c, c = a, fa = fb, fb = fc, fc = fa;
    const double tol = 2 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * xtol;
    const double mid = 0.5 * (c - b);
    if (std::abs(mid) <= tol || fb == 0) return b;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      double p, q, r;
      const double s = fb / fa;
      if (a == c) {
        p = 2 * mid * s, q = 1 - s;
      } else {
        q = fa / fc, r = fb / fc;
        p = s * (2 * mid * q * (q - r) - (b - a) * (r - 1));
        q = (q - 1) * (r - 1) * (s - 1);
      }
      if (p > 0) q = -q;
      p = std::abs(p);
      if (2 * p < std::min(3 * mid * q - std::abs(tol * q), std::abs(e * q)))
        e = d, d = p / q;
      else
        d = mid, e = d;
    } else {
      d = mid, e = d;
    }
    a = b, fa = fb;
    b += std::abs(d) > tol ? d : (mid > 0 ? tol : -tol);
    fb = f(b);
  }
  return b;
}

}  // namespace

std::optional<SweepResult> Linearizer::sweep(const SweepSpec& spec, Diagnostics& diags) {
  Impl& I = *impl_;
  const CompiledModel& m = *m_;
  const auto t_start = std::chrono::steady_clock::now();
  if (!I.have_structure && !linearize(diags)) return std::nullopt;
  enum class What { parameter, input, state } what;
  int idx = m.index_of_parameter(spec.name);
  if (idx >= 0)
    what = What::parameter;
  else if ((idx = m.index_of_input(spec.name)) >= 0)
    what = What::input;
  else if ((idx = m.index_of_state(spec.name)) >= 0)
    what = What::state;
  else {
    diags.error(I.at, "--sweep " + spec.name + ": not a parameter, input or state of model " + m.name,
                "parameters: " + join(m.parameter_names) + "; inputs: " + join(m.input_names) +
                    "; states: " + join(m.state_names));
    return std::nullopt;
  }
  const bool speed = what == What::state && idx >= I.nq;
  const OperatingPoint base = I.base;
  // the point at value v: a speed scales every speed of the point together (a steady motion of a
  // system without forces that depend on the speeds' size, e.g. upright rolling, stays steady);
  // free values continue from the previous point
  const auto point_at = [&](double v, const OperatingPoint& from) {
    OperatingPoint P = I.free.empty() ? base : from;
    if (what == What::parameter)
      P.p[std::size_t(idx)] = v;
    else if (what == What::input)
      P.u[std::size_t(idx)] = v;
    else if (speed && base.x[std::size_t(idx)] != 0 && I.free.empty()) {
      const double f = v / base.x[std::size_t(idx)];
      for (int j = I.nq; j < I.nx; ++j) P.x[std::size_t(j)] = base.x[std::size_t(j)] * f;
    } else {
      P.x[std::size_t(idx)] = v;
    }
    return P;
  };
  const auto system_at = [&](double v, const OperatingPoint& from, LinearSystem& L, Diagnostics& d) {
    OperatingPoint P = point_at(v, from);
    return I.at_point(P, L, d, false, fmt::format("at {} = {:.12g}: ", spec.name, v));
  };
  SweepResult res;
  OperatingPoint from = base;
  for (int k = 0; k < spec.n; ++k) {
    const double v = spec.a + (spec.b - spec.a) * double(k) / double(spec.n - 1);
    LinearSystem L;
    if (!system_at(v, from, L, diags)) return std::nullopt;
    from = L.point;
    std::vector<cplx> lam = k == 0 ? sorted_eigenvalues(L.A) : eigenvalues(L.A);
    if (k > 0)
      lam = continue_branches(lam, res.branches.back(),
                              k >= 2 ? &res.branches[res.branches.size() - 2] : nullptr);
    res.values.push_back(v);
    res.branches.push_back(std::move(lam));
  }
  // stability boundaries: a branch whose real part changes between > tol and <= tol; tol covers
  // the sqrt(eps |A|) scatter of eigenvalues near a coalescence (double zero)
  const std::size_t nb = res.branches.empty() ? 0 : res.branches.front().size();
  const auto unstable = [&](const std::vector<cplx>& l, std::size_t b) {
    return l[b].real() > stability_tolerance(l);
  };
  for (std::size_t b = 0; b < nb; ++b)
    for (std::size_t k = 0; k + 1 < res.values.size(); ++k) {
      const auto& l0 = res.branches[k];
      const auto& l1 = res.branches[k + 1];
      if (unstable(l0, b) == unstable(l1, b)) continue;
      const double va = res.values[k], vb = res.values[k + 1];
      const double tol0 = stability_tolerance(l0), tol1 = stability_tolerance(l1);
      const bool oscillatory = std::abs(l0[b].imag()) > tol0 && std::abs(l1[b].imag()) > tol1;
      // the conjugate partner of an oscillatory branch crosses at the same value: report once
      if (oscillatory && l0[b].imag() < 0) continue;
      std::size_t zeros = 0;
      if (!oscillatory) {
        std::size_t z0 = 0, z1 = 0;
        for (const cplx& z : l0) z0 += std::abs(z) <= tol0;
        for (const cplx& z : l1) z1 += std::abs(z) <= tol1;
        zeros = std::min(z0, z1);
      }
      const cplx la = l0[b], lb = l1[b];
      const auto phi = [&](double v) {
        LinearSystem L;
        Diagnostics quiet;
        OperatingPoint seed = res.values.size() ? from : base;
        if (!system_at(v, seed, L, quiet)) return std::nan("");
        const std::vector<cplx> lam = eigenvalues(L.A);
        if (!oscillatory) return charpoly_coefficient(lam, zeros);
        const double s = (v - va) / (vb - va);
        const cplx guess = la + s * (lb - la);
        cplx best = lam.front();
        for (const cplx& z : lam)
          if (std::abs(z - guess) < std::abs(best - guess)) best = z;
        return best.real();
      };
      CriticalValue cv;
      cv.branch = int(b);
      cv.pair = oscillatory;
      cv.becomes_unstable = unstable(l1, b);
      const double fa = phi(va), fb = phi(vb);
      const double xtol = 1e-12 * std::max(std::abs(va), std::abs(vb));
      if (fa == 0 || fb == 0) {  // the boundary is a grid point (e.g. s = 0: A = 0 there)
        cv.value = fa == 0 ? va : vb;
        cv.how = oscillatory ? "Re(lambda) = 0 of a complex pair (Hopf), at a sweep point"
                             : fmt::format(
                                   "a real eigenvalue through 0 (z^{} coefficient of the characteristic "
                                   "polynomial = 0), at a sweep point",
                                   zeros);
      } else if (std::isfinite(fa) && std::isfinite(fb) && (fa > 0) != (fb > 0)) {
        cv.value = brent(phi, va, vb, fa, fb, xtol);
        cv.how =
            oscillatory
                ? "Re(lambda) = 0 of a complex pair (Hopf)"
                : fmt::format(
                      "a real eigenvalue through 0 (z^{} coefficient of the characteristic polynomial = 0)",
                      zeros);
      } else {
        // even multiplicity: bisect on the branch being unstable
        double lo = va, hi = vb;
        const bool ulo = unstable(l0, b);
        while (std::abs(hi - lo) > xtol) {
          const double mid = 0.5 * (lo + hi);
          LinearSystem L;
          Diagnostics quiet;
          if (!system_at(mid, from, L, quiet)) break;
          auto lam = continue_branches(eigenvalues(L.A), l0, nullptr);
          (unstable(lam, b) == ulo ? lo : hi) = mid;
        }
        cv.value = 0.5 * (lo + hi);
        cv.how = "bisection on Re(lambda) > 0 (no sign change of a smooth function)";
      }
      LinearSystem L;
      Diagnostics quiet;
      if (system_at(cv.value, from, L, quiet)) {
        const auto lam = eigenvalues(L.A);
        cv.lambda = lam.front();
        const cplx guess = 0.5 * (la + lb);
        for (const cplx& z : lam)
          if (std::abs(z) < std::abs(cv.lambda) ||
              (oscillatory && std::abs(z - guess) < std::abs(cv.lambda - guess)))
            cv.lambda = z;
      }
      const bool dup = std::any_of(res.critical.begin(), res.critical.end(), [&](const CriticalValue& o) {
        return std::abs(o.value - cv.value) <= 1e-9 * std::max(1.0, std::abs(cv.value));
      });
      if (!dup) res.critical.push_back(cv);
    }
  std::sort(res.critical.begin(), res.critical.end(),
            [](const auto& a, const auto& b) { return a.value < b.value; });
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace maggi::run

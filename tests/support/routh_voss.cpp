#include "support/routh_voss.hpp"

#include <stdexcept>

#include "derive/detail/assemble.hpp"
#include "parse/parse.hpp"

namespace maggi::test {

using namespace GiNaC;

struct RouthVoss::Impl {
  ModelSpec spec;
  int n = 0, m = 0, k = 0;
  std::vector<std::vector<ex>> R;  // (n x n) rows: constraints, then the speed definitions
  std::vector<ex> R0;              // (n) their velocity-free parts
  std::vector<ex> gamma;           // (n) d/dt(R) q' + d/dt(R0), at fixed q'
  std::vector<std::vector<ex>> M;  // (n x n) d^2T/dq'dq'
  std::vector<ex> h, Q;            // (n)
  std::vector<int> dependent;      // Hadamard
};

namespace {
double num(const ex& e, const exmap& values) {
  ex v = evalf(e.subs(values));
  if (!is_a<numeric>(v)) throw std::runtime_error("Routh-Voss: expression did not evaluate to a number");
  return ex_to<numeric>(v).to_double();
}
}  // namespace

RouthVoss::RouthVoss(const std::string& path) : impl_(new Impl) {
  Diagnostics d;
  auto spec = parse_model(path, d);
  if (!spec) throw std::runtime_error("Routh-Voss: cannot parse " + path + "\n" + format(d));
  Impl& I = *impl_;
  // T, Q and the velocity-form rows from bodies and physical constraints: the assembly is shared
  // with the code under test (tests/derive/test_assemble.cpp checks it against textbook forms).
  auto as = detail::assemble(*spec, d);
  if (!as) throw std::runtime_error("Routh-Voss: cannot assemble " + path + "\n" + format(d));
  I.spec = *spec;
  I.n = spec->n();
  I.m = static_cast<int>(as->constraints.size());
  I.k = I.n - I.m;
  const auto& c = spec->coordinates;
  std::vector<ex> rows;
  for (const auto& con : as->constraints) rows.push_back(con.expr);
  if (spec->completion == Completion::quasi_velocities) {
    for (const auto& w : spec->quasi_velocities) rows.push_back(w.expr.value);
  } else {
    I.dependent = spec->dependent;
    for (int i = 0; i < I.n; ++i)
      if (std::find(I.dependent.begin(), I.dependent.end(), i) == I.dependent.end()) rows.push_back(c[i].qd);
  }
  exmap zero;
  for (const auto& q : c) zero[q.qd] = 0;
  for (const auto& row : rows) {
    std::vector<ex> r;
    for (const auto& q : c) r.push_back(row.diff(q.qd));
    ex r0 = row.subs(zero);
    ex g = r0.diff(spec->t);
    for (int j = 0; j < I.n; ++j) {
      g += r0.diff(c[j].q) * c[j].qd;
      for (int i = 0; i < I.n; ++i) g += r[i].diff(c[j].q) * c[j].qd * c[i].qd;
    }
    for (int i = 0; i < I.n; ++i) g += r[i].diff(spec->t) * c[i].qd;
    I.R.push_back(r);
    I.R0.push_back(r0);
    I.gamma.push_back(g);
  }
  const ex& T = as->T;
  for (int i = 0; i < I.n; ++i) {
    ex p = T.diff(c[i].qd);
    std::vector<ex> Mi;
    for (int j = 0; j < I.n; ++j) Mi.push_back(p.diff(c[j].qd));
    I.M.push_back(Mi);
    ex h = p.diff(spec->t) - T.diff(c[i].q);
    for (int j = 0; j < I.n; ++j) h += p.diff(c[j].q) * c[j].qd;
    I.h.push_back(h);
    I.Q.push_back(as->Q[i]);
  }
}

RouthVoss::~RouthVoss() { delete impl_; }
int RouthVoss::n() const { return impl_->n; }
int RouthVoss::m() const { return impl_->m; }

void RouthVoss::evaluate(double t, const std::vector<double>& x, const std::vector<double>& p,
                         const std::vector<double>& u, std::vector<double>& xdot, std::vector<double>& lambda) const {
  const Impl& I = *impl_;
  const int n = I.n, m = I.m, k = I.k;
  const auto& c = I.spec.coordinates;
  exmap v;
  v[I.spec.t] = t;
  for (int i = 0; i < n; ++i) v[c[i].q] = x[i];
  for (size_t j = 0; j < p.size(); ++j) v[I.spec.parameters[j].sym] = p[j];
  for (size_t j = 0; j < u.size(); ++j) v[I.spec.inputs[j].sym] = u[j];
  // q' from the rows: constraints = 0, speed rows = w (Eq. 19 solved numerically)
  Eigen::MatrixXd R(n, n);
  Eigen::VectorXd rhs(n);
  for (int r = 0; r < n; ++r) {
    for (int j = 0; j < n; ++j) R(r, j) = num(I.R[r][j], v);
    rhs(r) = (r < m ? 0.0 : x[n + r - m]) - num(I.R0[r], v);
  }
  Eigen::VectorXd qd = R.fullPivLu().solve(rhs);
  for (int i = 0; i < n; ++i) v[c[i].qd] = qd(i);
  Eigen::VectorXd qdd, lam;
  saddle_point(v, R, qdd, lam);
  xdot.assign(n + k, 0);
  for (int i = 0; i < n; ++i) xdot[i] = qd(i);
  for (int a = 0; a < k; ++a) {
    double wd = num(I.gamma[m + a], v);
    for (int j = 0; j < n; ++j) wd += R(m + a, j) * qdd(j);
    xdot[n + a] = wd;
  }
  lambda.assign(m, 0);
  if (!I.dependent.empty()) {
    // lambda_H = a_dep^T lambda for the normalized rows a_dep^{-1} C of Eq. (40)
    Eigen::MatrixXd adep(m, m);
    for (int r = 0; r < m; ++r)
      for (int j = 0; j < m; ++j) adep(r, j) = R(r, I.dependent[j]);
    lam = adep.transpose() * lam;
  }
  for (int r = 0; r < m; ++r) lambda[r] = lam(r);
}

void RouthVoss::evaluate_rates(double t, const std::vector<double>& x, const std::vector<double>& p,
                               const std::vector<double>& u, std::vector<double>& xdot,
                               std::vector<double>& lambda) const {
  const Impl& I = *impl_;
  const int n = I.n, m = I.m;
  const auto& c = I.spec.coordinates;
  exmap v;
  v[I.spec.t] = t;
  for (int i = 0; i < n; ++i) {
    v[c[i].q] = x[i];
    v[c[i].qd] = x[n + i];
  }
  for (size_t j = 0; j < p.size(); ++j) v[I.spec.parameters[j].sym] = p[j];
  for (size_t j = 0; j < u.size(); ++j) v[I.spec.inputs[j].sym] = u[j];
  Eigen::MatrixXd R(m, n);
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < n; ++j) R(r, j) = num(I.R[r][j], v);
  Eigen::VectorXd qdd, lam;
  saddle_point(v, R, qdd, lam);
  xdot.assign(2 * n, 0);
  for (int i = 0; i < n; ++i) {
    xdot[i] = x[n + i];
    xdot[n + i] = qdd(i);
  }
  lambda.assign(lam.data(), lam.data() + m);
}

// [M -C^T; C 0] [q''; lambda] = [Q - h; -gamma] at the values v (q, q', t, parameters, inputs),
// C the first m rows of R.
void RouthVoss::saddle_point(exmap& v, const Eigen::MatrixXd& R, Eigen::VectorXd& qdd, Eigen::VectorXd& lambda) const {
  const Impl& I = *impl_;
  const int n = I.n, m = I.m;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  Eigen::VectorXd b(n + m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) K(i, j) = num(I.M[i][j], v);
    b(i) = num(I.Q[i], v) - num(I.h[i], v);
  }
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < n; ++j) {
      K(n + r, j) = R(r, j);
      K(j, n + r) = -R(r, j);
    }
    b(n + r) = -num(I.gamma[r], v);
  }
  Eigen::VectorXd sol = K.fullPivLu().solve(b);
  qdd = sol.head(n);
  lambda = sol.tail(m);
}

}  // namespace maggi::test

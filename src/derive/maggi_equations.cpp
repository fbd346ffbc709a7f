#include <fmt/format.h>

#include "derive/derive.hpp"
#include "derive/detail/assemble.hpp"
#include "derive/detail/block_solve.hpp"
#include "derive/detail/calculus.hpp"
#include "derive/detail/null_space.hpp"
#include "derive/detail/quasi_velocity_matrix.hpp"
#include "derive/detail/steps.hpp"

namespace maggi {

using namespace GiNaC;
using detail::DirectionalDerivative;

namespace {

// Closed forms (inlined steps, trig-normalized) are for display and the symbolic tests; past this
// size they would be the swollen trees the kernel avoids, so they are not formed.
constexpr int kClosedFormMaxN = 3;  // beyond, inverting a symbolically costs seconds for nothing readable
constexpr int kClosedFormMaxOps = 400;
// Past this (state size x steps) the symbolic Jacobian would dwarf the rhs; the header then
// evaluates it by central differences and says so.
constexpr long kJacobianMaxWork = 1500;

// Tree size up to `limit` (counts every occurrence; stops early).
int tree_size(const ex& e, int limit) {
  int n = 1;
  for (size_t i = 0; i < e.nops() && n <= limit; ++i) n += tree_size(e.op(i), limit - n);
  return n;
}

// A quantity this small (cos(q), -L, 1/L) is cheaper to repeat than to name, and repeating it lets
// GiNaC cancel what naming would hide (e.g. A*cos(q) - cos(q)*A). Products stay named: inlined
// into larger products they would merge and lose their sharing.
bool atom_like(const ex& e) {
  return is_a<symbol>(e) || is_a<numeric>(e) || is_a<constant>(e) ||
         (is_a<function>(e) && e.nops() == 1 && is_a<symbol>(e.op(0)));
}
bool small(const ex& e) {
  if (atom_like(e)) return true;
  if (is_a<mul>(e) && e.nops() == 2 && is_a<numeric>(e.op(1))) return atom_like(e.op(0));
  if (is_a<power>(e) && is_a<numeric>(e.op(1))) return atom_like(e.op(0));
  return false;
}

// count_ops without the DAG bookkeeping: these expressions are small and rarely share nodes.
int tree_ops(const ex& e) {
  if (is_a<symbol>(e) || is_a<numeric>(e) || is_a<constant>(e)) return 0;
  int n = 0;
  if (is_a<mul>(e) && is_a<numeric>(e.op(e.nops() - 1))) {
    bool minus_one = ex_to<numeric>(e.op(e.nops() - 1)) == -1;
    n = static_cast<int>(e.nops()) - (minus_one ? 2 : 1);
    for (size_t i = 0; i + 1 < e.nops(); ++i) n += tree_ops(e.op(i));
    return n;
  }
  if (is_a<add>(e) || is_a<mul>(e)) n = static_cast<int>(e.nops()) - 1;
  else n = 1;
  for (size_t i = 0; i < e.nops(); ++i) n += tree_ops(e.op(i));
  return n;
}

// Local simplification where it is cheap to try and measured to pay: expand and apply
// sin^2 + cos^2 = 1, kept only when it lowers the operation count.
ex locally_simplified(const ex& e) {
  if (tree_size(e, 80) > 80) return e;
  // Only sin^2 + cos^2 = 1 can shrink a product of sums here; without both there is nothing to try.
  if (!e.has(sin(wild(0))) || !e.has(cos(wild(0))) || !is_a<mul>(e) && !is_a<add>(e)) return e;
  ex x = e.expand();
  x = x.subs(pow(cos(wild(0)), 2) == 1 - pow(sin(wild(0)), 2), subs_options::algebraic).expand();
  return tree_ops(x) < tree_ops(e) ? x : e;
}

class StepBuilder {
 public:
  explicit StepBuilder(std::vector<Assignment>& steps) : steps_(steps) {}
  // A named intermediate; small right-hand sides are propagated instead.
  ex define(const std::string& name, const ex& rhs, bool simplify = true) {
    ex r = rhs.subs(alias_);
    if (simplify) r = locally_simplified(r);
    if (small(r)) return r;
    symbol s(fmt::format("{}{}_", name, counter_++));
    steps_.push_back({s, r});
    return s;
  }
  // Bind an existing symbol (q'_i) to a value.
  void bind(const symbol& s, const ex& rhs) {
    ex r = locally_simplified(rhs.subs(alias_));
    if (small(r)) {
      alias_[s] = r;
      return;
    }
    steps_.push_back({s, r});
  }
  const exmap& alias() const { return alias_; }

 private:
  std::vector<Assignment>& steps_;
  exmap alias_;
  int counter_ = 0;
};

// Forward-mode differentiation through the named steps, one pass per state direction.
void jacobian(MaggiSystem& S, StepBuilder& sb) {
  const int ns = S.n + S.k;
  if (static_cast<long>(ns) * static_cast<long>(S.steps.size()) > kJacobianMaxWork) return;
  std::vector<ex> state;
  for (const auto& q : S.q) state.push_back(q);
  for (const auto& w : S.w) state.push_back(w);
  S.dqd = matrix(S.n, ns);
  S.df = matrix(S.k, ns);
  S.dMbar.assign(ns, matrix(S.k, S.k));
  const std::vector<Assignment> steps = S.steps;  // the derivative steps are appended to S.steps
  for (int j = 0; j < ns; ++j) {
    DirectionalDerivative dd(exmap{{state[j], 1}});
    for (const auto& st : steps) {
      ex d = dd(st.rhs);
      // not simplified: the Jacobian is off the integrator's hot path, its cost is derivation time
      if (!d.is_zero()) dd.set(st.lhs, sb.define(fmt::format("d{}_", j), d, false));
    }
    for (int i = 0; i < S.n; ++i) S.dqd(i, j) = dd(ex(S.qd[i]).subs(S.qd_alias));
    for (int a = 0; a < S.k; ++a) {
      S.df(a, j) = dd(S.f[a]);
      for (int b = 0; b < S.k; ++b) S.dMbar[j](a, b) = dd(S.Mbar(a, b));
    }
  }
  S.jacobian_symbolic = true;
}

}  // namespace

std::optional<MaggiSystem> derive(const ModelSpec& spec, Diagnostics& d) {
  MaggiSystem S;
  // T, Q and the velocity-form constraint rows from bodies, forces and constraints (Eqs. 4, 11, 12).
  auto as = detail::assemble(spec, d);
  if (!as) return std::nullopt;
  S.name = spec.name;
  S.n = spec.n();
  S.m = static_cast<int>(as->constraints.size());
  S.k = S.n - S.m;
  S.t = spec.t;
  if (S.m >= S.n) {
    d.error(as->constraints.empty() ? SourceLoc{spec.file, 1, 1} : as->constraints.back().loc,
            fmt::format("{} constraints on {} coordinates leave no motion", S.m, S.n),
            "a system needs fewer constraints than coordinates (m < n)");
    return std::nullopt;
  }
  detail::Symbols sy;
  sy.n = S.n;
  sy.t = S.t;
  for (const auto& c : spec.coordinates) {
    S.q.push_back(c.q);
    S.qd.push_back(c.qd);
    S.qdd.push_back(c.qdd);
  }
  sy.q = S.q;
  sy.qd = S.qd;
  sy.qdd = S.qdd;
  std::vector<ex> point_syms{S.t};
  for (const auto& q : S.q) point_syms.push_back(q);
  for (const auto& p : spec.parameters) point_syms.push_back(p.sym);
  for (const auto& u : spec.inputs) point_syms.push_back(u.sym);

  // Eq. (11)
  S.T = as->T;
  std::vector<ex> p;
  try {
    S.E = detail::euler_lagrange(S.T, sy, &p);
  } catch (const std::exception& e) {
    d.error(as->T_loc, std::string("cannot differentiate the kinetic energy: ") + e.what());
    return std::nullopt;
  }
  S.Q = as->Q;
  S.V = as->V;
  S.formulation = spec.formulation;

  // Eq. (19)
  auto qv = detail::quasi_velocity_matrix(spec, as->constraints, sy, point_syms, d);
  if (!qv) return std::nullopt;
  S.a = qv->a;
  S.a_t = qv->a_t;
  S.w = qv->w;
  S.speed_names = qv->speed_names;
  S.hadamard = qv->hadamard;
  S.dependent = qv->dependent;
  S.singular = qv->singular;
  for (const auto& name : S.speed_names) S.wd.push_back(symbol(name + "_dot_"));
  S.rows = qv->rows;
  S.offsets = qv->offsets;
  for (int j = 0; j < S.m; ++j) {
    if (as->constraints[j].origin != detail::VelocityConstraint::Origin::holonomic) continue;
    S.holonomic_rows.push_back(j);
    S.position_residual.push_back(as->constraints[j].position);
  }
  if (S.formulation == Formulation::null_space) {
    detail::null_space_equations(S, p);
    return S;
  }

  StepBuilder sb(S.steps);
  auto define = [&](const std::string& name, const ex& rhs) { return sb.define(name, rhs); };
  auto plan_res = detail::plan_blocks(S.a, define);
  if (!plan_res.plan) {
    int row = plan_res.bad_rows.empty() ? 0 : plan_res.bad_rows.front();
    SourceLoc l = row < S.m ? as->constraints[row].loc : spec.completion_loc;
    if (plan_res.failure == detail::PlanFailure::block_too_large) {
      d.error(l, fmt::format("a has a coupled block of {} rows; closed-form block inverses stop at {}",
                             plan_res.bad_rows.size(), detail::kMaxClosedFormBlock),
              "choose quasi-velocities that decouple (e.g. one per coordinate where possible)");
    } else {
      d.error(l, "the completed constraint matrix a is singular",
              "the constraints and quasi-velocities must together determine every q' (Eq. 19)");
    }
    return std::nullopt;
  }
  const auto& plan = *plan_res.plan;
  lst config_syms{S.t};
  for (const auto& q : S.q) config_syms.append(q);
  S.strategy = detail::describe(plan, config_syms);
  for (size_t b = 0; b < plan.det.size(); ++b) {
    if (detail::free_of(plan.det[b], config_syms)) continue;  // a parameter, e.g. the hitch length L_k
    std::string cols;
    for (int c : plan.cols[b]) cols += (cols.empty() ? "" : ", ") + spec.coordinates[c].name + "'";
    if (!S.hadamard) S.singular.push_back({fmt::format("pivot determinant of a for {}", cols), plan.det[b]});
  }

  const int n = S.n, m = S.m, k = S.k;
  // Eq. (20): q' = A w + A_{n+1}, with A's columns from forward substitution.
  std::vector<std::vector<ex>> Acol(k);
  for (int b = 0; b < k; ++b) {
    std::vector<ex> e(n, 0);
    e[m + b] = 1;
    Acol[b] = detail::solve(S.a, plan, e, fmt::format("A_{}_", b), define);
  }
  std::vector<ex> minus_at(n);
  for (int i = 0; i < n; ++i) minus_at[i] = -S.a_t[i];
  std::vector<ex> An1 = detail::solve(S.a, plan, minus_at, "A_t_", define);
  for (int i = 0; i < n; ++i) {
    ex v = An1[i];
    for (int b = 0; b < k; ++b) v += Acol[b][i] * S.w[b];
    sb.bind(S.qd[i], v);
  }
  // q'' = A (omega' - d/dt(a) q' - d/dt(a_{n+1})), the constraint rows differentiated once more
  // and only then enforced (remark 3); c is q'' at wdot = 0.
  exmap dq_tangent;
  for (int i = 0; i < n; ++i) dq_tangent[S.q[i]] = S.qd[i];
  dq_tangent[S.t] = 1;
  DirectionalDerivative ddt_rows(dq_tangent);
  std::vector<ex> gamma(n);
  for (int r = 0; r < n; ++r) {
    ex row = S.a_t[r];
    for (int i = 0; i < n; ++i) row += S.a(r, i) * S.qd[i];
    gamma[r] = -ddt_rows(row);
  }
  std::vector<ex> c = detail::solve(S.a, plan, gamma, "c_", define);

  // E - Q at q'' = c, and M A_b as the derivative of the momenta along A_b.
  exmap qdd_to_c;
  for (int i = 0; i < n; ++i) qdd_to_c[S.qdd[i]] = c[i];
  std::vector<ex> r(n);
  for (int i = 0; i < n; ++i) r[i] = define("r_", S.E[i].subs(qdd_to_c) - S.Q[i]);
  std::vector<std::vector<ex>> y(k);
  for (int b = 0; b < k; ++b) {
    exmap tangent;
    for (int i = 0; i < n; ++i) tangent[S.qd[i]] = Acol[b][i];
    DirectionalDerivative along(tangent);
    std::vector<ex> MA(n);
    for (int i = 0; i < n; ++i) MA[i] = define(fmt::format("MA_{}_", b), along(p[i]));
    // Eq. (33): the nonholonomic components sum_i A^i_k (M A_b)_i, all k at once via a^T y = M A_b.
    y[b] = detail::solve_transposed(S.a, plan, MA, fmt::format("I_{}_", b), define);
  }
  std::vector<ex> y0 = detail::solve_transposed(S.a, plan, r, "I_r_", define);

  // Eq. (35b): I_k - Theta_k = 0 for k = m+1..n, i.e. Mbar wdot = f.
  S.Mbar = matrix(k, k);
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b < k; ++b) S.Mbar(a, b) = y[b][m + a].subs(sb.alias());
    S.f.push_back((-y0[m + a]).subs(sb.alias()));
  }
  // Eq. (50): lambda_k = I_k - Theta_k for k = 1..m.
  S.lambda_w = matrix(m, k);
  for (int j = 0; j < m; ++j) {
    S.lambda0.push_back(y0[j].subs(sb.alias()));
    for (int b = 0; b < k; ++b) S.lambda_w(j, b) = y[b][j].subs(sb.alias());
  }
  for (int j = 0; j < m; ++j) {
    ex row = S.a_t[j];
    for (int i = 0; i < n; ++i) row += S.a(j, i) * S.qd[i];
    S.residual.push_back(row);
  }
  // Steps may still name aliased q' symbols: rewrite them once.
  for (auto& st : S.steps) st.rhs = st.rhs.subs(sb.alias());
  S.qd_alias = sb.alias();

  if (n <= kClosedFormMaxN) {
    auto closed = [&](const ex& e) { return trig_normalize(inline_steps(e.subs(sb.alias()), S.steps).subs(sb.alias())); };
    for (int i = 0; i < n; ++i) S.qd_closed.push_back(closed(S.qd[i]));
    for (int a = 0; a < k; ++a) {
      ex e = -S.f[a];
      for (int b = 0; b < k; ++b) e += S.Mbar(a, b) * S.wd[b];
      S.maggi_closed.push_back(closed(e));
    }
    for (int j = 0; j < m; ++j) {
      ex e = S.lambda0[j];
      for (int b = 0; b < k; ++b) e += S.lambda_w(j, b) * S.wd[b];
      S.reaction_closed.push_back(closed(e));
    }
    // Eq. (21): A in closed form, and Eq. (33): I_k = sum_i A^i_k E_i before the kinematics.
    matrix inv = S.a.inverse();
    S.A = matrix(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) S.A(i, j) = trig_normalize(inv(i, j));
    S.A_closed_form = true;
    // Past a few hundred operations a closed form is no longer something to read: drop it.
    int ops = 0;
    for (const auto& e : S.maggi_closed) ops += count_ops(e);
    for (const auto& e : S.reaction_closed) ops += count_ops(e);
    if (ops > kClosedFormMaxOps) {
      S.qd_closed.clear();
      S.maggi_closed.clear();
      S.reaction_closed.clear();
    }
    for (int kk = 0; kk < n; ++kk) {
      ex e = 0;
      for (int i = 0; i < n; ++i) e += S.A(i, kk) * S.E[i];
      S.I_closed.push_back(trig_normalize(e));
    }
  }
  jacobian(S, sb);
  return S;
}

}  // namespace maggi

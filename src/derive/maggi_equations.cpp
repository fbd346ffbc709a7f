#include <fmt/format.h>

#include "derive/derive.hpp"
#include "derive/detail/assemble.hpp"
#include "derive/detail/block_solve.hpp"
#include "derive/detail/calculus.hpp"
#include "derive/detail/expr_utils.hpp"
#include "derive/detail/null_space.hpp"
#include "derive/detail/quasi_velocity_matrix.hpp"
#include "derive/detail/simplify.hpp"
#include "derive/detail/steps.hpp"
#include "derive/detail/unit_norm.hpp"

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

// Tree size up to `limit` (counts every occurrence; stops early), noting sin and cos nodes.
struct Scan {
  int size = 0;
  bool sin = false, cos = false;
};
void scan(const ex& e, int limit, Scan& s) {
  ++s.size;
  if (detail::node_kind(e) == detail::Node::function) {
    s.sin = s.sin || is_ex_the_function(e, sin);
    s.cos = s.cos || is_ex_the_function(e, cos);
  }
  for (size_t i = 0; i < e.nops() && s.size <= limit; ++i) scan(e.op(i), limit, s);
}

// A quantity this small (cos(q), -L, 1/L) is cheaper to repeat than to name, and repeating it lets
// GiNaC cancel what naming would hide (e.g. A*cos(q) - cos(q)*A). Products stay named: inlined
// into larger products they would merge and lose their sharing.
bool atom_like(const ex& e) {
  switch (detail::node_kind(e)) {
    case detail::Node::symbol:
    case detail::Node::numeric:
    case detail::Node::constant: return true;
    case detail::Node::function: return e.nops() == 1 && detail::node_kind(e.op(0)) == detail::Node::symbol;
    default: return false;
  }
}
bool small(const ex& e) {
  switch (detail::node_kind(e)) {
    case detail::Node::mul: return e.nops() == 2 && detail::node_kind(e.op(1)) == detail::Node::numeric && atom_like(e.op(0));
    case detail::Node::power: return detail::node_kind(e.op(1)) == detail::Node::numeric && atom_like(e.op(0));
    default: return atom_like(e);
  }
}

// count_ops without the DAG bookkeeping: these expressions are small and rarely share nodes.
int tree_ops(const ex& e) {
  const detail::Node kind = detail::node_kind(e);
  if (kind == detail::Node::symbol || kind == detail::Node::numeric || kind == detail::Node::constant) return 0;
  const size_t nops = e.nops();
  int n = 0;
  if (kind == detail::Node::mul) {
    const ex last = e.op(nops - 1);
    if (detail::node_kind(last) == detail::Node::numeric) {
      bool minus_one = ex_to<numeric>(last) == -1;
      n = static_cast<int>(nops) - (minus_one ? 2 : 1);
      for (size_t i = 0; i + 1 < nops; ++i) n += tree_ops(e.op(i));
      return n;
    }
  }
  if (kind == detail::Node::add || kind == detail::Node::mul) n = static_cast<int>(nops) - 1;
  else n = 1;
  for (size_t i = 0; i < nops; ++i) n += tree_ops(e.op(i));
  return n;
}

// Local simplification where it is cheap to try and measured to pay: expand and apply
// sin^2 + cos^2 = 1, kept only when it lowers the operation count.
ex locally_simplified(const ex& e) {
  const detail::Node kind = detail::node_kind(e);
  if (kind != detail::Node::mul && kind != detail::Node::add) return e;
  Scan sc;
  scan(e, 80, sc);
  // Only sin^2 + cos^2 = 1 can shrink a product of sums here; without both there is nothing to try.
  if (sc.size > 80 || !sc.sin || !sc.cos) return e;
  ex x = detail::cos_squared_to_sine(e.expand()).expand();
  return tree_ops(x) < tree_ops(e) ? x : e;
}

class StepBuilder {
 public:
  explicit StepBuilder(std::vector<Assignment>& steps) : steps_(steps) {}
  // A named intermediate; small right-hand sides are propagated instead.
  ex define(const std::string& name, const ex& rhs) { return define_substituted(name, rhs.subs(alias_)); }
  // The same for a rhs already free of aliased q' symbols.
  ex define_substituted(const std::string& name, const ex& rhs) {
    ex r = locally_simplified(rhs);
    if (small(r)) return r;
    symbol s(fmt::format("{}{}_", name, counter_++));
    steps_.push_back({s, r});
    return s;
  }
  // A named derivative of steps already free of aliased q' (as every step is once the
  // kinematics are bound): no substitution, no simplification.
  ex define_derivative(const std::string& name, const ex& rhs) {
    if (small(rhs)) return rhs;
    symbol s(fmt::format("{}{}_", name, counter_++));
    steps_.push_back({s, rhs});
    return s;
  }
  // Bind an existing symbol (q'_i) to a value.
  void bind(const symbol& s, const ex& rhs) {
    ex r = locally_simplified(rhs.subs(alias_));
    if (small(r)) {
      alias_[s] = r;
      stale_ = steps_.size();
      return;
    }
    steps_.push_back({s, r});
  }
  const exmap& alias() const { return alias_; }
  // Steps defined before the last alias was bound may still name aliased q' symbols: rewrite those
  // (the later ones were substituted with the complete aliases when defined).
  void substitute_stale_aliases() {
    for (size_t i = 0; i < stale_ && i < steps_.size(); ++i) steps_[i].rhs = steps_[i].rhs.subs(alias_);
    stale_ = 0;
  }

 private:
  std::vector<Assignment>& steps_;
  exmap alias_;
  size_t stale_ = 0;  // steps_[0, stale_) were defined before the last alias was bound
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
  // Which state variables each step depends on (through earlier steps): a step free of x_j has
  // d/dx_j = 0 and is skipped, and within a step only sub-expressions containing x_j are visited.
  detail::Dependencies deps(state);
  for (const auto& st : steps) deps.define(st.lhs, st.rhs);
  std::vector<ex> qd(S.n);
  for (int i = 0; i < S.n; ++i) qd[i] = ex(S.qd[i]).subs(S.qd_alias);
  for (int j = 0; j < ns; ++j) {
    DirectionalDerivative dd(exmap{{state[j], 1}}, &deps, deps.bit(j));
    for (const auto& st : steps) {
      if (!deps.may_contain(st.lhs, j)) continue;
      ex d = dd(st.rhs);
      // not simplified: the Jacobian is off the integrator's hot path, its cost is derivation time
      if (!d.is_zero()) dd.set(st.lhs, sb.define_derivative(fmt::format("d{}_", j), d));
    }
    for (int i = 0; i < S.n; ++i) S.dqd(i, j) = dd(qd[i]);
    for (int a = 0; a < S.k; ++a) {
      S.df(a, j) = dd(S.f[a]);
      for (int b = 0; b < S.k; ++b) S.dMbar[j](a, b) = dd(S.Mbar(a, b));
    }
  }
  S.jacobian_symbolic = true;
}

}  // namespace

std::string reaction_name(const MaggiSystem& sys, int j) {
  const std::string& name = j < static_cast<int>(sys.constraint_names.size()) ? sys.constraint_names[j] : std::string();
  return name.empty() ? fmt::format("lambda_{}", j + 1) : "lambda_" + name;
}

std::optional<MaggiSystem> derive(const ModelSpec& spec, Diagnostics& d, const DeriveOptions& options) {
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
  for (const auto& c : as->constraints) S.constraint_names.push_back(c.name);
  for (int j = 0; j < S.m; ++j) {
    if (as->constraints[j].origin != detail::VelocityConstraint::Origin::holonomic) continue;
    S.holonomic_rows.push_back(j);
    S.position_residual.push_back(as->constraints[j].position);
  }
  auto simplest_singular_sets = [&S] {
    for (auto& s : S.singular)
      if (s.full.is_zero()) s.full = s.expression, s.expression = simplest_pivot(s.expression);
  };
  if (S.formulation == Formulation::null_space) {
    detail::null_space_equations(S, p);
    simplest_singular_sets();
    return S;
  }

  StepBuilder sb(S.steps);
  auto define = [&](const std::string& name, const ex& rhs) { return sb.define(name, rhs); };
  lst config_syms{S.t};
  for (const auto& q : S.q) config_syms.append(q);
  auto plan_res = detail::plan_blocks(S.a, define, config_syms, qv->known_blocks);
  if (!plan_res.plan) {
    int row = plan_res.bad_rows.empty() ? 0 : plan_res.bad_rows.front();
    SourceLoc l = row < S.m ? as->constraints[row].loc : spec.completion_loc;
    d.error(l, "the completed constraint matrix a is singular",
            "the constraints and quasi-velocities must together determine every q' (Eq. 19)");
    return std::nullopt;
  }
  const auto& plan = *plan_res.plan;
  S.strategy = detail::describe(plan, config_syms);
  // Every division of the solve that depends on q or t is a singular set: the q-dependent block
  // determinants (in the Hadamard form their product is det a_D, Eq. 36) and any elimination pivot
  // that had to depend on q. The summary's count (describe) is of the same list.
  for (size_t b = 0; b < plan.det.size(); ++b) {
    std::string cols;
    for (int c : plan.cols[b]) cols += (cols.empty() ? "" : ", ") + spec.coordinates[c].name + "'";
    for (const auto& piv : plan.config_pivots[b])
      S.singular.push_back({fmt::format("elimination pivot of the coupled block of a for {}", cols), piv, 0});
    if (detail::free_of(plan.det[b], config_syms)) continue;  // a parameter, e.g. the hitch length L_k
    const std::string what = S.hadamard ? fmt::format("pivot of the dependent velocities {}", cols)
                                        : fmt::format("pivot determinant of a for {}", cols);
    S.singular.push_back({what, plan.det[b], 0});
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
  // One substitution pass over each E_i: q'' -> c and the aliased q' (c is already free of them).
  exmap qdd_to_c = sb.alias();
  for (int i = 0; i < n; ++i) qdd_to_c[S.qdd[i]] = c[i];
  detail::Substitution at_c(qdd_to_c);
  std::vector<ex> r(n);
  for (int i = 0; i < n; ++i) r[i] = sb.define_substituted("r_", at_c(S.E[i]) - at_c(S.Q[i]));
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
  if (S.hadamard) {
    // a holds the model's rows C (no a_D^{-1} is formed); the reactions are reported for the
    // normalized rows a_D^{-1} C of Eq. (40), whose multipliers are lambda_H = a_D^T lambda
    // (sum_k lambda_k C^k = sum_k lambda_H,k (a_D^{-1} C)^k), so that lambda_k = E_k - Q_k (Eq. 54).
    std::vector<ex> l0(m, 0);
    matrix lw(m, k);
    for (int j = 0; j < m; ++j)
      for (int l = 0; l < m; ++l) {
        const ex c = S.rows(l, S.dependent[j]);
        if (c.is_zero()) continue;
        l0[j] += c * S.lambda0[l];
        for (int b = 0; b < k; ++b) lw(j, b) += c * S.lambda_w(l, b);
      }
    S.lambda0 = l0;
    S.lambda_w = lw;
  }
  for (int j = 0; j < m; ++j) {
    ex row = S.a_t[j];
    for (int i = 0; i < n; ++i) row += S.a(j, i) * S.qd[i];
    S.residual.push_back(row);
  }
  sb.substitute_stale_aliases();
  S.qd_alias = sb.alias();
  if (options.reduce_unit_norm) {
    std::vector<detail::UnitQuaternion> quats;
    for (const auto& b : spec.bodies)
      if (b.quaternion && b.quaternion->norm_row >= 0) {
        detail::UnitQuaternion e;
        for (int j = 0; j < 4; ++j) e[j] = S.q[b.quaternion->coordinate[j]];
        quats.push_back(e);
      }
    detail::reduce_unit_norm(S, quats);
  }
  if (options.simplify) detail::simplify_steps(S);
  simplest_singular_sets();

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

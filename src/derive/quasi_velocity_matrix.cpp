#include <Eigen/Dense>
#include <fmt/format.h>

#include <array>
#include <random>
#include <sstream>
#include <unordered_map>

#include "derive/detail/calculus.hpp"
#include "derive/detail/quasi_velocity_matrix.hpp"
#include "parse/quaternion.hpp"

namespace maggi::detail {

using namespace GiNaC;

bool linear_row(const ex& row, const Symbols& s, std::vector<ex>& coeffs, ex& offset) {
  coeffs.assign(s.n, 0);
  exmap zero;
  for (int i = 0; i < s.n; ++i) zero[s.qd[i]] = 0;
  Dependencies deps(std::vector<ex>(s.qd.begin(), s.qd.end()));
  for (int i = 0; i < s.n; ++i) {
    coeffs[i] = partial(row, s.qd[i], &deps, i);
    // A coefficient free of every q' is linear as it stands; only one containing some q' needs
    // the (costly) check that those q' cancel.
    for (int j = 0; j < s.n; ++j)
      if (deps.may_contain(coeffs[i], j) && !normal(coeffs[i].diff(s.qd[j])).is_zero()) return false;
  }
  offset = row.subs(zero);
  return true;
}

namespace {

// Numerical rank of `rows` at three random configurations: a structural property of the model
// should hold at all of them, so the largest rank seen counts. Entry values are cached, since the
// checks are repeated as rows are added.
class RankProbe {
 public:
  explicit RankProbe(const std::vector<ex>& point_syms) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> dist(0.3, 1.7);
    for (auto& pt : points_)
      for (const auto& sy : point_syms) pt[sy] = dist(rng);
  }
  int rank(const std::vector<std::vector<ex>>& rows, int n) {
    // an empty matrix (no constraint rows, no coordinates) has rank 0; Eigen's LU of it reads the
    // largest column sum of no columns (an assertion, undefined behaviour under NDEBUG)
    if (rows.empty() || n == 0) return 0;
    int best = 0;
    for (int trial = 0; trial < kTrials; ++trial) {
      Eigen::MatrixXd M(rows.size(), n);
      for (size_t r = 0; r < rows.size(); ++r)
        for (int c = 0; c < n; ++c) M(r, c) = value(rows[r][c], trial);
      Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
      lu.setThreshold(1e-10);
      best = std::max(best, static_cast<int>(lu.rank()));
    }
    return best;
  }

 private:
  static constexpr int kTrials = 3;
  double value(const ex& e, int trial) {
    if (is_a<numeric>(e)) return ex_to<numeric>(e).to_double();
    auto it = cache_.find(e);
    if (it == cache_.end()) {
      std::array<double, kTrials> v{};
      for (int k = 0; k < kTrials; ++k) v[k] = evaluate_double(e, points_[k]);
      it = cache_.emplace(e, v).first;
    }
    return it->second[trial];
  }
  std::array<std::map<ex, double, ex_is_less>, kTrials> points_;
  std::unordered_map<ex, std::array<double, kTrials>, std::hash<ex>, ex_is_equal> cache_;
};

}  // namespace

std::optional<QuasiVelocityMatrix> quasi_velocity_matrix(const ModelSpec& spec,
                                                         const std::vector<VelocityConstraint>& constraints,
                                                         const Symbols& s, const std::vector<ex>& point_syms,
                                                         Diagnostics& d) {
  const int n = spec.n(), m = static_cast<int>(constraints.size());
  QuasiVelocityMatrix out;
  RankProbe probe(point_syms);
  std::vector<std::vector<ex>> rows;
  std::vector<ex> offsets;
  for (int k = 0; k < m; ++k) {
    std::vector<ex> c;
    ex off;
    const auto& f = constraints[k];
    if (!linear_row(f.expr, s, c, off)) {
      d.error(f.loc, "constraint is not linear in the velocities",
              "Maggi's equations take constraints sum_i a_i(q,t) q_i' + a_0(q,t) = 0 (Eq. 4); "
              "write nonlinear ones at position level or linearize them");
      return std::nullopt;
    }
    bool any = false;
    for (const auto& ci : c) any = any || !ci.is_zero();
    if (!any) {
      d.error(f.loc, "constraint has no velocity in it", "a velocity constraint must contain at least one q'");
      return std::nullopt;
    }
    rows.push_back(c);
    offsets.push_back(off);
    if (probe.rank(rows, n) < k + 1) {
      d.error(f.loc,
              k == 0 ? std::string("constraint is degenerate")
                     : fmt::format("constraints are dependent: constraint {} is a combination of the ones before it", k + 1),
              "the m constraint rows must have rank m (Eq. 4); remove the redundant one");
      return std::nullopt;
    }
  }
  out.rows = matrix(m, n);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < n; ++c) out.rows(r, c) = rows[r][c];
  out.offsets = offsets;
  if (spec.completion == Completion::none) {
    out.a = out.rows;
    out.a_t = offsets;
    return out;
  }
  if (spec.completion == Completion::quasi_velocities) {
    if (static_cast<int>(spec.quasi_velocities.size()) != n - m) {
      int formed = 0;
      for (const auto& b : spec.bodies) formed += b.quaternion ? 3 : 0;
      d.error(spec.completion_loc,
              formed ? fmt::format("{} quasi-velocities ({} formed for the quaternion bodies, {} given), but n - m = "
                                   "{} - {} = {} are needed",
                                   spec.quasi_velocities.size(), formed, spec.quasi_velocities.size() - formed, n, m,
                                   n - m)
                     : fmt::format("{} quasi-velocities given, but n - m = {} - {} = {} are needed",
                                   spec.quasi_velocities.size(), n, m, n - m),
              formed ? "a quaternion body's speeds are formed for it (its angular velocity); give one more completing "
                       "row per remaining degree of freedom under quasi_velocities (Eq. 19)"
                     : "give one completing row per degree of freedom (Eq. 19)");
      return std::nullopt;
    }
    for (int j = 0; j < n - m; ++j) {
      const auto& w = spec.quasi_velocities[j];
      std::vector<ex> c;
      ex off;
      if (!linear_row(w.expr.value, s, c, off)) {
        d.error(w.expr.loc, fmt::format("quasi-velocity '{}' is not linear in the velocities", w.name),
                "quasi-velocities are linear combinations of the q' (Eq. 19)");
        return std::nullopt;
      }
      rows.push_back(c);
      offsets.push_back(off);
      if (probe.rank(rows, n) < m + j + 1) {
        d.error(w.expr.loc, fmt::format("quasi-velocity '{}' leaves the matrix a singular", w.name),
                "each completing row must be independent of the constraints and of the rows before it (Eq. 19); "
                "e.g. do not repeat a constraint direction");
        return std::nullopt;
      }
      out.w.push_back(w.sym);
      out.speed_names.push_back(w.name);
    }
  } else {
    if (static_cast<int>(spec.dependent.size()) != m) {
      d.error(spec.completion_loc,
              fmt::format("{} dependent velocities named, but there are {} constraints", spec.dependent.size(), m),
              "name one dependent coordinate per constraint (Eq. 36)");
      return std::nullopt;
    }
    // Hadamard form (Eqs. 36-41): omega^k = q'^k - sum b^k_i q'^i - b^k_{n+1} are the rows
    // premultiplied by a_D^{-1}. Premultiplying the constraint rows changes neither the columns
    // m+1..n of A = a^{-1} (so neither q' nor Maggi's equations (35b)) nor the solvability, so a
    // keeps the model's rows and a_D^{-1} is never formed: the block-triangular solve of a
    // (block_solve.cpp) handles a_D as it handles any a, and only the reactions are mapped to the
    // rows of Eq. (40) (maggi_equations.cpp).
    std::vector<std::vector<ex>> dep_rows;
    for (int k = 0; k < m; ++k) {
      std::vector<ex> r(m);
      for (int j = 0; j < m; ++j) r[j] = rows[k][spec.dependent[j]];
      dep_rows.push_back(r);
    }
    if (probe.rank(dep_rows, m) < m) {
      std::string names;
      for (int j : spec.dependent) names += (names.empty() ? "" : ", ") + spec.coordinates[j].name + "'";
      d.error(spec.completion_loc, fmt::format("the constraints cannot be solved for {}: their pivot block is singular", names),
              "choose dependent velocities that the constraints determine (the m x m block of a must be nonsingular)");
      return std::nullopt;
    }
    std::vector<char> is_dep(n, 0);
    for (int j : spec.dependent) is_dep[j] = 1;
    for (int i = 0; i < n; ++i) {
      if (is_dep[i]) continue;
      std::vector<ex> r(n, 0);
      r[i] = 1;
      rows.push_back(r);
      offsets.push_back(0);
      out.w.push_back(symbol(spec.coordinates[i].name + "_dot"));
      out.speed_names.push_back(spec.coordinates[i].name + "_dot");
    }
    out.hadamard = true;
    out.dependent = spec.dependent;
  }
  out.a = matrix(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) out.a(r, c) = rows[r][c];
  out.a_t = offsets;
  if (spec.completion == Completion::quasi_velocities) {
    // Each quaternion's rows 2 [e^T; G] (its norm row: after the velocity rows among the holonomic
    // ones; its speeds at m + first_speed) and their inverse on |e| = 1, [e, G^T] / 2.
    for (const auto& b : spec.bodies) {
      if (!b.quaternion) continue;
      const auto& qo = *b.quaternion;
      quaternion::Row4 e;
      for (int j = 0; j < 4; ++j) e[j] = spec.coordinates[qo.coordinate[j]].q;
      const auto G = quaternion::G(e);
      KnownBlock kb;
      kb.rows = {static_cast<int>(spec.constraints.size()) + qo.norm_row};
      for (int j = 0; j < 3; ++j) kb.rows.push_back(m + qo.first_speed + j);
      kb.cols.assign(qo.coordinate.begin(), qo.coordinate.end());
      kb.inverse = matrix(4, 4);
      for (int i = 0; i < 4; ++i) {
        kb.inverse(i, 0) = e[i] / 2;
        for (int j = 0; j < 3; ++j) kb.inverse(i, j + 1) = G[j][i] / 2;
      }
      kb.det = 16;
      kb.what = "the quaternion of " + b.name;
      out.known_blocks.push_back(kb);
    }
  }
  return out;
}

}  // namespace maggi::detail

namespace maggi {

using namespace GiNaC;

// Each factor of the pivot that vanishes somewhere: cos(u) at u = pi/2 + k pi, sin(u) at u = k pi;
// a number or a negative power is no set at all; anything else is the equation FACTOR = 0. Past
// kMaxWhere characters the text is cut (the full expression is in --stats).
std::string SingularSet::where() const {
  std::vector<std::string> parts;
  auto factor = [&](const ex& f) {
    if (is_a<numeric>(f)) return;
    if (is_a<power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_negative()) return;
    const bool pow_n = is_a<power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_pos_integer();
    const ex b = pow_n ? f.op(0) : f;
    if (is_a<numeric>(b)) return;
    std::ostringstream os;
    if (is_a<function>(b) && b.nops() == 1 && is_a<symbol>(b.op(0))) {
      os << b.op(0);
      const std::string fn = ex_to<function>(b).get_name();
      if (fn == "cos") return parts.push_back(os.str() + " = pi/2 + k pi");
      if (fn == "sin") return parts.push_back(os.str() + " = k pi");
      os.str("");
    }
    os << b << " = 0";
    parts.push_back(os.str());
  };
  if (is_a<mul>(expression))
    for (size_t i = 0; i < expression.nops(); ++i) factor(expression.op(i));
  else
    factor(expression);
  if (parts.empty()) return "nowhere (the pivot is a nonzero constant)";
  std::string s;
  for (size_t i = 0; i < parts.size(); ++i) s += (i ? " or " : "") + parts[i];
  if (s.size() > kMaxWhere)
    s = fmt::format("{}... ({} operations; the full expression is in --stats)", s.substr(0, kMaxWhere - 40),
                    count_ops(expression));
  return s;
}

}  // namespace maggi

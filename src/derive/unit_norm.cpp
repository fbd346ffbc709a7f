// Reduction modulo a quaternion's unit norm (README "Quaternion orientation"). The paper's remark 3
// lets the constraints be enforced once every differentiation is done: E_i(T) (Eq. 11), the
// momenta's derivatives along A_b and the rows' time derivatives are formed with e free, after
// which Maggi's equations (35b) and the reactions (50) are needed only on the constraint manifold,
// where e.e = 1. There a polynomial in e may be replaced by its remainder modulo e.e - 1: with e_l
// the leading component, e_l^k -> e_l^(k mod 2) (1 - sum_{j != l} e_j^2)^(k div 2). The remainder
// is unique, so what cancels on |e| = 1 (G G^T = |e|^2 1, whence the mass matrix's |e|^4 J)
// cancels in it.
#include "derive/detail/unit_norm.hpp"

#include <functional>
#include <set>

#include "derive/derive.hpp"
#include "derive/detail/expr_utils.hpp"
#include "derive/detail/simplify.hpp"

namespace maggi::detail {

using namespace GiNaC;

namespace {

// Past this many nodes a step is neither expanded nor substituted into its users (the inlined
// polynomials of the library's quaternion models are below 300; an expansion beyond would cost
// derivation time for a tree CSE could not shorten).
constexpr int kMaxNodes = 4000;

int nodes(const ex& e, int limit) {
  int n = 1;
  for (size_t i = 0; i < e.nops() && n <= limit; ++i) n += nodes(e.op(i), limit - n);
  return n;
}

struct LeadingSquares : map_function {
  const symbol& lead;
  ex rest;  // 1 - sum of the other components' squares
  LeadingSquares(const symbol& l, const ex& r) : lead(l), rest(r) {}
  ex operator()(const ex& e) override {
    if (node_kind(e) == Node::power && e.op(0).is_equal(lead) && e.op(1).info(info_flags::posint)) {
      const int k = ex_to<numeric>(e.op(1)).to_int();
      if (k >= 2) return pow(lead, k % 2) * pow(rest, k / 2);
      return e;
    }
    if (is_leaf(e)) return e;
    return e.map(*this);
  }
};

}  // namespace

ex remainder_modulo_norm(const ex& p, const UnitQuaternion& e, int lead) {
  ex rest = 1;
  for (int j = 0; j < 4; ++j)
    if (j != lead) rest -= pow(e[j], 2);
  return LeadingSquares{e[lead], rest}(p.expand()).expand();
}

ex shortest_on_unit_norm(const ex& p, const std::vector<UnitQuaternion>& quats) {
  ex best = p;
  for (const UnitQuaternion& e : quats) {
    bool has = false;
    for (const symbol& c : e) has = has || best.has(c);
    if (!has) continue;
    ex here = best;
    int ops = tree_ops(best);
    for (int lead = 0; lead < 4; ++lead) {
      const ex r = remainder_modulo_norm(best, e, lead);
      const int o = tree_ops(r);
      if (o < ops) here = r, ops = o;
    }
    best = here;
  }
  return best;
}

void reduce_unit_norm(MaggiSystem& S, const std::vector<UnitQuaternion>& quats) {
  if (quats.empty()) return;
  std::set<ex, ex_is_less> components;
  for (const auto& e : quats) components.insert(e.begin(), e.end());
  auto has_component = [&](const ex& x) {
    for (const ex& c : components)
      if (x.has(c)) return true;
    return false;
  };
  // The kinematics q' = A w (Eq. 20) and what they are made of stay as formed: A = [e, G^T]/2 is
  // linear in e (nothing to reduce), and e' = G^T omega_b / 2 keeps e.e' = 0 exactly, also off
  // |e| = 1, which is what bounds the norm row's drift (README "Drift control").
  std::set<ex, ex_is_less> kinematic(S.qd.begin(), S.qd.end());
  for (auto it = S.steps.rbegin(); it != S.steps.rend(); ++it) {
    if (!kinematic.count(it->lhs)) continue;
    const std::function<void(const ex&)> collect = [&](const ex& x) {
      if (node_kind(x) == Node::symbol) kinematic.insert(x);
      for (size_t i = 0; i < x.nops(); ++i) collect(x.op(i));
    };
    collect(it->rhs);
  }
  // Each step with its e-polynomial predecessors substituted, reduced; kept where it has fewer
  // operations than the step as it was, and substituted into its users in either case (so that a
  // product of steps, G times M A_b, is seen as the polynomial it is).
  exmap inlined;
  auto substituted = [&](const ex& x) {
    return inlined.empty() ? x : x.subs(inlined, subs_options::no_pattern);
  };
  auto rewrite = [&](const ex& x, bool keep_inlined, const symbol* name) -> ex {
    const ex inl = substituted(x);
    if (!has_component(inl) || nodes(inl, kMaxNodes) > kMaxNodes) return x;
    const ex r = shortest_on_unit_norm(inl.expand(), quats);
    if (keep_inlined && name && nodes(r, kMaxNodes) <= kMaxNodes) inlined[*name] = r;
    return tree_ops(r) < tree_ops(x) ? r : x;
  };
  for (auto& st : S.steps) {
    if (kinematic.count(st.lhs)) {
      // substituted into the dynamics' steps as it is (e' in w), itself left as formed
      const ex inl = substituted(st.rhs);
      if (nodes(inl, kMaxNodes) <= kMaxNodes) inlined[st.lhs] = inl;
      continue;
    }
    st.rhs = rewrite(st.rhs, true, &st.lhs);
  }
  for (int a = 0; a < S.k; ++a) {
    for (int b = 0; b < S.k; ++b) S.Mbar(a, b) = rewrite(S.Mbar(a, b), false, nullptr);
    S.f[a] = rewrite(S.f[a], false, nullptr);
  }
  for (int j = 0; j < S.m; ++j) {
    S.lambda0[j] = rewrite(S.lambda0[j], false, nullptr);
    for (int b = 0; b < S.k; ++b) S.lambda_w(j, b) = rewrite(S.lambda_w(j, b), false, nullptr);
  }
}

}  // namespace maggi::detail

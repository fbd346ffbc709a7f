// Simplification that pays: trigonometric identities and common factors, applied where they lower
// the operation count, to the named steps before the kernels are built (issue 14) and to what a
// person reads (the readable equations, the singular sets).
#include "derive/detail/simplify.hpp"

#include <fmt/format.h>

#include <functional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "derive/derive.hpp"
#include "derive/detail/calculus.hpp"
#include "derive/detail/expr_utils.hpp"

namespace maggi {

using namespace GiNaC;

namespace detail {

namespace {

// Tree size up to `limit` (every occurrence; stops early), noting sin and cos nodes.
struct Scan {
  int size = 0;
  bool sin = false, cos = false;
};
void scan(const ex& e, int limit, Scan& s) {
  ++s.size;
  if (node_kind(e) == Node::function) {
    s.sin = s.sin || is_ex_the_function(e, sin);
    s.cos = s.cos || is_ex_the_function(e, cos);
  }
  for (size_t i = 0; i < e.nops() && s.size <= limit; ++i) scan(e.op(i), limit, s);
}

// sin(u)^k -> sin(u)^(k mod 2) (1 - cos(u)^2)^(k div 2): the other normal form, which is the short
// one where cosines dominate (-2 l cos^2 phi rather than 2 l sin^2 phi - 2 l).
struct Sin2ToCos2 : map_function {
  ex operator()(const ex& e) override {
    if (node_kind(e) == Node::power) {
      const ex b = e.op(0).map(*this), x = e.op(1);
      if (is_ex_the_function(b, sin) && x.info(info_flags::posint)) {
        const int k = ex_to<numeric>(x).to_int();
        if (k >= 2) return pow(b, k % 2) * pow(1 - pow(cos(b.op(0)), 2), k / 2);
      }
      return pow(b, x.map(*this));
    }
    if (is_leaf(e)) return e;
    return e.map(*this);
  }
};

// 2 sin(u) cos(u) -> sin(2u) and cos(u)^2 - sin(u)^2 -> cos(2u) on a polynomial in sin u, cos u:
// written as a substitution of the products (GiNaC's algebraic subs matches sub-products).
ex double_angles(const ex& e) {
  exset fns;
  e.find(sin(wild()), fns);
  ex r = e;
  for (const auto& f : fns) {
    const ex u = f.op(0);
    r = r.subs(sin(u) * cos(u) == sin(2 * u) / 2, subs_options::algebraic).expand();
  }
  return r;
}

ex best_of(std::initializer_list<ex> xs) {
  ex best = *xs.begin();
  int ops = tree_ops(best);
  for (const auto& x : xs) {
    const int o = tree_ops(x);
    if (o < ops) best = x, ops = o;
  }
  return best;
}

}  // namespace

int tree_ops(const ex& e) {
  const Node kind = node_kind(e);
  if (kind == Node::symbol || kind == Node::numeric || kind == Node::constant) return 0;
  const size_t nops = e.nops();
  int n = 0;
  if (kind == Node::mul) {
    const ex last = e.op(nops - 1);
    if (node_kind(last) == Node::numeric) {
      const bool minus_one = ex_to<numeric>(last) == -1;
      n = static_cast<int>(nops) - (minus_one ? 2 : 1);
      for (size_t i = 0; i + 1 < nops; ++i) n += tree_ops(e.op(i));
      return n;
    }
  }
  if (kind == Node::add || kind == Node::mul)
    n = static_cast<int>(nops) - 1;
  else
    n = 1;
  for (size_t i = 0; i < nops; ++i) n += tree_ops(e.op(i));
  return n;
}

ex simplify_polynomial_trig(const ex& e, int max_nodes, bool factor_trig) {
  const Node kind = node_kind(e);
  if (kind != Node::mul && kind != Node::add && kind != Node::power) return e;
  Scan sc;
  scan(e, max_nodes, sc);
  if (sc.size > max_nodes) return e;
  const ex expanded = e.expand();
  if (!sc.sin || !sc.cos) return best_of({e, collect_common_factors(expanded)});
  // sin^2 + cos^2 = 1 both ways round, then common factors; double angles only where they shrink.
  const ex s = cos_squared_to_sine(expanded).expand();
  const ex c = Sin2ToCos2{}(expanded).expand();
  if (!factor_trig) return best_of({e, s, c});
  return best_of({e, s, c, collect_common_factors(s), collect_common_factors(c),
                  collect_common_factors(double_angles(s))});
}

}  // namespace detail

void detail::simplify_steps(MaggiSystem& S) {
  // Only the kernel steps: a step this cheap is substituted into its users before they are tried,
  // so sin^2 + cos^2 and common factors become visible across the naming (the sled's mass-matrix
  // entry reads two named products m cos(phi), m sin(phi)).
  constexpr int kCheap = 3, kMaxNodes = 120;
  exmap cheap;
  auto try_simplify = [&](const ex& e) {
    const detail::Node kind = detail::node_kind(e);
    if (kind != detail::Node::add && kind != detail::Node::mul && kind != detail::Node::power) return e;
    // Nothing to gain without a cheap step to see through, a sine beside a cosine, or a sum whose
    // terms may share factors.
    bool refs = false;
    int size = 0;
    bool has_sin = false, has_cos = false;
    const std::function<void(const ex&)> walk = [&](const ex& x) {
      if (++size > kMaxNodes) return;
      const detail::Node k = detail::node_kind(x);
      if (k == detail::Node::symbol) refs = refs || cheap.count(x);
      if (k == detail::Node::function) {
        has_sin = has_sin || is_ex_the_function(x, sin);
        has_cos = has_cos || is_ex_the_function(x, cos);
      }
      for (size_t i = 0; i < x.nops() && size <= kMaxNodes; ++i) walk(x.op(i));
    };
    walk(e);
    if (size > kMaxNodes || (!refs && !(has_sin && has_cos) && kind != detail::Node::add)) return e;
    const ex inl = refs ? e.subs(cheap, subs_options::no_pattern) : e;
    // Measured on the library models (ops after CSE): common factors of trig polynomials cost as
    // often as they save once CSE has shared the factors, so the kernels get the identities only.
    const ex r = detail::simplify_polynomial_trig(inl, kMaxNodes, false);
    // Accepted only when it lowers the operations counted over the tree, the inlined cheap steps
    // included (they may stay alive for other users; CSE then shares them again).
    return detail::tree_ops(r) < detail::tree_ops(e) ? r : e;
  };
  for (auto& st : S.steps) {
    st.rhs = try_simplify(st.rhs);
    if (detail::tree_ops(st.rhs) <= kCheap) cheap[st.lhs] = st.rhs;
  }
  for (int a = 0; a < S.k; ++a) {
    for (int b = 0; b < S.k; ++b) S.Mbar(a, b) = try_simplify(S.Mbar(a, b));
    S.f[a] = try_simplify(S.f[a]);
  }
  for (int j = 0; j < S.m; ++j) {
    S.lambda0[j] = try_simplify(S.lambda0[j]);
    for (int b = 0; b < S.k; ++b) S.lambda_w(j, b) = try_simplify(S.lambda_w(j, b));
  }
}

ex simplify_for_reading(const ex& e, bool keep_sum) {
  if (keep_sum && is_a<add>(e)) {
    // term by term after the identities: a factor common to an equation "... = 0" would hide its terms
    const ex r = detail::simplify_polynomial_trig(e, 400, false);
    return is_a<add>(r) || detail::tree_ops(r) < detail::tree_ops(e) ? r : e;
  }
  const ex nd = e.numer_denom();
  if (nd.op(1).is_equal(1)) return detail::simplify_polynomial_trig(e, 400, true);
  const ex n = detail::simplify_polynomial_trig(nd.op(0), 400, true),
           d = detail::simplify_polynomial_trig(nd.op(1), 400, true);
  const ex r = n / d;
  return detail::tree_ops(r) < detail::tree_ops(e) ? r : e;
}

ex simplest_pivot(const ex& e) {
  // Factored with sin u, cos u as symbols, in whichever trig normal form factors shorter.
  exmap to_sym, back;
  exset fns;
  e.find(sin(wild()), fns);
  e.find(cos(wild()), fns);
  for (const auto& f : fns) {
    symbol s;
    to_sym[f] = s;
    back[s] = f;
  }
  auto factored = [&](const ex& x) {
    try {
      return factor(x.subs(to_sym), factor_options::all).subs(back);
    } catch (const std::exception&) {
      return x;
    }
  };
  const ex nd = e.numer_denom();
  ex best = e;
  auto consider = [&](const ex& x) {
    if (detail::tree_ops(x) < detail::tree_ops(best)) best = x;
  };
  for (const ex& num : {nd.op(0), detail::cos_squared_to_sine(nd.op(0).expand()).expand(),
                        detail::Sin2ToCos2{}(nd.op(0).expand()).expand()}) {
    consider(num / nd.op(1));
    consider(factored(num) / factored(nd.op(1)));
  }
  return best;
}

}  // namespace maggi

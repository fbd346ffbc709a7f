// Small structural helpers on GiNaC expressions, shared by derive and optimize.
#pragma once
#include <ginac/ginac.h>

#include <typeinfo>

namespace maggi::detail {

// The node classes the derivation walks. GiNaC's is_a<T> is a dynamic_cast (a class-hierarchy
// walk with string compares across the shared library, about 200 instructions); on the
// derivative and dependency walks it was a third of the cost. The exact class is compared first
// (its type_info object is unique, so a pointer compare decides), is_a only for subclasses.
enum class Node { numeric, constant, symbol, add, mul, power, function, other };

inline Node node_kind(const GiNaC::ex& e) {
  using namespace GiNaC;
  const std::type_info& t = typeid(ex_to<basic>(e));
  if (&t == &typeid(symbol)) return Node::symbol;
  if (&t == &typeid(mul)) return Node::mul;
  if (&t == &typeid(add)) return Node::add;
  if (&t == &typeid(numeric)) return Node::numeric;
  if (&t == &typeid(power)) return Node::power;
  if (&t == &typeid(function)) return Node::function;
  if (is_a<symbol>(e)) return Node::symbol;  // realsymbol, possymbol
  if (is_a<numeric>(e)) return Node::numeric;
  if (is_a<constant>(e)) return Node::constant;
  if (is_a<add>(e)) return Node::add;
  if (is_a<mul>(e)) return Node::mul;
  if (is_a<power>(e)) return Node::power;
  if (is_a<function>(e)) return Node::function;
  return Node::other;
}

inline bool is_leaf(const GiNaC::ex& e) {
  const Node k = node_kind(e);
  return k == Node::symbol || k == Node::numeric || k == Node::constant;
}

// A product's numeric coefficient, split off so that 2*x*y and -x*y share x*y.
inline bool split_coeff(const GiNaC::ex& e, GiNaC::numeric& c, GiNaC::ex& rest) {
  using namespace GiNaC;
  if (node_kind(e) != Node::mul) return false;
  const ex& last = e.op(e.nops() - 1);
  if (node_kind(last) != Node::numeric) return false;
  c = ex_to<numeric>(last);
  rest = e / c;
  return true;
}

}  // namespace maggi::detail

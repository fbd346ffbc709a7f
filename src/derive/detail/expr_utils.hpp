// Small structural helpers on GiNaC expressions, shared by derive and optimize.
#pragma once
#include <ginac/ginac.h>

namespace maggi::detail {

inline bool is_leaf(const GiNaC::ex& e) {
  return GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::constant>(e);
}

// A product's numeric coefficient, split off so that 2*x*y and -x*y share x*y.
inline bool split_coeff(const GiNaC::ex& e, GiNaC::numeric& c, GiNaC::ex& rest) {
  using namespace GiNaC;
  if (!is_a<mul>(e)) return false;
  const ex& last = e.op(e.nops() - 1);
  if (!is_a<numeric>(last)) return false;
  c = ex_to<numeric>(last);
  rest = e / c;
  return true;
}

}  // namespace maggi::detail

#include "derive/detail/calculus.hpp"
#include "derive/detail/steps.hpp"

namespace maggi::detail {

using namespace GiNaC;

// E_i(T) = d/dt(dT/dq'_i) - dT/dq_i  (Eq. 11), with q, q', q'' independent symbols: the total time
// derivative is the directional derivative along (q -> q', q' -> q'', t -> 1). No expansion: the
// momenta keep T's factored form and the derivative keeps their sharing. The 2n partials of T
// (the same expressions as T.diff) share one dependency index, so each visits only the terms of
// T that contain its variable.
std::vector<ex> euler_lagrange(const ex& T, const Symbols& s, std::vector<ex>* momenta) {
  exmap tangent;
  for (int i = 0; i < s.n; ++i) {
    tangent[s.q[i]] = s.qd[i];
    tangent[s.qd[i]] = s.qdd[i];
  }
  tangent[s.t] = 1;
  DirectionalDerivative ddt(tangent);
  std::vector<ex> vars;
  for (int i = 0; i < s.n; ++i) vars.push_back(s.q[i]);
  for (int i = 0; i < s.n; ++i) vars.push_back(s.qd[i]);
  Dependencies deps(vars);
  auto partial = [&](const symbol& x, size_t bit) {
    return DirectionalDerivative(exmap{{x, 1}}, &deps, deps.bit(bit))(T);
  };
  std::vector<ex> E, p;
  for (int i = 0; i < s.n; ++i) p.push_back(partial(s.qd[i], s.n + i));
  for (int i = 0; i < s.n; ++i) E.push_back(ddt(p[i]) - partial(s.q[i], i));
  if (momenta) *momenta = p;
  return E;
}

}  // namespace maggi::detail

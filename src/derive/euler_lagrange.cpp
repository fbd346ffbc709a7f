#include "derive/detail/calculus.hpp"
#include "derive/detail/steps.hpp"

namespace maggi::detail {

using namespace GiNaC;

// E_i(T) = d/dt(dT/dq'_i) - dT/dq_i  (Eq. 11), with q, q', q'' independent symbols: the total time
// derivative is the directional derivative along (q -> q', q' -> q'', t -> 1). No expansion: the
// momenta keep T's factored form and the derivative keeps their sharing.
std::vector<ex> euler_lagrange(const ex& T, const Symbols& s, std::vector<ex>* momenta) {
  exmap tangent;
  for (int i = 0; i < s.n; ++i) {
    tangent[s.q[i]] = s.qd[i];
    tangent[s.qd[i]] = s.qdd[i];
  }
  tangent[s.t] = 1;
  DirectionalDerivative ddt(tangent);
  std::vector<ex> E, p;
  for (int i = 0; i < s.n; ++i) p.push_back(T.diff(s.qd[i]));
  for (int i = 0; i < s.n; ++i) E.push_back(ddt(p[i]) - T.diff(s.q[i]));
  if (momenta) *momenta = p;
  return E;
}

}  // namespace maggi::detail

#include "derive/detail/null_space.hpp"

#include "derive/detail/calculus.hpp"

namespace maggi::detail {

using namespace GiNaC;

// Why this form: Maggi's equations (35b) are the components of E - Q along a basis of the
// admissible velocities (the columns A_b of A, Eq. 33). Any basis serves, so the emitted code
// takes an orthonormal one, Z, from a Householder QR of a^T at each evaluation:
//   a^T = [Y Z] [R; 0],  q'' = Y p + Z z,  R^T p = gamma,  (Z^T M Z) z = -Z^T (h + M Y p),
// and the reactions (Eq. 50) from the range part: R lambda = Y^T (M q'' + h), since
// M q'' + h = E - Q = a^T lambda (Eq. 16). Z^T M Z is positive definite whenever M is and a has
// full rank, so nothing here divides by a function of the configuration that can vanish where the
// system is regular.
void null_space_equations(MaggiSystem& S, const std::vector<ex>& p) {
  const int n = S.n, m = S.m;
  S.k = n;
  S.w = S.qd;
  S.wd = S.qdd;
  S.speed_names.clear();
  for (int i = 0; i < n; ++i) S.speed_names.push_back(S.qd[i].get_name());
  S.hadamard = false;
  S.dependent.clear();
  S.singular.clear();  // the partition of a completion is not used
  S.a = S.rows;
  S.a_t = S.offsets;
  S.strategy =
      "numeric null space: Householder QR of a^T at each evaluation (orthonormal bases of the range and the null "
      "space of a), LDL^T of Z^T M Z; no symbolic solve of a";

  // M_ij = d p_i / d q'_j: the q'' coefficients of E_i = d/dt p_i - dT/dq_i (Eq. 11).
  // (partial and Substitution give the expressions of diff and subs, without their costs)
  S.M = matrix(n, n);
  Dependencies deps(std::vector<ex>(S.qd.begin(), S.qd.end()));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) S.M(i, j) = S.M(j, i) = partial(p[i], S.qd[j], &deps, j);
  exmap no_qdd;
  for (int i = 0; i < n; ++i) no_qdd[S.qdd[i]] = 0;
  Substitution at_rest(no_qdd);
  S.h.clear();
  for (int i = 0; i < n; ++i) S.h.push_back(at_rest(S.E[i]) - S.Q[i]);

  // d/dt of each row along (q -> q', t -> 1) is its q''-free part: a q'' = gamma.
  exmap tangent;
  for (int i = 0; i < n; ++i) tangent[S.q[i]] = S.qd[i];
  tangent[S.t] = 1;
  DirectionalDerivative ddt(tangent);
  S.gamma.clear();
  S.residual.clear();
  for (int j = 0; j < m; ++j) {
    ex row = S.offsets[j];
    for (int i = 0; i < n; ++i) row += S.rows(j, i) * S.qd[i];
    S.residual.push_back(row);
    S.gamma.push_back(-ddt(row));
  }
}

}  // namespace maggi::detail

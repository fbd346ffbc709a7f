#include "optimize/optimize.hpp"

namespace maggi {

using namespace GiNaC;

namespace {
void append_mass_and_force(const MaggiSystem& s, std::vector<ex>& out) {
  for (int a = 0; a < s.k; ++a)
    for (int b = 0; b <= a; ++b) out.push_back(s.Mbar(a, b));
  for (int a = 0; a < s.k; ++a) out.push_back(s.f[a]);
}

// M, h, a and gamma of the null-space formulation (see optimize.hpp for the layout).
void append_null_space(const MaggiSystem& s, std::vector<ex>& out) {
  for (int i = 0; i < s.n; ++i)
    for (int j = 0; j <= i; ++j) out.push_back(s.M(i, j));
  for (int i = 0; i < s.n; ++i) out.push_back(s.h[i]);
  for (int j = 0; j < s.m; ++j)
    for (int i = 0; i < s.n; ++i) out.push_back(s.rows(j, i));
  for (int j = 0; j < s.m; ++j) out.push_back(s.gamma[j]);
}
}  // namespace

KernelSet optimize(const MaggiSystem& s, const OutputSelection& outputs, JacobianChoice choice) {
  KernelSet ks;
  ks.outputs = outputs;
  std::vector<ex> qd;
  for (int i = 0; i < s.n; ++i) qd.push_back(ex(s.qd[i]).subs(s.qd_alias));

  std::vector<ex> rhs = qd;
  std::vector<ex> reac;
  if (s.formulation == Formulation::null_space) {
    append_null_space(s, rhs);
  } else {
    append_mass_and_force(s, rhs);
    for (int j = 0; j < s.m; ++j) reac.push_back(s.lambda0[j]);
    for (int j = 0; j < s.m; ++j)
      for (int b = 0; b < s.k; ++b) reac.push_back(s.lambda_w(j, b));
  }
  ks.rhs = build_kernel("rhs", rhs, s.steps, true);
  if (outputs.reactions) {
    // The reactions need the accelerations (Eq. 50): rhs' Mbar and f (or M, h, a, gamma), which
    // they continue instead of recomputing (without constraints there is nothing to solve for).
    if (s.m > 0) {
      const std::vector<ex> mass_and_force(ks.rhs.outputs.begin() + s.n, ks.rhs.outputs.end());
      ks.reactions = extend_kernel("reactions", ks.rhs, mass_and_force, reac, s.steps, true);
    } else {
      ks.reactions = build_kernel("reactions", {}, {});
    }
  }

  ks.kinematics = build_kernel("kinematics", qd, s.steps);
  // energy is T + V, residuals are velocity- and position-level: each output keeps both or neither
  if (outputs.energy) {
    ks.kinetic_energy = build_kernel("kinetic_energy", {s.T.subs(s.qd_alias)}, s.steps);
    ks.potential_energy = build_kernel("potential_energy", {s.V}, {});
  }
  if (outputs.residuals) {
    std::vector<ex> res;
    for (const auto& r : s.residual) res.push_back(r.subs(s.qd_alias));
    ks.constraint_residuals = build_kernel("constraint_residuals", res, s.steps);
    ks.position_residuals = build_kernel("position_residuals", s.position_residual, {});
  }
  std::vector<ex> rows;
  for (int j = 0; j < s.m; ++j)
    for (int i = 0; i < s.n; ++i) rows.push_back(s.rows(j, i));
  ks.constraint_matrix = build_kernel("constraint_matrix", rows, {});
  std::vector<ex> piv;
  for (const auto& p : s.singular) piv.push_back(p.expression);
  ks.pivots = build_kernel("pivots", piv, {});
  if (s.jacobian_symbolic && choice != JacobianChoice::forward_ad && choice != JacobianChoice::tape_ad) {
    const int ns = s.n + s.k;
    std::vector<ex> jac;
    append_mass_and_force(s, jac);
    for (int i = 0; i < s.n; ++i)
      for (int j = 0; j < ns; ++j) jac.push_back(s.dqd(i, j));
    for (int j = 0; j < ns; ++j) {
      for (int a = 0; a < s.k; ++a)
        for (int b = 0; b <= a; ++b) jac.push_back(s.dMbar[j](a, b));
      for (int a = 0; a < s.k; ++a) jac.push_back(s.df(a, j));
    }
    ks.jacobian = build_kernel("jacobian", jac, s.steps);
    ks.jacobian_symbolic =
        s.k > 0 &&
        (choice == JacobianChoice::symbolic ||
         (choice == JacobianChoice::automatic && ks.jacobian.ops <= kSymbolicJacobianMaxRatio * ks.rhs.ops));
  }
  ks.jacobian_tape =
      !ks.jacobian_symbolic && (choice == JacobianChoice::tape_ad ||
                                (choice == JacobianChoice::automatic && ks.rhs.ops > kTapeJacobianMinOps));
  return ks;
}

}  // namespace maggi

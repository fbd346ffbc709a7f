// The emitted kernels evaluated on automatic-differentiation scalars the headers know nothing
// about: Eigen's AutoDiffScalar (unsupported/Eigen/AutoDiff) and a one-direction dual number of the
// test's own (autodiff_models.cpp). That they compile at all under -Wall -Wextra -Wpedantic -Werror
// is half of the check (math by argument-dependent lookup, no double-only constructs); the values
// are compared in test_autodiff.cpp.
#pragma once
#include <string>
#include <vector>

namespace maggi::test {

struct AutodiffModel {
  std::string name;
  int n_state, n_inputs;
  std::vector<double> parameter_defaults;
  // d(xdot)/dx (n_state x n_state) and d(xdot)/du (n_state x n_inputs), row-major, by Eigen's
  // AutoDiffScalar on rhs (one evaluation, n_state + n_inputs directions)
  void (*eigen_jacobians)(double t, const double* x, const double* p, const double* u, double* J, double* B);
  // column j of d(xdot)/dx by the test's own dual number (one direction per call)
  void (*dual_column)(double t, const double* x, const double* p, const double* u, int j, double* col);
  // the kinetic energy's gradient in x by AutoDiffScalar (kinetic_energy compiles on it too)
  void (*eigen_energy_gradient)(double t, const double* x, const double* p, const double* u, double* g);
};

// Library models in the maggi, hadamard and null-space formulations; the names are those of
// emitted_models() / null_space_models(), so a test pairs them with the header's own kernels.
const std::vector<AutodiffModel>& autodiff_models();

}  // namespace maggi::test

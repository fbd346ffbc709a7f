// Type-erased access to the headers maggi-gen emitted at build time (tests/CMakeLists.txt), so the
// tests can loop over models. emitted_models.cpp and autodiff_models.cpp (the kernels on
// automatic-differentiation scalars) are the translation units that include them, both compiled
// with -Wall -Wextra -Wpedantic -Werror.
#pragma once
#include <string>
#include <vector>

namespace maggi::test {

struct EmittedModel {
  std::string name, model_file;
  int n, m, k;
  std::vector<std::string> state_names;
  std::vector<std::string> parameter_names, input_names;
  std::vector<double> parameter_defaults;
  int n_inputs;
  void (*rhs)(double t, const double* x, const double* p, const double* u, double* xdot);
  void (*reactions)(double t, const double* x, const double* p, const double* u, double* lambda);
  void (*rhs_long)(long double t, const long double* x, const long double* p, const long double* u, long double* xdot);
  void (*rhs_float)(float t, const float* x, const float* p, const float* u, float* xdot);
  void (*reactions_long)(long double t, const long double* x, const long double* p, const long double* u,
                         long double* lambda);
  double (*kinetic_energy)(double t, const double* x, const double* p, const double* u);
  void (*constraint_residuals)(double t, const double* x, const double* p, const double* u, double* r);
  void (*jacobian)(double t, const double* x, const double* p, const double* u, double* J);
  std::string jacobian_kind;
  std::string formulation_kind;  // maggi, hadamard, null_space
  int n_holonomic, n_pivots;
  double (*potential_energy)(double t, const double* x, const double* p, const double* u);
  void (*position_residuals)(double t, const double* x, const double* p, const double* u, double* f);
  void (*constraint_matrix)(double t, const double* x, const double* p, const double* u, double* a);
  void (*pivots)(double t, const double* x, const double* p, const double* u, double* d);
  void (*input_jacobian)(double t, const double* x, const double* p, const double* u, double* B);  // n_state x n_inputs
  std::string input_jacobian_kind;
};

const std::vector<EmittedModel>& emitted_models();
// The models emitted with --formulation null_space (namespace STEM_ns), state [q, q'].
const std::vector<EmittedModel>& null_space_models();
// The models emitted with --jacobian tape (namespace STEM_tape, STEM_ns_tape for the null-space
// formulation), each with the name of the header it is compared with (the same model emitted
// without the option) and its jacobian in long double.
struct TapeModel {
  EmittedModel model;
  std::string base;
  void (*jacobian_long)(long double t, const long double* x, const long double* p, const long double* u,
                        long double* J);
  // detail_::rhs_on_tape<double>: rhs evaluated on its tape by the generic interpreter
  void (*rhs_on_tape)(double t, const double* x, const double* p, const double* u, double* xdot);
};
const std::vector<TapeModel>& tape_models();
const EmittedModel& emitted_model(const std::string& name);

}  // namespace maggi::test

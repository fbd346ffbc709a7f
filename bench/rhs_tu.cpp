// One translation unit around an emitted maggi-gen header, compiled on its own so that the timing
// loop (rhs_timing.cpp, another TU, no LTO) cannot inline or hoist the call.  The header is put in
// front with `-include HEADER` and MODEL_NS names its namespace (= the model name):
//   g++ -O2 -std=c++20 -I/usr/include/eigen3 -include build/bench/ntrailer_N8.hpp \
//       -DMODEL_NS=ntrailer_N8 -c bench/rhs_tu.cpp
// The g++ time of this TU is the "compile" part of maggi-gen's model -> compiled RHS time.
#ifndef MODEL_NS
#error "compile with -DMODEL_NS=<model name> -include <emitted header>"
#endif

namespace {
MODEL_NS::Parameters P{};
MODEL_NS::Inputs U{};
}  // namespace

extern "C" int model_n_state() { return MODEL_NS::n_state; }
extern "C" int model_n_parameters() { return MODEL_NS::n_parameters; }
extern "C" int model_n_inputs() { return MODEL_NS::n_inputs; }
extern "C" const char* model_parameter_name(int i) { return MODEL_NS::parameter_names[i]; }
extern "C" const char* model_input_name(int i) { return MODEL_NS::input_names[i]; }

// p: n_parameters values in parameter_names order, u: n_inputs values in input_names order
extern "C" void model_set(const double* p, const double* u) {
  P = MODEL_NS::parameters_from_array(p);
  U = MODEL_NS::inputs_from_array(u);
}

extern "C" void model_rhs(double t, const double* x, double* xdot) { MODEL_NS::rhs(t, x, P, U, xdot); }

// the same call through an empty body: loop + call overhead of the harness
extern "C" void noop_rhs(double, const double*, double* xdot) { xdot[0] = 0.0; }

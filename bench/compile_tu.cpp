// Every kernel of an emitted header instantiated in double, as the runtime's shim does
// (src/run/compiled_model.cpp; the shim also instantiates long double): the TU whose g++ -O2 time and
// peak memory bench/jacobian/run.sh and bench/compile_time.sh measure.
//   g++ -O2 -std=c++20 -include HEADER -DMODEL_NS=NAME -c bench/compile_tu.cpp
// Kernels a scene-specialized header lacks are skipped (found by argument-dependent lookup).
#ifndef MODEL_NS
#error "compile with -DMODEL_NS=<namespace> -include <emitted header>"
#endif

namespace {
namespace model = ::MODEL_NS;
using S = double;
using P = model::BasicParameters<S>;
using U = model::BasicInputs<S>;
}  // namespace

extern "C" void all_kernels(S t, const S* x, const S* pa, const S* ua, S* out) {
  const P p = model::parameters_from_array(pa);
  const U u = model::inputs_from_array(ua);
  model::rhs<S>(t, x, p, u, out);
  model::kinematics<S>(t, x, p, u, out);
  model::jacobian<S>(t, x, p, u, out);
  model::input_jacobian<S>(t, x, p, u, out);
  model::constraint_matrix<S>(t, x, p, u, out);
  model::pivots<S>(t, x, p, u, out);
  if constexpr (requires { reactions(t, x, p, u, out); }) reactions(t, x, p, u, out);
  if constexpr (requires { kinetic_energy(t, x, p, u); })
    out[0] = kinetic_energy(t, x, p, u) + potential_energy(t, x, p, u);
  if constexpr (requires { constraint_residuals(t, x, p, u, out); }) {
    constraint_residuals(t, x, p, u, out);
    position_residuals(t, x, p, u, out);
  }
}

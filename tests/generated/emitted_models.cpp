#include "emitted_models.hpp"

#include <stdexcept>

#include "cartesian_pendulum.hpp"
#include "chaplygin_ball.hpp"
#include "diff_drive.hpp"
#include "diff_drive_flat.hpp"
#include "double_pendulum.hpp"
#include "elementary_functions.hpp"
#include "fourbar_cartesian.hpp"
#include "fourbar_cartesian_dependent.hpp"
#include "ntrailer_N1.hpp"
#include "ntrailer_N16.hpp"
#include "ntrailer_N4.hpp"
#include "rolling_disk.hpp"
#include "sled.hpp"
#include "sled_bodies.hpp"
#include "sled_dependent.hpp"
#include "turntable_ball.hpp"
#include "vehicle.hpp"
#include "vehicle_dependent.hpp"
// null-space variants
#include "cartesian_pendulum_ns.hpp"
#include "diff_drive_ns.hpp"
#include "double_pendulum_ns.hpp"
#include "ntrailer_N4_ns.hpp"
#include "rolling_disk_ns.hpp"
#include "sled_dependent_ns.hpp"
#include "sled_ns.hpp"
#include "turntable_ball_ns.hpp"
// the jacobian on rhs's tape (--jacobian tape)
#include "chaplygin_ball_tape.hpp"
#include "double_pendulum_ns_tape.hpp"
#include "double_pendulum_tape.hpp"
#include "elementary_functions_tape.hpp"
#include "fourbar_cartesian_tape.hpp"
#include "rolling_disk_ns_tape.hpp"
#include "rolling_disk_tape.hpp"
#include "sled_dependent_tape.hpp"
#include "sled_ns_tape.hpp"
#include "sled_tape.hpp"
#include "turntable_ball_tape.hpp"
#include "vehicle_dependent_tape.hpp"
#include "vehicle_tape.hpp"

namespace maggi::test {

#define MAGGI_TEST_MODEL(NS, FILE)                                                                               \
  EmittedModel {                                                                                                 \
    #NS, FILE, NS::n_coordinates, NS::n_constraints, NS::n_speeds,                                               \
        std::vector<std::string>(NS::state_names.begin(), NS::state_names.end()),                                \
        std::vector<std::string>(NS::parameter_names.begin(), NS::parameter_names.end()),                        \
        std::vector<std::string>(NS::input_names.begin(), NS::input_names.end()),                                \
        std::vector<double>(NS::parameter_defaults.begin(), NS::parameter_defaults.end()),                       \
        NS::n_inputs,                                                                                            \
        [](double t, const double* x, const double* p, const double* u, double* xd) {                            \
          NS::rhs(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), xd);                             \
        },                                                                                                       \
        [](double t, const double* x, const double* p, const double* u, double* l) {                             \
          NS::reactions(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), l);                        \
        },                                                                                                       \
        [](long double t, const long double* x, const long double* p, const long double* u, long double* xd) {   \
          NS::rhs<long double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), xd);                \
        },                                                                                                       \
        [](float t, const float* x, const float* p, const float* u, float* xd) {                                 \
          NS::rhs<float>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), xd);                      \
        },                                                                                                       \
        [](long double t, const long double* x, const long double* p, const long double* u, long double* l) {    \
          NS::reactions<long double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), l);           \
        },                                                                                                       \
        [](double t, const double* x, const double* p, const double* u) {                                        \
          return NS::kinetic_energy<double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u));       \
        },                                                                                                       \
        [](double t, const double* x, const double* p, const double* u, double* r) {                             \
          NS::constraint_residuals<double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), r);     \
        },                                                                                                       \
        [](double t, const double* x, const double* p, const double* u, double* J) {                             \
          NS::jacobian<double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), J);                 \
        },                                                                                                       \
        NS::jacobian_kind, NS::formulation_kind, NS::n_holonomic, NS::n_pivots,                                  \
        [](double t, const double* x, const double* p, const double* u) {                                        \
          return NS::potential_energy<double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u));     \
        },                                                                                                       \
        [](double t, const double* x, const double* p, const double* u, double* f) {                             \
          NS::position_residuals<double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), f);       \
        },                                                                                                       \
        [](double t, const double* x, const double* p, const double* u, double* a) {                             \
          NS::constraint_matrix<double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), a);        \
        },                                                                                                       \
        [](double t, const double* x, const double* p, const double* u, double* d) {                             \
          NS::pivots<double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), d);                   \
        },                                                                                                       \
        [](double t, const double* x, const double* p, const double* u, double* B) {                             \
          NS::input_jacobian<double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), B);           \
        },                                                                                                       \
        NS::input_jacobian_kind                                                                                  \
  }

const std::vector<EmittedModel>& emitted_models() {
  static const std::vector<EmittedModel> models = {
      MAGGI_TEST_MODEL(sled, "sled.yaml"),
      MAGGI_TEST_MODEL(sled_dependent, "sled_dependent.yaml"),
      MAGGI_TEST_MODEL(ntrailer_N1, "ntrailer/ntrailer_N1.yaml"),
      MAGGI_TEST_MODEL(ntrailer_N4, "ntrailer/ntrailer_N4.yaml"),
      MAGGI_TEST_MODEL(ntrailer_N16, "ntrailer/ntrailer_N16.yaml"),
      MAGGI_TEST_MODEL(sled_bodies, "sled_bodies.yaml"),
      MAGGI_TEST_MODEL(cartesian_pendulum, "cartesian_pendulum.yaml"),
      MAGGI_TEST_MODEL(double_pendulum, "double_pendulum.yaml"),
      MAGGI_TEST_MODEL(turntable_ball, "turntable_ball.yaml"),
      MAGGI_TEST_MODEL(rolling_disk, "rolling_disk.yaml"),
      MAGGI_TEST_MODEL(diff_drive, "diff_drive.yaml"),
      MAGGI_TEST_MODEL(vehicle, "vehicle.yaml"),
      MAGGI_TEST_MODEL(vehicle_dependent, "vehicle_dependent.yaml"),
      MAGGI_TEST_MODEL(fourbar_cartesian, "fourbar_cartesian.yaml"),
      MAGGI_TEST_MODEL(fourbar_cartesian_dependent, "fourbar_cartesian_dependent.yaml"),
      MAGGI_TEST_MODEL(chaplygin_ball, "chaplygin_ball.yaml"),
      MAGGI_TEST_MODEL(elementary_functions, "../tests/generated/models/elementary_functions.yaml"),
  };
  return models;
}

const std::vector<EmittedModel>& null_space_models() {
  static const std::vector<EmittedModel> models = {
      MAGGI_TEST_MODEL(sled_ns, "sled.yaml"),
      MAGGI_TEST_MODEL(sled_dependent_ns, "sled_dependent.yaml"),
      MAGGI_TEST_MODEL(ntrailer_N4_ns, "ntrailer/ntrailer_N4.yaml"),
      MAGGI_TEST_MODEL(cartesian_pendulum_ns, "cartesian_pendulum.yaml"),
      MAGGI_TEST_MODEL(double_pendulum_ns, "double_pendulum.yaml"),
      MAGGI_TEST_MODEL(turntable_ball_ns, "turntable_ball.yaml"),
      MAGGI_TEST_MODEL(rolling_disk_ns, "rolling_disk.yaml"),
      MAGGI_TEST_MODEL(diff_drive_ns, "diff_drive.yaml"),
  };
  return models;
}

#define MAGGI_TAPE_MODEL(NS, FILE, BASE)                                                              \
  TapeModel {                                                                                         \
    MAGGI_TEST_MODEL(NS, FILE), BASE,                                                                 \
        [](long double t, const long double* x, const long double* p, const long double* u,           \
           long double* J) {                                                                          \
          NS::jacobian<long double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), J); \
        },                                                                                            \
        [](double t, const double* x, const double* p, const double* u, double* xd) {                 \
          NS::detail_::rhs_on_tape<double>(t, x, NS::parameters_from_array(p), NS::inputs_from_array(u), xd);                                           \
        }                                                                                             \
  }

const std::vector<TapeModel>& tape_models() {
  static const std::vector<TapeModel> models = {
      MAGGI_TAPE_MODEL(sled_tape, "sled.yaml", "sled"),
      MAGGI_TAPE_MODEL(sled_dependent_tape, "sled_dependent.yaml", "sled_dependent"),
      MAGGI_TAPE_MODEL(vehicle_tape, "vehicle.yaml", "vehicle"),
      MAGGI_TAPE_MODEL(vehicle_dependent_tape, "vehicle_dependent.yaml", "vehicle_dependent"),
      MAGGI_TAPE_MODEL(fourbar_cartesian_tape, "fourbar_cartesian.yaml", "fourbar_cartesian"),
      MAGGI_TAPE_MODEL(chaplygin_ball_tape, "chaplygin_ball.yaml", "chaplygin_ball"),
      MAGGI_TAPE_MODEL(rolling_disk_tape, "rolling_disk.yaml", "rolling_disk"),
      MAGGI_TAPE_MODEL(double_pendulum_tape, "double_pendulum.yaml", "double_pendulum"),
      MAGGI_TAPE_MODEL(turntable_ball_tape, "turntable_ball.yaml", "turntable_ball"),
      MAGGI_TAPE_MODEL(sled_ns_tape, "sled.yaml", "sled_ns"),
      MAGGI_TAPE_MODEL(rolling_disk_ns_tape, "rolling_disk.yaml", "rolling_disk_ns"),
      MAGGI_TAPE_MODEL(double_pendulum_ns_tape, "double_pendulum.yaml", "double_pendulum_ns"),
      MAGGI_TAPE_MODEL(elementary_functions_tape, "../tests/generated/models/elementary_functions.yaml",
                       "elementary_functions"),
  };
  return models;
}

// The scene-specialized header's functions, instantiated under the strict flags (it has no
// reactions, so it is not an EmittedModel; tests/run/test_specialization.cpp checks its values).
void instantiate_specialized_header() {
  double x[diff_drive_flat::n_state] = {}, xd[diff_drive_flat::n_state], qd[diff_drive_flat::n_coordinates],
         J[diff_drive_flat::n_state * diff_drive_flat::n_state];
  const diff_drive_flat::Parameters p{};
  const diff_drive_flat::Inputs u{};
  diff_drive_flat::rhs(0.0, x, p, u, xd);
  diff_drive_flat::kinematics(0.0, x, p, u, qd);
  diff_drive_flat::jacobian(0.0, x, p, u, J);
  double B[diff_drive_flat::n_state * (diff_drive_flat::n_inputs > 0 ? diff_drive_flat::n_inputs : 1)];
  diff_drive_flat::input_jacobian(0.0, x, p, u, B);
}

const EmittedModel& emitted_model(const std::string& name) {
  for (const auto& m : emitted_models())
    if (m.name == name) return m;
  for (const auto& m : null_space_models())
    if (m.name == name) return m;
  throw std::invalid_argument("no emitted model " + name);
}

}  // namespace maggi::test

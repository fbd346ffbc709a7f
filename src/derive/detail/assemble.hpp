// The physics of a model file: from bodies, forces, torques, V(q,t) and configuration-level or
// rolling constraints to what Maggi's method starts from: the kinetic energy T (Eq. 11), the
// impressed generalized forces Q_i (Eq. 12) and the constraint rows in velocity form (Eq. 4).
// Nothing is enforced: velocities of points are total time derivatives with q' independent
// symbols (the paper's remark 3).
#pragma once
#include <ginac/ginac.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostics.hpp"
#include "parse/model_spec.hpp"

namespace maggi::detail {

using Vec3 = std::array<GiNaC::ex, 3>;
using Mat3 = std::array<Vec3, 3>;

// One row sum_i a^k_i q_i' + a^k_{n+1} = 0 (Eq. 4).
struct VelocityConstraint {
  std::string name;  // may be empty
  GiNaC::ex expr;    // in q, q', t
  SourceLoc loc;
  enum class Origin { velocity, holonomic, rolling } origin = Origin::velocity;
  GiNaC::ex position;  // holonomic: f(q,t) itself (position-level residual, drift control); else 0
};

struct Assembly {
  GiNaC::ex T;                                 // explicit kinetic_energy + the bodies'
  SourceLoc T_loc;                             // where to point at when T cannot be differentiated
  std::vector<GiNaC::ex> Q;                    // (n) generalized_forces + forces + torques - dV/dq
  GiNaC::ex V;                                 // V(q,t), for the energy T + V (0 when none)
  std::vector<VelocityConstraint> constraints; // (m) velocity rows, holonomic, rolling in model order
};

// Kinematics of one body, in space axes unless said: all in q, q', t.
struct BodyKinematics {
  Vec3 r;        // mass centre
  Vec3 v;        // d r/dt (total derivative, q' independent)
  Mat3 R;        // body axes -> space axes (identity for a particle)
  Vec3 omega;    // angular velocity, space axes
  Vec3 omega_b;  // angular velocity, body axes
};

BodyKinematics body_kinematics(const ModelSpec& spec, const Body& b);

// Velocity of the material point of body `b` that is at the point r_P: v_G + omega x (r_P - r_G).
Vec3 material_point_velocity(const BodyKinematics& k, const Vec3& r_P);

// d/dt along (q -> q', t -> 1) of an expression in q and t.
GiNaC::ex total_derivative(const ModelSpec& spec, const GiNaC::ex& e);

std::optional<Assembly> assemble(const ModelSpec& spec, Diagnostics& d);

}  // namespace maggi::detail

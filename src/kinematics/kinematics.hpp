// Stage between parse and derive: frames, points, joints, wheels and closures (README "Frames,
// points, joints, wheels") turned into what `assemble` (src/derive) consumes: each body's mass
// centre and orientation with its angular velocity, forces' points and space-axis components,
// the rolling rows and the holonomic rows. Positions are built structurally: a frame's rotation is
// the product of its parent's and its own, never expanded, so rhs does not grow.
#pragma once
#include "diag/diagnostics.hpp"
#include "parse/model_spec.hpp"

namespace maggi::kinematics {

// Resolves the names of s.frames, s.points, s.joints, s.wheels, s.closures and those bodies,
// forces (of the effects too), torques and rolling constraints refer to; fills Body::position and
// Body::motion, PointForce::point and space-axis force components, BodyTorque components,
// RollingConstraint::contact, and appends the wheels' and closures' rows to s.rolling and
// s.holonomic_constraints. Reports every error at the key that causes it; false if any.
bool resolve(ModelSpec& s, Diagnostics& d);

}  // namespace maggi::kinematics

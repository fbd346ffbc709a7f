// Joints: a revolute joint turns its child about an axis of the parent by its coordinate, a
// prismatic one moves the child's origin along it (the axes stay the parent's). Either is the
// child frame's relative motion; frames.cpp composes it with the parent's.
#include "kinematics/detail/kinematics.hpp"

namespace maggi::kinematics::detail {

using namespace GiNaC;

JointMotion joint_motion(const Context& ctx, const JointSpec& j) {
  JointMotion m;
  const ex q = j.coordinate.value;
  if (j.kind == JointSpec::Kind::revolute) {
    const ex c = cos(q), s = sin(q);
    switch (j.axis) {
      case 0:
        m.R_rel = {Vec3{1, 0, 0}, Vec3{0, c, -s}, Vec3{0, s, c}};
        break;
      case 1:
        m.R_rel = {Vec3{c, 0, s}, Vec3{0, 1, 0}, Vec3{-s, 0, c}};
        break;
      default:
        m.R_rel = {Vec3{c, -s, 0}, Vec3{s, c, 0}, Vec3{0, 0, 1}};
        break;
    }
    // the axis is the same vector in parent and child components (R_e e = e)
    m.omega_rel = scale(unit(j.axis), ctx.total_derivative(q));
  } else {
    m.slide = scale(unit(j.axis), q);
  }
  return m;
}

}  // namespace maggi::kinematics::detail

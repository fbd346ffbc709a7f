#include "derive/detail/assemble.hpp"

#include <fmt/format.h>

#include "derive/derive.hpp"
#include "derive/detail/calculus.hpp"
#include "parse/quaternion.hpp"

namespace maggi::detail {

using namespace GiNaC;

namespace {

ex dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 scale(const Vec3& a, const ex& s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 mul(const Mat3& M, const Vec3& v) { return {dot(M[0], v), dot(M[1], v), dot(M[2], v)}; }
Vec3 mul_transposed(const Mat3& M, const Vec3& v) {
  return {M[0][0] * v[0] + M[1][0] * v[1] + M[2][0] * v[2], M[0][1] * v[0] + M[1][1] * v[1] + M[2][1] * v[2],
          M[0][2] * v[0] + M[1][2] * v[1] + M[2][2] * v[2]};
}
Mat3 mul(const Mat3& A, const Mat3& B) {
  Mat3 C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
  return C;
}
Mat3 identity() { return {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}; }
Vec3 unit(int axis) {
  Vec3 e{0, 0, 0};
  e[axis] = 1;
  return e;
}
Vec3 partial(const Vec3& v, const symbol& qd) {
  return {detail::partial(v[0], qd), detail::partial(v[1], qd), detail::partial(v[2], qd)};
}

// The elementary rotation about axis x, y or z by angle a (body components -> rotated components).
Mat3 elementary(int axis, const ex& a) {
  ex c = cos(a), s = sin(a);
  switch (axis) {
    case 0: return {Vec3{1, 0, 0}, Vec3{0, c, -s}, Vec3{0, s, c}};
    case 1: return {Vec3{c, 0, s}, Vec3{0, 1, 0}, Vec3{-s, 0, c}};
    default: return {Vec3{c, -s, 0}, Vec3{s, c, 0}, Vec3{0, 0, 1}};
  }
}

}  // namespace

ex total_derivative(const ModelSpec& spec, const ex& e) {
  exmap tangent;
  for (const auto& c : spec.coordinates) tangent[c.q] = c.qd;
  tangent[spec.t] = 1;
  return directional_derivative(e, tangent);
}

BodyKinematics body_kinematics(const ModelSpec& spec, const Body& b) {
  BodyKinematics k;
  k.r = b.position.value;
  for (int i = 0; i < 3; ++i) k.v[i] = total_derivative(spec, k.r[i]);
  k.R = identity();
  k.omega = k.omega_b = {0, 0, 0};
  if (b.kind == BodyKind::planar) {
    k.R = elementary(2, b.heading.value);
    ex rate = total_derivative(spec, b.heading.value);
    k.omega = k.omega_b = {0, 0, rate};
  } else if (b.kind == BodyKind::rigid && b.motion) {
    // the axes of a frame (src/kinematics built R and omega together, as below)
    k.R = b.motion->R;
    k.omega = b.motion->omega;
    k.omega_b = b.motion->omega_b;
  } else if (b.kind == BodyKind::rigid && b.quaternion) {
    // Euler parameters (parse/quaternion.hpp): R = E G^T, omega = 2 E e', omega_b = 2 G e', all
    // polynomial in e and e'. They hold as stated on |e| = 1 only; off it they are extensions that
    // agree there, which is all Maggi's equations need: the norm row is enforced after the
    // differentiations (remark 3), and what differs off |e| = 1 is along its gradient, removed by
    // the projection on the admissible directions (Eq. 33).
    quaternion::Row4 e, ed;
    for (int j = 0; j < 4; ++j) {
      const Coordinate& c = spec.coordinates[b.quaternion->coordinate[j]];
      e[j] = c.q, ed[j] = c.qd;
    }
    const auto R = quaternion::R(e);
    for (int i = 0; i < 3; ++i) k.R[i] = R[i];
    k.omega = quaternion::rate(quaternion::E(e), ed);
    k.omega_b = quaternion::rate(quaternion::G(e), ed);
  } else if (b.kind == BodyKind::rigid) {
    // Composition of elementary rotations, the angular velocity built up with them:
    //   about a body axis e:  R <- R R_e,  omega <- omega + R e a',   omega_b <- R_e^T omega_b + e a'
    //   about a space axis e: R <- R_e R,  omega <- R_e omega + e a', omega_b <- omega_b + R^T e a'
    // (from R' R^T and R^T R'; R_e e = e), so no R^T R = 1 has to be recognized afterwards.
    for (const auto& rot : b.orientation) {
      Mat3 Re = elementary(rot.axis, rot.angle.value);
      ex rate = total_derivative(spec, rot.angle.value);
      Vec3 e = unit(rot.axis);
      if (rot.body_axis) {
        k.omega = add(k.omega, scale(mul(k.R, e), rate));
        k.omega_b = add(mul_transposed(Re, k.omega_b), scale(e, rate));
        k.R = mul(k.R, Re);
      } else {
        k.omega = add(mul(Re, k.omega), scale(e, rate));
        k.omega_b = add(k.omega_b, scale(mul_transposed(k.R, e), rate));
        k.R = mul(Re, k.R);
      }
    }
  }
  return k;
}

Vec3 material_point_velocity(const BodyKinematics& k, const Vec3& r_P) {
  return add(k.v, cross(k.omega, sub(r_P, k.r)));
}

std::optional<Assembly> assemble(const ModelSpec& spec, Diagnostics& d) {
  const int n = spec.n();
  Assembly out;
  out.T = spec.kinetic_energy.value;
  out.T_loc = spec.kinetic_energy.loc;
  if (out.T_loc.line == 0 && !spec.bodies.empty()) out.T_loc = spec.bodies.front().loc;
  std::vector<BodyKinematics> kin;
  for (const auto& b : spec.bodies) kin.push_back(body_kinematics(spec, b));

  // T = sum over bodies of m/2 v_G.v_G + the rotational part about G (Koenig).
  for (size_t j = 0; j < spec.bodies.size(); ++j) {
    const Body& b = spec.bodies[j];
    const BodyKinematics& k = kin[j];
    ex Tb = b.mass.value / 2 * dot(k.v, k.v);
    if (b.kind == BodyKind::planar) {
      Tb += b.planar_inertia.value / 2 * pow(k.omega[2], 2);
    } else if (b.kind == BodyKind::rigid) {
      Vec3 Jw;
      for (int r = 0; r < 3; ++r) Jw[r] = b.inertia[r][0] * k.omega_b[0] + b.inertia[r][1] * k.omega_b[1] + b.inertia[r][2] * k.omega_b[2];
      Tb += dot(k.omega_b, Jw) / 2;
    }
    out.T += Tb;
  }
  if (out.T.is_zero()) {
    d.error(out.T_loc.line ? out.T_loc : SourceLoc{spec.file, 1, 1}, "the kinetic energy is zero",
            "give the bodies nonzero masses or inertias, or a nonzero kinetic_energy");
    return std::nullopt;
  }

  // Eq. (12): Q_i = sum F . d v_P/d q'_i + sum M . d omega/d q'_i - dV/dq_i - dD/dq'_i, plus those given by
  // coordinate (the scene's enabled effects are already among all of these).
  for (int i = 0; i < n; ++i) out.Q.push_back(spec.generalized_forces[i].value);
  for (const auto& f : spec.forces) {
    Vec3 vP;
    Vec3 F = f.force.value;
    if (f.body < 0) {
      for (int c = 0; c < 3; ++c) vP[c] = total_derivative(spec, f.point.value[c]);
    } else {
      const BodyKinematics& k = kin[f.body];
      vP = f.has_point ? material_point_velocity(k, f.point.value) : add(k.v, cross(k.omega, mul(k.R, f.offset.value)));
      if (f.body_frame) F = mul(k.R, F);
    }
    for (int i = 0; i < n; ++i) out.Q[i] += dot(F, partial(vP, spec.coordinates[i].qd));
  }
  for (const auto& m : spec.torques) {
    const BodyKinematics& k = kin[m.body];
    // M . omega in the axes M is given in.
    const Vec3& w = m.body_frame ? k.omega_b : k.omega;
    for (int i = 0; i < n; ++i) out.Q[i] += dot(m.torque.value, partial(w, spec.coordinates[i].qd));
  }
  out.V = spec.potential_energy.value;
  for (int i = 0; i < n; ++i) out.Q[i] -= partial(out.V, spec.coordinates[i].q);
  // Rayleigh's dissipation function: Q_i -= dD/dq'_i.
  for (int i = 0; i < n; ++i) out.Q[i] -= partial(spec.dissipation.value, spec.coordinates[i].qd);

  // Eq. (4): the rows, in model order: velocity constraints, holonomic ones differentiated, rolling.
  for (const auto& c : spec.constraints)
    out.constraints.push_back({c.name, c.expr.value, c.expr.loc, VelocityConstraint::Origin::velocity, 0});
  lst qs;
  for (const auto& c : spec.coordinates) qs.append(c.q);
  for (const auto& h : spec.holonomic_constraints) {
    bool depends = false;
    for (const auto& c : spec.coordinates) depends = depends || h.expr.value.has(c.q);
    if (!depends) {
      d.error(h.expr.loc, "holonomic constraint does not depend on the coordinates",
              "f(q,t) = 0 restricts the configuration only when f contains a coordinate");
      return std::nullopt;
    }
    out.constraints.push_back({h.name, total_derivative(spec, h.expr.value), h.expr.loc,
                               VelocityConstraint::Origin::holonomic, h.expr.value});
  }
  for (const auto& r : spec.rolling) {
    // v_P of the rolling body's material point at P, minus that of the body it rolls on.
    Vec3 vP = material_point_velocity(kin[r.body], r.contact.value);
    if (r.on >= 0) vP = sub(vP, material_point_velocity(kin[r.on], r.contact.value));
    for (size_t j = 0; j < r.directions.size(); ++j) {
      ex row = dot(vP, r.directions[j].value);
      bool any = false;
      for (const auto& c : spec.coordinates) any = any || !normal(partial(row, c.qd)).is_zero();
      if (!any) {
        d.error(r.directions[j].loc,
                fmt::format("rolling constraint: the contact velocity has no component along direction {}", j + 1),
                "a direction must have a component along which the contact point can move; remove it or fix it");
        return std::nullopt;
      }
      out.constraints.push_back({j < r.names.size() ? r.names[j] : std::string(), row, r.directions[j].loc,
                                 VelocityConstraint::Origin::rolling, 0});
    }
  }
  return out;
}

}  // namespace maggi::detail

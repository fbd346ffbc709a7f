// Wheels on the flat ground z = 0: the contact point, the no-slip rows and the contact-height row.
//
// Contact point. A thin disk of radius R, centre G, unit axle a (the normal of its plane): its rim
// is G + R (cos s e1 + sin s e2) with e1, e2 orthonormal in the plane. The height of a rim point,
// z_G + R (cos s e1_z + sin s e2_z), is least, z_G - R sqrt(e1_z^2 + e2_z^2), in the direction
// -(e1_z e1 + e2_z e2), the projection of e_z on the plane, (1 - a a^T) e_z = e_z - a_z a, whose
// length is sqrt(1 - a_z^2). So the lowest point is
//     C = G - R u,   u = (e_z - a_z a) / sqrt(1 - a_z^2),   z_C = z_G - R sqrt(1 - a_z^2)
// (u_z = sqrt(1 - a_z^2)). A torus whose tube of radius rho has that circle as centre line touches
// the ground rho below it: C = G - R u - rho e_z. a_z = +-1 (axle along the ground normal, the
// wheel lying flat) leaves C undetermined: an error where it can be seen.
//
// Rows. Full no-slip: the material point of the wheel at C has no horizontal velocity, rows along
// N's x and y (`NAME_x`, `NAME_y`; `rows: ground`) or, the same constraint (`rows: wheel`), along
// the rim's horizontal tangent t = a x e_z / |a x e_z| = (a_y, -a_x, 0) / sqrt(1 - a_z^2) (rolling,
// `NAME_roll`) and, across it, along l = e_z x t = (a_x, a_y, 0) / sqrt(1 - a_z^2) (no lateral slip,
// `NAME_slip`); a knife edge
// (`no_slip: lateral`) has the second only. The vertical velocity of C vanishes by the height row
// z_C(q, t) = 0 (`NAME_height`), given unless z_C is identically zero (the model's coordinates
// already keep the wheel on the ground) or the same as an earlier row.
//
// sqrt(1 - a_z^2) is taken in closed form where 1 - a_z^2 reduces (sin^2 = 1 - cos^2) to a perfect
// square, e.g. cos(theta)^2 for a disk leaning by theta: the root is then the base with the sign it
// has at the reference configuration q = 0, valid while the wheel does not pass through lying flat.
#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "derive/detail/calculus.hpp"
#include "kinematics/detail/kinematics.hpp"

namespace maggi::kinematics::detail {

using namespace GiNaC;

namespace {

ex sine_squared_to_cosine(const ex& e) {
  return e.expand().subs(pow(sin(wild()), 2) == 1 - pow(cos(wild()), 2), subs_options::algebraic).expand();
}

// b with b^2 = e when e is a product of even powers and positive numbers; nullopt otherwise.
std::optional<ex> square_root_of_square(const ex& e) {
  auto factor_root = [](const ex& f) -> std::optional<ex> {
    if (is_a<numeric>(f) && ex_to<numeric>(f).is_positive() && ex_to<numeric>(f).is_rational()) {
      ex r = sqrt(f);
      if (is_a<numeric>(r)) return r;
      return std::nullopt;
    }
    if (is_a<GiNaC::power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_even())
      return pow(f.op(0), f.op(1) / 2);
    return std::nullopt;
  };
  if (is_a<GiNaC::mul>(e)) {
    ex out = 1;
    for (size_t i = 0; i < e.nops(); ++i) {
      auto r = factor_root(e.op(i));
      if (!r) return std::nullopt;
      out *= *r;
    }
    return out;
  }
  return factor_root(e);
}

}  // namespace

void set_no_slip_directions(RollingConstraint& rc, const WheelSpec& w, const Vec3& rolling,
                            const Vec3& lateral) {
  auto direction = [&](const Vec3& v) {
    VectorField f;
    f.value = v;
    f.loc = w.axle_loc;
    return f;
  };
  if (w.no_slip == WheelSpec::NoSlip::full && w.rows == WheelSpec::Rows::ground) {
    rc.directions = {direction({1, 0, 0}), direction({0, 1, 0})};
    rc.names = {w.name + "_x", w.name + "_y"};
    return;
  }
  if (w.no_slip == WheelSpec::NoSlip::full) {
    rc.directions.push_back(direction(rolling));
    rc.names.push_back(w.name + "_roll");
  }
  rc.directions.push_back(direction(lateral));
  rc.names.push_back(w.name + "_slip");
}

bool add_wheel_rows(Context& ctx) {
  ModelSpec& s = ctx.s;
  bool ok = true;
  for (const WheelSpec& w : s.wheels) {
    int body = -1;
    for (size_t i = 0; i < s.bodies.size(); ++i)
      if (s.bodies[i].name == w.body) body = static_cast<int>(i);
    if (body < 0 || s.bodies[body].kind != BodyKind::rigid) {
      ctx.d.error(w.body_loc,
                  body < 0 ? fmt::format("'{}' is not a body", w.body)
                           : fmt::format("wheel '{}' rolls a body that is not rigid", w.name),
                  "a wheel's body is a rigid body of `bodies:` (it spins about its axle)");
      ok = false;
      continue;
    }
    const Vec3* G = ctx.point(w.centre, w.centre_loc, "a wheel centre");
    const FrameMotion* F = ctx.frame(w.axle_frame, w.axle_loc, "a wheel axle");
    if (!G || !F) {
      ok = false;
      continue;
    }
    const Vec3 a = column(F->R, w.axle_axis);
    if (w.ground) {  // a plane or curved ground z = h(x, y): ground.cpp
      ok = add_ground_wheel_rows(ctx, w, body, *G, a) && ok;
      continue;
    }
    const char* flat_hint =
        "the contact point of a wheel lying flat is undetermined: take the axle along an axis that stays "
        "off the vertical (e.g. the wheel frame's y for a wheel in its x-z plane), or coordinates whose zero "
        "is "
        "not such a configuration";
    if (normal(a[0]).is_zero() && normal(a[1]).is_zero()) {
      ctx.d.error(
          w.axle_loc,
          fmt::format("wheel '{}': the axle is along the ground normal in every configuration", w.name),
          flat_hint);
      ok = false;
      continue;
    }
    const bool upright = a[2].is_zero();  // structurally: sqrt(1 - a_z^2) = 1, nothing to simplify
    ex root = 1;
    bool closed = true;
    if (!upright) {
      const ex s2 = 1 - pow(a[2], 2);
      std::optional<ex> r = square_root_of_square(sine_squared_to_cosine(s2));
      if (!r) r = square_root_of_square(maggi::detail::cos_squared_to_sine(s2.expand()).expand());
      closed = r.has_value();
      root = closed ? *r : sqrt(s2);
      const double at0 = ctx.at_reference(root);
      if (!(std::abs(at0) > 1e-9)) {
        ctx.d.error(
            w.axle_loc,
            fmt::format(
                "wheel '{}': the axle is along the ground normal at the reference configuration q = 0 "
                "(sqrt(1 - a_z^2) = {})",
                w.name, at0),
            flat_hint);
        ok = false;
        continue;
      }
      if (at0 < 0) root = -root;
    }
    auto simplified = [&](const ex& num) {
      if (upright) return num;
      if (!closed) return num / root;
      return normal(sine_squared_to_cosine(num) / root);
    };
    const Vec3 ez{0, 0, 1};
    Vec3 u;
    for (int i = 0; i < 3; ++i) u[i] = simplified(ez[i] - a[2] * a[i]);
    const ex R = w.radius.value, rho = w.tube.value;
    Vec3 C = sub(*G, scale(u, R));
    C[2] = (*G)[2] - R * root - rho;  // u_z = sqrt(1 - a_z^2)
    const Vec3 tangent{simplified(a[1]), simplified(-a[0]), 0},
        lateral{simplified(a[0]), simplified(a[1]), 0};

    RollingConstraint rc;
    rc.loc = w.loc;
    rc.body = body;
    rc.contact.value = C;
    rc.contact.loc = w.centre_loc;
    set_no_slip_directions(rc, w, tangent, lateral);
    s.rolling.push_back(rc);

    // the height row, unless the coordinates already keep C on the ground or an earlier row says it
    const ex height = C[2];
    if (normal(sine_squared_to_cosine(height)).is_zero()) continue;
    std::ostringstream text;
    text << height;
    if (!ctx.depends_on_q(height)) {
      ctx.d.error(
          w.centre_loc,
          fmt::format("wheel '{}' never touches the ground: its lowest point is at the constant height {}",
                      w.name, text.str()),
          "place the centre at the radius above the ground (z = r for an upright wheel), or give it a "
          "height coordinate");
      ok = false;
      continue;
    }
    bool repeated = false;
    for (const auto& h : s.holonomic_constraints)
      repeated =
          repeated || normal(h.expr.value - height).is_zero() || normal(h.expr.value + height).is_zero();
    if (repeated) continue;
    HolonomicConstraint hc;
    hc.name = w.name + "_height";
    hc.expr = ExprField{height, text.str(), w.loc};
    s.holonomic_constraints.push_back(hc);
  }
  return ok;
}

}  // namespace maggi::kinematics::detail

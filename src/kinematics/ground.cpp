// Wheels on a ground z = h(x, y) other than z = 0 (`ground:` of a wheel; README "Wheels on a surface
// z = h(x, y)"): the contact point, the no-slip rows and the contact condition.
//
// The ground's upward normal at (x, y) is n = (-h_x, -h_y, 1) / sqrt(1 + h_x^2 + h_y^2). A thin disk
// of radius R, centre G, unit axle a touches the ground at the rim point whose radius points along
// the projection of n on the disk's plane (the rim's tangent there, along a x n, lies in the
// ground's tangent plane): P = G - R u, u = (n - (n.a) a) / |n - (n.a) a|, |n - (n.a) a| =
// sqrt(1 - (n.a)^2). A torus (tube rho about that circle) touches rho further along -n. But n is
// taken at P's own (x, y): the contact is an implicit condition, and there are two cases.
//
// A plane (h linear in x, y with constant coefficients: n is the same everywhere) needs no
// implicit solve: P = G - R u - rho n in closed form, the generalization of wheels.cpp's e_z to n;
// the contact condition is the height row (`NAME_height`), P's distance from the plane times |N|,
// N = (-h_x, -h_y, 1): N.(P - (0, 0, h0)) = N.G - R |a x N| - rho |N| - h0 = 0 (N.u = |a x N|), the
// flat ground's z_G - R sqrt(1 - a_z^2) - rho with e_z replaced by N; it equals P_z - h(P_x, P_y).
//
// A curved ground takes the contact's x, y as two coordinates (xc, yc) the model declares
// (`contact: [xc, yc]`); P = (xc, yc, h(xc, yc)) lies on the ground by construction, and with
// d = Q - G, Q = P + rho n the tube's centre line point over P, the contact is three holonomic rows:
//   NAME_plane   d.a = 0                   Q in the wheel's plane
//   NAME_rim     d.d - R^2 = 0             Q on the circle of radius R
//   NAME_tangent N.(a x d) = 0             the circle's tangent at Q (along a x d) in the ground's
//                                          tangent plane, N = (-h_x, -h_y, 1) unnormalized
// Two coordinates and three rows: one net condition, as the height row on a plane. The rows
// together also hold at the rim's far point (d = +R u): the branch is the one the initial
// configuration is on. As Remark 3 of the paper asks, nothing is substituted from these rows before
// the derivation differentiates them: they are rows like any holonomic_constraints entry.
//
// No-slip (both cases): the material point of the wheel at P has no tangential velocity. Its normal
// velocity vanishes by the contact rows (the contact point slides along the rim, whose tangent is in
// the ground's tangent plane, so n.dP/dt = n.v_P), so rows along N's x and y (`rows: ground`,
// `NAME_x`, `NAME_y`; with n_z != 0 they and n.v_P = 0 give v_P = 0) or along the rolling direction
// t = a x n / |a x n| (`NAME_roll`) and across it l = n x t (`NAME_slip`; a knife edge has only it).
// |a x n| = sqrt(1 - (n.a)^2) = 0, the axle along the ground normal, leaves P undetermined: an error
// at the axle, symbolically or at the reference configuration.
#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "kinematics/detail/kinematics.hpp"

namespace maggi::kinematics::detail {

using namespace GiNaC;

namespace {

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

std::string text_of(const ex& e) {
  std::ostringstream o;
  o << e;
  return o.str();
}

const char* kParallelHint =
    "the contact point of a wheel whose axle is along the ground's normal is undetermined: take the axle "
    "along an axis that stays off the normal (e.g. the wheel frame's y for a wheel in its x-z plane), or "
    "coordinates whose zero is not such a configuration";

// s2 = |a x n|^2 = 1 - (n.a)^2 (or a positive multiple), formed from the cross product's components,
// which vanish to rounding (~1e-16, squared 1e-32) when a is along n, where 1 - (n.a)^2 would cancel
// only to ~1e-16. Zero at three random configurations (the axle along the normal in every
// configuration: identities such as cos(b) tan(b) = sin(b) are not seen symbolically) or at the
// reference q = 0 is an error at the axle; 1e-18 is an angle of 1e-9 rad, as wheels.cpp's test.
bool axle_off_normal(Context& ctx, const WheelSpec& w, const ex& s2) {
  bool everywhere = normal(s2).is_zero();
  if (!everywhere) {
    everywhere = true;
    for (unsigned seed : {21u, 22u, 23u})
      everywhere = everywhere && std::abs(ctx.at_random(s2, seed)) < 1e-18;
  }
  const double at0 = everywhere ? 0.0 : ctx.at_reference(s2);
  if (everywhere || !(at0 > 1e-18)) {
    ctx.d.error(
        w.axle_loc,
        everywhere
            ? fmt::format("wheel '{}': the axle is along the ground's normal in every configuration", w.name)
            : fmt::format("wheel '{}': the axle is along the ground's normal at the reference configuration "
                          "q = 0 (|a x n|^2 = {})",
                          w.name, at0),
        kParallelHint);
    return false;
  }
  return true;
}

}  // namespace

bool add_ground_wheel_rows(Context& ctx, const WheelSpec& w, int body, const Vec3& G, const Vec3& a) {
  ModelSpec& s = ctx.s;
  const WheelSpec::Ground& g = *w.ground;
  const ex h = g.height.value;
  const SourceLoc at = g.height.loc;
  // the ground is fixed: a moving one would need its velocity at P in the no-slip rows
  if (ctx.depends_on_q(h)) {
    ctx.d.error(at, fmt::format("wheel '{}': the ground's height depends on the coordinates or t", w.name),
                "the height is h(x, y) in a ground point's space coordinates x, y and parameters; a moving "
                "ground is not supported");
    return false;
  }
  const ex hx = h.diff(g.x), hy = h.diff(g.y);
  const bool plane = !hx.has(g.x) && !hx.has(g.y) && !hy.has(g.x) && !hy.has(g.y);
  const bool curved = !g.contact[0].empty();
  if (!plane && !curved) {
    ctx.d.error(at,
                fmt::format("wheel '{}': the ground z = {} is not a plane; its contact point is implicit",
                            w.name, g.height.text),
                "give the contact point's x and y as two coordinates of the model, `ground: {height: ..., "
                "contact: [xc, yc]}` (the contact rows then keep it on the ground and on the wheel), or "
                "a plane h0 + sx*x + sy*y");
    return false;
  }
  const ex R = w.radius.value, rho = w.tube.value;

  RollingConstraint rc;
  rc.loc = w.loc;
  rc.body = body;
  rc.contact.loc = w.centre_loc;
  Vec3 n, nn;  // the unit normal at P, and the same unnormalized (-h_x, -h_y, 1)
  Vec3 t;      // the rolling direction a x n / |a x n|
  std::vector<HolonomicConstraint> rows;
  auto row = [&](const std::string& suffix, const ex& f) {
    HolonomicConstraint hc;
    hc.name = w.name + suffix;
    hc.expr = ExprField{f, text_of(f), w.loc};
    rows.push_back(hc);
  };

  if (!curved) {
    // with N = (-h_x, -h_y, 1) unnormalized, |a x N| = sqrt(N.N - (N.a)^2) = |N| sqrt(1 - (n.a)^2):
    // u = (N - (N.a) a) / |a x N| needs no |N|, nor does the height row times |N| (a constant)
    nn = {-hx, -hy, 1};
    const ex norm = sqrt(1 + hx * hx + hy * hy);
    n = scale(nn, 1 / norm);
    const ex Na = dot(nn, a);
    const Vec3 axn = cross(a, nn);
    if (!axle_off_normal(ctx, w, dot(axn, axn))) return false;
    const ex root = sqrt(dot(nn, nn) - Na * Na);  // |a x N|
    Vec3 u;
    for (int i = 0; i < 3; ++i) u[i] = (nn[i] - Na * a[i]) / root;
    const Vec3 P = sub(G, add(scale(u, R), rho.is_zero() ? Vec3{0, 0, 0} : scale(n, rho)));
    rc.contact.value = P;
    t = scale(axn, 1 / root);
    // the height row: P's distance from the plane times |N|, N.(P - (0, 0, h0)) with N.u = |a x N|,
    // = N.G - R |a x N| - rho |N| - h0 (P_z - h(P_x, P_y), without P's terms), unless the
    // coordinates keep the wheel on the plane: identically zero symbolically, or to rounding (1e-12
    // relative) at three configurations, where a row that is not zero is O(1)
    const ex h0 = h.subs(lst{g.x == 0, g.y == 0});
    const ex height = dot(nn, G) - R * root - rho * norm - h0;
    bool zero = normal(height).is_zero();
    if (!zero) {
      zero = true;
      for (unsigned seed : {11u, 12u, 13u}) {
        const double v = ctx.at_random(height, seed), scale_ = 1 + std::abs(ctx.at_random(G[2], seed));
        zero = zero && std::abs(v) <= 1e-12 * scale_;
      }
    }
    if (!zero) {
      if (!ctx.depends_on_q(height)) {
        ctx.d.error(w.centre_loc,
                    fmt::format("wheel '{}' never touches the ground: its contact point is at the constant "
                                "height {} over it",
                                w.name, text_of(height)),
                    "place the centre at the radius above the ground, or give it a coordinate across it");
        return false;
      }
      row("_height", height);
    }
  } else {
    // the contact coordinates: declared, two different ones
    std::array<ex, 2> xc;
    for (int i = 0; i < 2; ++i) {
      bool found = false;
      for (const auto& c : s.coordinates)
        if (c.name == g.contact[i]) {
          xc[i] = c.q;
          found = true;
        }
      if (!found || (i == 1 && g.contact[0] == g.contact[1])) {
        ctx.d.error(
            g.contact_locs[i],
            found ? fmt::format("wheel '{}': the contact's x and y are the same coordinate", w.name)
                  : fmt::format("'{}' is not a coordinate (the contact's {} of wheel '{}')", g.contact[i],
                                i == 0 ? "x" : "y", w.name),
            "`contact: [xc, yc]` names two coordinates of `coordinates:`, the contact point's space x "
            "and y; the model's speeds (quasi_velocities or dependent) count them");
        return false;
      }
    }
    const lst at_contact{g.x == xc[0], g.y == xc[1]};
    const ex hq = h.subs(at_contact), hxq = hx.subs(at_contact), hyq = hy.subs(at_contact);
    nn = {-hxq, -hyq, 1};
    const ex norm = sqrt(1 + hxq * hxq + hyq * hyq);
    n = scale(nn, 1 / norm);
    const Vec3 P{xc[0], xc[1], hq};
    const Vec3 Q = rho.is_zero() ? P : add(P, scale(n, rho));
    const Vec3 d = sub(Q, G);
    const Vec3 axn = cross(a, nn);
    const ex axn2 = dot(axn, axn);
    // |a x N|^2 = |N|^2 (1 - (n.a)^2)
    if (!axle_off_normal(ctx, w, axn2)) return false;
    row("_plane", dot(d, a));
    row("_rim", dot(d, d) - R * R);
    row("_tangent", dot(nn, cross(a, d)));
    rc.contact.value = P;
    t = scale(axn, 1 / sqrt(axn2));
  }
  set_no_slip_directions(rc, w, t, cross(n, t));
  s.rolling.push_back(rc);
  for (auto& r : rows) s.holonomic_constraints.push_back(std::move(r));
  return true;
}

}  // namespace maggi::kinematics::detail

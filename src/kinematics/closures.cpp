// Closures: a loop cut open at a joint is closed again by P - Q = 0, one holonomic row per space
// component (NAME_x, NAME_y, NAME_z); a component that is identically zero (a planar loop's z) is
// no row. A constant nonzero component means the two points can never meet.
#include <fmt/format.h>

#include <sstream>

#include "kinematics/detail/kinematics.hpp"

namespace maggi::kinematics::detail {

using namespace GiNaC;

bool add_closure_rows(Context& ctx) {
  bool ok = true;
  for (const ClosureSpec& c : ctx.s.closures) {
    const Vec3* P = ctx.point(c.points[0], c.point_locs[0], "a closure");
    const Vec3* Q = ctx.point(c.points[1], c.point_locs[1], "a closure");
    if (!P || !Q) {
      ok = false;
      continue;
    }
    const Vec3 gap = sub(*P, *Q);
    int rows = 0;
    for (int i = 0; i < 3; ++i) {
      // expand(), not normal(): a gap is a polynomial in q and sines, and normal() creates temporary
      // symbols, which shift GiNaC's term order (and so CSE's counts) for everything derived after
      // (fourbar_frames: 315 rhs operations with it, 313 as fourbar_cartesian without)
      if (gap[i].expand().is_zero()) continue;
      std::ostringstream text;
      text << gap[i];
      if (!ctx.depends_on_q(gap[i])) {
        ctx.d.error(
            c.loc,
            fmt::format("closure '{}': the {} components of {} and {} differ by the constant {}", c.name,
                        "xyz"[i], c.points[0], c.points[1], text.str()),
            "a closure joins two points whose positions depend on the coordinates; check the offsets");
        ok = false;
        break;
      }
      HolonomicConstraint h;
      h.name = fmt::format("{}_{}", c.name, "xyz"[i]);
      h.expr = ExprField{gap[i], text.str(), c.loc};
      ctx.s.holonomic_constraints.push_back(h);
      ++rows;
    }
    if (ok && rows == 0) {
      ctx.d.error(c.loc,
                  fmt::format("closure '{}': {} and {} are the same point in every configuration", c.name,
                              c.points[0], c.points[1]),
                  "the loop is already closed by the points' definitions: drop the closure");
      ok = false;
    }
  }
  return ok;
}

}  // namespace maggi::kinematics::detail

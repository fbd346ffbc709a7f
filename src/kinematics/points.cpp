// Points: position in N = the position of the point it is given from + R_frame * offset (SymPy's
// Point.locatenew), and frame origins (a frame's `origin:`, a joint's `at:` plus its slide, else the
// parent's origin). A point given from itself through others is a cycle, reported where it closes.
#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <vector>

#include "kinematics/detail/kinematics.hpp"

namespace maggi::kinematics::detail {

namespace {

struct Resolver {
  Context& ctx;
  std::map<std::string, const PointSpec*> specs;
  std::set<std::string> in_progress, failed;
  std::vector<std::string> chain;

  bool enter(const std::string& id, const SourceLoc& at) {
    if (in_progress.count(id)) {
      std::string cycle;
      for (auto it = std::find(chain.begin(), chain.end(), id); it != chain.end(); ++it)
        cycle += *it + " -> ";
      ctx.d.error(at, fmt::format("cycle of points and frame origins: {}{}", cycle, id),
                  "each point is given from a point (or frame origin) that leads back to O without returning "
                  "to itself");
      failed.insert(chain.begin(), chain.end());
      return false;
    }
    in_progress.insert(id);
    chain.push_back(id);
    return true;
  }
  void leave(const std::string& id) {
    chain.pop_back();
    in_progress.erase(id);
  }

  std::optional<Vec3> origin(const std::string& frame, const SourceLoc& at) {
    if (frame == "N") return Vec3{0, 0, 0};
    if (auto it = ctx.origins.find(frame); it != ctx.origins.end()) return it->second;
    const std::string id = "origin of " + frame;
    if (failed.count(id)) return std::nullopt;
    const FrameMotion* f = ctx.frame(frame, at, "a frame");
    if (!f) return std::nullopt;
    const FrameMotion F = *f;
    if (!enter(id, at)) return std::nullopt;
    std::optional<Vec3> base =
        F.origin_point.empty() ? origin(F.parent, F.loc) : position(F.origin_point, F.origin_loc);
    leave(id);
    if (!base) {
      failed.insert(id);
      return std::nullopt;
    }
    return ctx.origins[frame] = add(*base, F.slide);
  }

  std::optional<Vec3> position(const std::string& name, const SourceLoc& at) {
    if (auto it = ctx.points.find(name); it != ctx.points.end()) return it->second;
    if (failed.count(name)) return std::nullopt;
    auto sp = specs.find(name);
    if (sp == specs.end()) {
      std::string declared = "O";
      for (const auto& [n, _] : specs) declared += ", " + n;
      ctx.d.error(at, fmt::format("unknown point '{}'", name),
                  "declared points: " + declared + " (O is the origin)");
      return std::nullopt;
    }
    const PointSpec& p = *sp->second;
    if (!enter(name, at)) return std::nullopt;
    Mat3 R = identity();
    bool ok = true;
    if (!p.frame.empty()) {
      const FrameMotion* f =
          ctx.frame(p.frame, p.frame_loc, fmt::format("the axes of point '{}'", p.name).c_str());
      if (f) R = f->R;
      ok = f != nullptr;
    }
    std::optional<Vec3> base;
    if (ok)
      base = !p.from.empty()    ? position(p.from, p.from_loc)
             : !p.frame.empty() ? origin(p.frame, p.frame_loc)
                                : Vec3{0, 0, 0};
    leave(name);
    if (!base) {
      failed.insert(name);
      return std::nullopt;
    }
    return ctx.points[name] = add(*base, mul(R, p.at.value));
  }
};

}  // namespace

bool resolve_points(Context& ctx) {
  ctx.points["O"] = Vec3{0, 0, 0};
  Resolver r{ctx, {}, {}, {}, {}};
  for (const auto& p : ctx.s.points) r.specs[p.name] = &p;
  bool ok = true;
  for (const auto& p : ctx.s.points) ok = r.position(p.name, p.loc).has_value() && ok;
  for (const auto& f : ctx.s.frames) ok = r.origin(f.name, f.loc).has_value() && ok;
  for (const auto& j : ctx.s.joints) ok = r.origin(j.child, j.child_loc).has_value() && ok;
  return ok;
}

}  // namespace maggi::kinematics::detail

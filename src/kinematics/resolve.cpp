// The stage's entry: frames, then points and origins, then what bodies, forces, torques and rolling
// constraints name, then the wheels' and closures' rows (README "Frames, points, joints, wheels").
#include <fmt/format.h>

#include <cmath>
#include <random>
#include <sstream>

#include "derive/derive.hpp"
#include "derive/detail/calculus.hpp"
#include "kinematics/detail/kinematics.hpp"
#include "kinematics/kinematics.hpp"

namespace maggi::kinematics {

using namespace GiNaC;
using namespace detail;

namespace detail {

ex Context::total_derivative(const ex& e) const {
  exmap tangent;
  for (const auto& c : s.coordinates) tangent[c.q] = c.qd;
  tangent[s.t] = 1;
  return maggi::directional_derivative(e, tangent);
}

namespace {
double evaluate_at(const ModelSpec& s, const ex& e, const std::vector<double>& q, double t) {
  exmap values;
  for (size_t i = 0; i < s.coordinates.size(); ++i) values[s.coordinates[i].q] = q[i];
  for (const auto& p : s.parameters) values[p.sym] = p.default_exact;
  values[s.t] = t;
  try {
    return maggi::detail::evaluate(e, values);
  } catch (const std::exception&) {
    return std::nan("");
  }
}
}  // namespace

double Context::at_reference(const ex& e) const {
  return evaluate_at(s, e, std::vector<double>(s.coordinates.size(), 0.0), 0.0);
}

double Context::at_random(const ex& e, unsigned seed) const {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  std::vector<double> q(s.coordinates.size());
  for (double& v : q) v = u(gen);
  return evaluate_at(s, e, q, 0.3);
}

bool Context::depends_on_q(const ex& e) const {
  for (const auto& c : s.coordinates)
    if (e.has(c.q)) return true;
  return e.has(s.t);
}

const FrameMotion* Context::frame(const std::string& name, const SourceLoc& at, const char* what) {
  if (auto it = frames.find(name); it != frames.end()) return &it->second;
  d.error(at, fmt::format("unknown frame '{}' ({})", name, what), "declared frames: " + names_of(frames));
  return nullptr;
}

const Vec3* Context::point(const std::string& name, const SourceLoc& at, const char* what) {
  if (auto it = points.find(name); it != points.end()) return &it->second;
  d.error(at, fmt::format("unknown point '{}' ({})", name, what), "declared points: " + names_of(points));
  return nullptr;
}

}  // namespace detail

namespace {

std::vector<std::string> texts(const Vec3& v) {
  std::vector<std::string> out;
  for (const ex& c : v) {
    std::ostringstream o;
    o << c;
    out.push_back(o.str());
  }
  return out;
}

bool resolve_bodies(Context& ctx) {
  bool ok = true;
  for (Body& b : ctx.s.bodies) {
    if (!b.point_name.empty()) {
      const Vec3* p =
          ctx.point(b.point_name, b.point_loc, fmt::format("the mass centre of '{}'", b.name).c_str());
      if (!p) {
        ok = false;
        continue;
      }
      b.position.value = *p;
      b.position.text = texts(*p);
      b.position.loc = b.point_loc;
    }
    if (!b.frame_name.empty()) {
      const FrameMotion* f =
          ctx.frame(b.frame_name, b.frame_loc, fmt::format("the axes of '{}'", b.name).c_str());
      if (!f) {
        ok = false;
        continue;
      }
      b.motion = Body::Motion{f->R, f->omega, f->omega_b};
    }
    if (!b.inertia_frame_name.empty()) {
      const FrameMotion* f = ctx.frame(b.inertia_frame_name, b.inertia_frame_loc,
                                       fmt::format("the inertia axes of '{}'", b.name).c_str());
      if (!f) {
        ok = false;
        continue;
      }
      if (!b.motion) {
        ctx.d.error(
            b.inertia_frame_loc, "inertia_frame needs the body's axes from `frame:`",
            "give the body `frame: F`; its inertia is then turned from inertia_frame's axes into F's");
        ok = false;
        continue;
      }
      // J_body = C J_G C^T with C = R_B^T R_G ([v]_B = C [v]_G): G must be fixed in the body, so C is
      // constant; checked at two configurations to 1e-9 (double evaluation of rotation entries)
      const Mat3 C = mul(transpose(b.motion->R), f->R);
      double worst = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          worst = std::max(worst, std::abs(ctx.at_random(C[i][j], 1) - ctx.at_random(C[i][j], 2)));
      if (!(worst < 1e-9)) {
        ctx.d.error(b.inertia_frame_loc,
                    fmt::format("inertia_frame '{}' turns relative to the axes of '{}'", b.inertia_frame_name,
                                b.name),
                    "the inertia is given in a frame fixed in the body (constant relative rotation)");
        ok = false;
        continue;
      }
      // C is constant: its value at q = 0, t = 0, exact (the parameters stay symbols)
      exmap zero;
      for (const auto& c : ctx.s.coordinates) zero[c.q] = 0;
      zero[ctx.s.t] = 0;
      Mat3 Cc;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Cc[i][j] = normal(C[i][j].subs(zero));
      Mat3 J;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) J[i][j] = b.inertia[i][j];
      const Mat3 JB = mul(mul(Cc, J), transpose(Cc));
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) b.inertia[i][j] = normal(JB[i][j].expand());
    }
  }
  return ok;
}

bool resolve_force(Context& ctx, PointForce& f) {
  if (!f.point_name.empty()) {
    const Vec3* p = ctx.point(f.point_name, f.point_name_loc, "where a force acts");
    if (!p) return false;
    f.point.value = *p;
    f.point.text = texts(*p);
    f.point.loc = f.point_name_loc;
  }
  if (!f.frame_name.empty()) {
    const FrameMotion* F = ctx.frame(f.frame_name, f.frame_name_loc, "the axes of a force");
    if (!F) return false;
    f.force.value = mul(F->R, f.force.value);
  }
  return true;
}

bool resolve_torque(Context& ctx, BodyTorque& m) {
  if (m.frame_name.empty()) return true;
  const FrameMotion* F = ctx.frame(m.frame_name, m.frame_name_loc, "the axes of a torque");
  if (!F) return false;
  m.torque.value = mul(F->R, m.torque.value);
  return true;
}

}  // namespace

bool resolve(ModelSpec& s, Diagnostics& d) {
  const bool uses =
      !s.frames.empty() || !s.points.empty() || !s.joints.empty() || !s.wheels.empty() || !s.closures.empty();
  bool named = false;
  for (const auto& b : s.bodies) named = named || !b.point_name.empty() || !b.frame_name.empty();
  auto forces_named = [&](const std::vector<PointForce>& fs) {
    for (const auto& f : fs) named = named || !f.point_name.empty() || !f.frame_name.empty();
  };
  forces_named(s.forces);
  for (const auto& e : s.effects) forces_named(e.forces);
  for (const auto& m : s.torques) named = named || !m.frame_name.empty();
  for (const auto& e : s.effects)
    for (const auto& m : e.torques) named = named || !m.frame_name.empty();
  for (const auto& r : s.rolling) named = named || !r.contact_name.empty();
  if (!uses && !named) return true;

  Context ctx{s, d, {}, {}, {}};
  if (!resolve_frames(ctx)) return false;
  if (!resolve_points(ctx)) return false;
  bool ok = resolve_bodies(ctx);
  for (auto& f : s.forces) ok = resolve_force(ctx, f) && ok;
  for (auto& m : s.torques) ok = resolve_torque(ctx, m) && ok;
  for (auto& e : s.effects) {
    for (auto& f : e.forces) ok = resolve_force(ctx, f) && ok;
    for (auto& m : e.torques) ok = resolve_torque(ctx, m) && ok;
  }
  for (auto& r : s.rolling) {
    if (r.contact_name.empty()) continue;
    const SourceLoc at = r.contact.loc;
    const Vec3* p = ctx.point(r.contact_name, at, "a contact point");
    if (!p) {
      ok = false;
      continue;
    }
    r.contact.value = *p;
    r.contact.text = texts(*p);
  }
  if (!ok) return false;
  ok = add_closure_rows(ctx);
  ok = add_wheel_rows(ctx) && ok;
  return ok && !d.has_errors();
}

}  // namespace maggi::kinematics

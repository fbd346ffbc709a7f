// Frames: the rotation of each frame relative to N and its angular velocity, built as products
// (parent's rotation times the frame's own, never expanded) together with the angular velocity,
// so that no R^T R = 1 has to be recognized afterwards.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <variant>
#include <vector>

#include "kinematics/detail/kinematics.hpp"

namespace maggi::kinematics::detail {

using namespace GiNaC;

namespace {

// The elementary rotation about axis x, y or z by angle a (rotated components -> original components).
Mat3 elementary(int axis, const ex& a) {
  ex c = cos(a), s = sin(a);
  switch (axis) {
    case 0:
      return {Vec3{1, 0, 0}, Vec3{0, c, -s}, Vec3{0, s, c}};
    case 1:
      return {Vec3{c, 0, s}, Vec3{0, 1, 0}, Vec3{-s, 0, c}};
    default:
      return {Vec3{c, -s, 0}, Vec3{s, c, 0}, Vec3{0, 0, 1}};
  }
}

// The rotation relative to the parent accumulated over a frame's list:
//   R_rel (frame -> parent components), w_p (relative angular velocity, parent components),
//   w_f (the same, the frame's own components).
struct Relative {
  Mat3 R = identity();
  Vec3 w_p{0, 0, 0}, w_f{0, 0, 0};
  // R = R_axis(angle) while every rotation so far is about one axis k (own and parent axis k are
  // then the same vector): -1 none yet (R = 1), -2 rotations about different axes or not elementary
  int axis = -1;
  ex angle = 0;
  void about(int k, const ex& a) {
    if (axis == -1 || axis == k) {
      axis = k;
      angle += a;
    } else {
      axis = -2;
    }
  }

  // About the frame's own current axis u (a unit vector in its components), by R_u:
  //   R <- R R_u, w_p <- w_p + R u a', w_f <- R_u^T w_f + u a'   (from R' R^T and R^T R'; R_u u = u).
  void own(const Mat3& Ru, const Vec3& u, const ex& rate) {
    w_p = add(w_p, scale(mul(R, u), rate));
    w_f = add(mul(transpose(Ru), w_f), scale(u, rate));
    R = mul(R, Ru);
  }
  // About an axis u fixed in the parent:  R <- R_u R, w_p <- R_u w_p + u a', w_f <- w_f + R^T u a'.
  void parent(const Mat3& Ru, const Vec3& u, const ex& rate) {
    w_p = add(mul(Ru, w_p), scale(u, rate));
    w_f = add(w_f, scale(mul(transpose(R), u), rate));
    R = mul(Ru, R);
  }
};

ex vee_of_skew(const Mat3& W, int i) {
  // the vector w of a skew matrix [w]x: w = (W_32, W_13, W_21)
  switch (i) {
    case 0:
      return W[2][1];
    case 1:
      return W[0][2];
    default:
      return W[1][0];
  }
}

// One rotation of a frame's list applied to `rel`; false after reporting.
struct ApplyRotation {
  Context& ctx;
  Relative& rel;
  const SourceLoc& loc;

  bool operator()(const ElementaryFrameRotation& r) const {
    const ex rate = ctx.total_derivative(r.angle.value);
    const Mat3 Re = elementary(r.axis, r.angle.value);
    if (r.own_axis)
      rel.own(Re, unit(r.axis), rate);
    else
      rel.parent(Re, unit(r.axis), rate);
    rel.about(r.axis, r.angle.value);
    return true;
  }

  // Rodrigues: R = cos(a) 1 + sin(a) [k]x + (1 - cos(a)) k k^T about the unit axis k, fixed in the parent.
  bool operator()(const AxisAngleRotation& r) const {
    Vec3 k = r.axis.value;
    for (const ex& c : k)
      if (ctx.depends_on_q(c) || c.has(ctx.s.t)) {
        ctx.d.error(
            r.axis.loc, "a rotation axis must be constant (free of the coordinates and t)",
            "turn about a constant axis, or give the rotation as a list of elementary rotations or a dcm");
        return false;
      }
    const ex norm2 = dot(k, k);
    if (std::abs(ctx.at_reference(norm2)) < 1e-24) {
      ctx.d.error(r.axis.loc, "the rotation axis is the zero vector", "give a nonzero axis, e.g. [0, 0, 1]");
      return false;
    }
    const ex norm = sqrt(norm2);
    if (!norm.is_equal(1)) k = scale(k, 1 / norm);
    const ex a = r.angle.value, c = cos(a), s = sin(a);
    Mat3 R;
    const Mat3 K = {Vec3{0, -k[2], k[1]}, Vec3{k[2], 0, -k[0]}, Vec3{-k[1], k[0], 0}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R[i][j] = (i == j ? c : ex(0)) + s * K[i][j] + (1 - c) * k[i] * k[j];
    rel.parent(R, k, ctx.total_derivative(a));
    rel.axis = -2;
    return true;
  }

  // A direction cosine matrix C (columns: the new axes in the current ones), applied like an own-axis
  // rotation: R <- R C, w_p <- w_p + R vee(C' C^T), w_f <- C^T w_f + vee(C^T C').
  bool operator()(const DcmRotation& r) const {
    Mat3 C, Cd;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        C[i][j] = r.dcm[i][j].value;
        Cd[i][j] = ctx.total_derivative(C[i][j]);
      }
    // C must be a rotation: C^T C = 1 and det C = 1, checked at two configurations to 1e-9 (the
    // entries are evaluated in double precision; a typo is off by far more)
    const Mat3 CtC = mul(transpose(C), C);
    for (unsigned seed : {1u, 2u}) {
      double worst = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          worst = std::max(worst, std::abs(ctx.at_random(CtC[i][j] - (i == j ? 1 : 0), seed)));
      const ex det = C[0][0] * (C[1][1] * C[2][2] - C[1][2] * C[2][1]) -
                     C[0][1] * (C[1][0] * C[2][2] - C[1][2] * C[2][0]) +
                     C[0][2] * (C[1][0] * C[2][1] - C[1][1] * C[2][0]);
      if (worst > 1e-9 || std::abs(ctx.at_random(det, seed) - 1) > 1e-9) {
        ctx.d.error(
            loc, "the dcm is not a rotation matrix (C^T C = 1, det C = 1 fails)",
            "its columns are the frame's axes in the parent's components: orthonormal and right-handed");
        return false;
      }
    }
    const Mat3 Wp = mul(Cd, transpose(C)), Wf = mul(transpose(C), Cd);
    Vec3 wp, wf;
    for (int i = 0; i < 3; ++i) {
      wp[i] = vee_of_skew(Wp, i);
      wf[i] = vee_of_skew(Wf, i);
    }
    rel.w_p = add(rel.w_p, mul(rel.R, wp));
    rel.w_f = add(mul(transpose(C), rel.w_f), wf);
    rel.R = mul(rel.R, C);
    rel.axis = -2;
    return true;
  }
};

struct Resolver {
  Context& ctx;
  std::map<std::string, const FrameSpec*> frames;
  std::map<std::string, const JointSpec*> joints;
  std::set<std::string> in_progress, failed;  // failed: reported once, then silently nullptr
  std::vector<std::string> chain;

  // The motion of `name`, its parent's first; nullptr after reporting.
  const FrameMotion* get(const std::string& name, const SourceLoc& at, const char* what) {
    if (auto it = ctx.frames.find(name); it != ctx.frames.end()) return &it->second;
    if (failed.count(name)) return nullptr;
    const FrameSpec* f = frames.count(name) ? frames[name] : nullptr;
    const JointSpec* j = joints.count(name) ? joints[name] : nullptr;
    if (!f && !j) {
      std::string declared = "N";
      for (const auto& [n, _] : frames) declared += ", " + n;
      for (const auto& [n, _] : joints) declared += ", " + n;
      ctx.d.error(
          at, fmt::format("unknown frame '{}' ({})", name, what),
          "declared frames: " + declared + " (N is the space axes; joints declare their child frames)");
      return nullptr;
    }
    if (in_progress.count(name)) {
      std::string cycle;
      for (auto it = std::find(chain.begin(), chain.end(), name); it != chain.end(); ++it)
        cycle += *it + " -> ";
      ctx.d.error(
          at, fmt::format("frame cycle: {}{}", cycle, name),
          "each frame is given relative to a parent that leads back to N without returning to itself");
      failed.insert(chain.begin(), chain.end());
      return nullptr;
    }
    in_progress.insert(name);
    chain.push_back(name);
    const std::string& parent_name = f ? f->parent : j->parent;
    const SourceLoc& parent_loc = f ? f->parent_loc : j->parent_loc;
    const FrameMotion* parent = get(parent_name, parent_loc, fmt::format("the parent of '{}'", name).c_str());
    chain.pop_back();
    in_progress.erase(name);
    if (!parent) {
      failed.insert(name);
      return nullptr;
    }
    const FrameMotion P = *parent;  // copy: the map grows below
    Relative rel;
    FrameMotion m;
    m.parent = parent_name;
    if (f) {
      m.origin_point = f->origin;
      m.origin_loc = f->origin_loc;
      m.loc = f->loc;
      for (size_t i = 0; i < f->rotations.size(); ++i)
        if (!std::visit(ApplyRotation{ctx, rel, f->rotation_locs[i]}, f->rotations[i])) {
          failed.insert(name);
          return nullptr;
        }
    } else {
      m.origin_point = j->at;
      m.origin_loc = j->at_loc;
      m.loc = j->loc;
      const JointMotion jm = joint_motion(ctx, *j);
      rel.R = jm.R_rel;
      rel.w_p = rel.w_f = jm.omega_rel;
      m.slide = mul(P.R, jm.slide);
      if (j->kind == JointSpec::Kind::revolute) rel.about(j->axis, j->coordinate.value);
    }
    // R_F = R_P R_rel; omega_F = omega_P + R_P w_p; in own axes R_rel^T omega_P,b + w_f.
    // Turns about one axis of N add up: R_k(a) R_k(b) = R_k(a + b), whose entries cos(a + b),
    // sin(a + b) cost two operations where the product's c_a c_b - s_a s_b costs three, and which
    // the derivation's trigonometric simplification sees through (a chain of steered frames, e.g.
    // the snakeboard's trucks on its board, models/snakeboard.yaml).
    if (rel.axis == -1) {
      m.R = P.R;
      m.axis = P.axis;
      m.angle = P.angle;
    } else if (rel.axis >= 0 && (P.axis == -1 || P.axis == rel.axis)) {
      m.axis = rel.axis;
      m.angle = P.axis == -1 ? rel.angle : P.angle + rel.angle;
      m.R = elementary(m.axis, m.angle);
    } else {
      m.R = mul(P.R, rel.R);
      m.axis = -2;
    }
    m.omega = add(P.omega, mul(P.R, rel.w_p));
    m.omega_b = add(mul(transpose(rel.R), P.omega_b), rel.w_f);
    return &(ctx.frames[name] = m);
  }
};

}  // namespace

bool resolve_frames(Context& ctx) {
  FrameMotion N;
  ctx.frames["N"] = N;
  Resolver r{ctx, {}, {}, {}, {}, {}};
  for (const auto& f : ctx.s.frames) r.frames[f.name] = &f;
  for (const auto& j : ctx.s.joints) r.joints[j.child] = &j;
  bool ok = true;
  for (const auto& f : ctx.s.frames) ok = r.get(f.name, f.loc, "a frame") && ok;
  for (const auto& j : ctx.s.joints) ok = r.get(j.child, j.child_loc, "a joint's child") && ok;
  return ok;
}

}  // namespace maggi::kinematics::detail

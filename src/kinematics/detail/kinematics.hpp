// Internals of the kinematics stage, one file per concept: frames.cpp (rotations and angular
// velocities), joints.cpp (the frames a joint makes), points.cpp (positions, frame origins),
// wheels.cpp (contact point and rows), closures.cpp (loop rows), resolve.cpp (the names bodies,
// forces and rolling constraints use).
#pragma once
#include <ginac/ginac.h>

#include <array>
#include <map>
#include <optional>
#include <string>

#include "diag/diagnostics.hpp"
#include "parse/model_spec.hpp"

namespace maggi::kinematics::detail {

using Vec3 = std::array<GiNaC::ex, 3>;
using Mat3 = std::array<Vec3, 3>;

inline GiNaC::ex dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline Vec3 add(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
inline Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Vec3 scale(const Vec3& a, const GiNaC::ex& s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
inline Vec3 mul(const Mat3& M, const Vec3& v) {
  return {dot(M[0], v), dot(M[1], v), dot(M[2], v)};
}
inline Mat3 transpose(const Mat3& M) {
  Mat3 T;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) T[i][j] = M[j][i];
  return T;
}
inline Mat3 mul(const Mat3& A, const Mat3& B) {
  Mat3 C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
  return C;
}
inline Mat3 identity() {
  return {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
}
inline Vec3 unit(int axis) {
  Vec3 e{0, 0, 0};
  e[axis] = 1;
  return e;
}
inline Vec3 column(const Mat3& M, int j) {
  return {M[0][j], M[1][j], M[2][j]};
}

// A frame resolved: its axes and angular velocity relative to the space axes N.
struct FrameMotion {
  Mat3 R = identity();       // frame components -> space components (its columns: the frame's axes in N)
  Vec3 omega{0, 0, 0};       // angular velocity, space components
  Vec3 omega_b{0, 0, 0};     // the same in the frame's own components
  std::string parent;        // "" for N
  std::string origin_point;  // `origin:` (frames) or `at:` (joints); "" for the parent's
  SourceLoc origin_loc;
  Vec3 slide{0, 0, 0};  // a prismatic joint's child: origin = (origin_point or parent's) + slide
  SourceLoc loc;
  // R = the elementary rotation about N's axis `axis` by `angle` (-1: R = 1; -2: any other), so
  // that a turn of a child about the same axis is R_k(angle + b), not the product (frames.cpp)
  int axis = -1;
  GiNaC::ex angle = 0;
};

struct Context {
  ModelSpec& s;
  Diagnostics& d;
  std::map<std::string, FrameMotion> frames;  // "N" included
  std::map<std::string, Vec3> points;         // "O" included
  std::map<std::string, Vec3> origins;        // of frames, once resolved
  GiNaC::ex total_derivative(const GiNaC::ex& e) const;
  // q = 0 (or the given values), parameters at their defaults, t = 0: a numeric value.
  double at_reference(const GiNaC::ex& e) const;
  // at a configuration drawn from the seeded generator (parameters at defaults, t = 0.3).
  double at_random(const GiNaC::ex& e, unsigned seed) const;
  bool depends_on_q(const GiNaC::ex& e) const;
  const FrameMotion* frame(const std::string& name, const SourceLoc& at, const char* what);
  const Vec3* point(const std::string& name, const SourceLoc& at, const char* what);
};

// frames.cpp: every frame of s.frames and of s.joints into ctx.frames (parents first; a cycle is an
// error at the frame's parent key).
bool resolve_frames(Context& ctx);
// joints.cpp: the relative rotation or slide a joint puts between its parent and child.
struct JointMotion {
  Mat3 R_rel = identity();
  Vec3 omega_rel{0, 0, 0};  // relative angular velocity (the same in parent and child components)
  Vec3 slide{0, 0, 0};      // in the parent's components
};
JointMotion joint_motion(const Context& ctx, const JointSpec& j);
// points.cpp: every point and frame origin into ctx.points / ctx.origins (a cycle is an error).
bool resolve_points(Context& ctx);
// wheels.cpp, closures.cpp: their rows appended to s.rolling and s.holonomic_constraints.
bool add_wheel_rows(Context& ctx);
// wheels.cpp: wheel w's no-slip directions and row names on rc, the same on every ground: the
// ground's x and y (`rows: ground`, full no-slip), else `NAME_roll` along `rolling` (full no-slip
// only) and `NAME_slip` along `lateral`.
void set_no_slip_directions(RollingConstraint& rc, const WheelSpec& w, const Vec3& rolling,
                            const Vec3& lateral);

// ground.cpp: the rows of wheel w (on body `body`, centre G, axle a) on its `ground:` z = h(x, y).
bool add_ground_wheel_rows(Context& ctx, const WheelSpec& w, int body, const Vec3& G, const Vec3& a);
bool add_closure_rows(Context& ctx);

// The names of resolved frames or points, comma-separated, for a hint.
template <class Value>
std::string names_of(const std::map<std::string, Value>& m) {
  std::string out;
  for (const auto& [n, _] : m) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace maggi::kinematics::detail

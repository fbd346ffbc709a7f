// What the parse stage hands to derive: a validated model with its symbols created in one fixed
// order (GiNaC orders terms by creation order, so a fixed order keeps output reproducible) and the
// source location of everything a later stage may need to complain about.
#pragma once
#include <ginac/ginac.h>

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "diag/diagnostics.hpp"

namespace maggi {

struct ExprField {
  GiNaC::ex value;
  std::string text;  // as written in the model file
  SourceLoc loc;
};

struct Coordinate {
  std::string name;
  SourceLoc loc;
  GiNaC::symbol q, qd, qdd;  // q, q' and q'' (the latter only appears in E_i(T))
};

struct Parameter {
  std::string name;
  SourceLoc loc;
  double default_value = 0;
  std::string default_text;  // as written, so emitted defaults are exact in long double too
  GiNaC::ex default_exact;   // the default as an exact constant (a rational, or e.g. pi/10)
  GiNaC::symbol sym;
};

struct Input {
  std::string name;
  SourceLoc loc;
  GiNaC::symbol sym;
};

struct Constraint {
  std::string name;  // may be empty
  ExprField expr;    // linear in the velocities (Eq. 4)
};

struct QuasiVelocity {
  std::string name;
  ExprField expr;  // a completing row of Eq. (19)
  GiNaC::symbol sym;
};

enum class Completion { quasi_velocities, dependent, none };  // none: only with the null-space formulation

// How the equations of motion are put (the header says which):
//   maggi       Maggi's equations (35b) in the independent speeds of the completion (quasi-velocities,
//               Eq. 19, or the Hadamard form, Eqs. 36-43): smallest state, but a Hadamard partition
//               divides by its pivots, singular where they vanish;
//   null_space  state (q, q'): M q'' + h = a^T lambda with a q'' = gamma, projected numerically on an
//               orthonormal basis of the null space of a (Householder QR in the emitted code at each
//               evaluation): no singular set wherever a has full rank, twice the state, drift at velocity level.
enum class Formulation { maggi, null_space };

// A vector in YAML `[ex, ex, ex]` (or `[ex, ex]`, z = 0): components in the space axes unless a
// `frame: body` says body axes.
struct VectorField {
  std::array<GiNaC::ex, 3> value{0, 0, 0};
  std::vector<std::string> text;
  SourceLoc loc;
};

enum class BodyKind { particle, planar, rigid };

// One elementary rotation of a 3-D body's orientation: about a body (moving) or space (fixed) axis.
struct ElementaryRotation {
  int axis = 0;            // 0 = x, 1 = y, 2 = z
  bool body_axis = true;   // body_x/y/z: R <- R R_e;  space_x/y/z: R <- R_e R
  ExprField angle;         // in q and t
};

// A rigid body's orientation as Euler parameters (`orientation: {quaternion: [e0, e1, e2, e3]}`,
// parse/quaternion.hpp): four coordinates, the unit-norm row among the holonomic constraints and the
// body-axis angular velocity 2 G(e) e' as three quasi-velocities, all formed by the parser.
struct QuaternionOrientation {
  std::array<int, 4> coordinate{-1, -1, -1, -1};  // indices into coordinates: e0 (scalar part), e1, e2, e3
  SourceLoc loc;                                  // the `quaternion:` key
  int norm_row = -1;                              // index into holonomic_constraints: e.e - 1 = 0
  int first_speed = -1;                           // quasi_velocities[first_speed + j], j < 3: omega_b,j
  std::array<std::string, 3> speeds;              // their names (`speeds:`, default BODY_w1..BODY_w3)
  std::array<SourceLoc, 3> speed_locs;
};

// A body from which the kinetic energy is formed (Eq. 11's integral over dm in closed form):
//   particle  T = m/2 v.v
//   planar    T = m/2 v.v + I/2 heading'^2  (I central, about the plane normal z)
//   rigid     T = m/2 v.v + 1/2 omega_b . J omega_b  (J central, body axes)
struct Body {
  std::string name;
  SourceLoc loc;
  BodyKind kind = BodyKind::particle;
  ExprField mass;
  VectorField position;                          // the mass centre, in q and t
  ExprField planar_inertia;                      // planar
  ExprField heading;                             // planar: rotation about z
  std::array<std::array<GiNaC::ex, 3>, 3> inertia{{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}};  // rigid (3 x 3, symmetric)
  SourceLoc inertia_loc;
  std::vector<ElementaryRotation> orientation;   // rigid: applied in order
  // The vocabulary of src/kinematics (README "Frames, points, joints, wheels"): a rigid body may take
  // its orientation from a frame (`frame:`), any body its mass centre from a point (`point:`), a rigid
  // body its inertia in a named frame's axes (`inertia_frame:`). kinematics::resolve fills
  // `position` and `motion` from them; assemble then uses `motion` instead of `orientation`.
  std::string frame_name, point_name, inertia_frame_name;
  SourceLoc frame_loc, point_loc, inertia_frame_loc;
  struct Motion {
    std::array<std::array<GiNaC::ex, 3>, 3> R;  // body axes -> space axes
    std::array<GiNaC::ex, 3> omega, omega_b;    // angular velocity in space and in body axes
  };
  std::optional<Motion> motion;
  std::optional<QuaternionOrientation> quaternion;  // rigid, instead of `orientation`
};

// A force vector applied at a point: Q_i += F . d v_P / d q'_i (the partial velocities).
struct PointForce {
  SourceLoc loc;
  int body = -1;           // -1: the point moves as its position says
  bool has_point = false;  // the point's position (space axes); otherwise `offset` from the mass centre
  VectorField point;
  VectorField offset;      // body axes (zero: the mass centre)
  VectorField force;
  bool body_frame = false;  // force components in body axes
  // `point: NAME`, `frame: NAME` (a point or frame of `points:`/`frames:`): kinematics::resolve
  // turns them into `point` and space-axis components of `force`
  std::string point_name, frame_name;
  SourceLoc point_name_loc, frame_name_loc;
};

// A torque on a body: Q_i += M . d omega / d q'_i.
struct BodyTorque {
  SourceLoc loc;
  int body = -1;
  VectorField torque;
  bool body_frame = false;
  std::string frame_name;  // `frame: NAME`: components in a named frame (resolved to space axes)
  SourceLoc frame_name_loc;
};

// f(q,t) = 0; used in velocity form sum_i df/dq_i q_i' + df/dt (the original kept for drift control).
struct HolonomicConstraint {
  std::string name;  // may be empty
  ExprField expr;
};

// Rolling without slipping: the material point of `body` at `contact` has the velocity of the
// material point of `on` there (zero if none) along each direction: (v_P - v_P^on) . d_j = 0.
struct RollingConstraint {
  SourceLoc loc;
  int body = -1;
  int on = -1;
  VectorField contact;                // the contact point (space axes), in q and t
  std::string contact_name;           // `contact: NAME`, a point (kinematics::resolve fills `contact`)
  std::vector<VectorField> directions;
  std::vector<std::string> names;     // one per direction (may be empty)
};

// ---- Frames, points, joints, wheels (read by src/parse/parse_frames.cpp, resolved by src/kinematics)
// Names of frames and points are their own namespaces; `N` (the space axes) and `O` (the fixed origin)
// are predefined. Semantics as SymPy's mechanics: a frame's rotation is given relative to its parent
// (ReferenceFrame.orient), a point at an offset from another point (Point.locatenew).

// One rotation relative to the parent, applied in order. A new kind (e.g. a quaternion, issue #16
// item 4) is a new alternative here and a case in src/kinematics/frames.cpp's rotation_of.
struct ElementaryFrameRotation {  // `{own_z: psi}` (about the frame's current axis) or `{parent_z: psi}`
  int axis = 0;
  bool own_axis = true;
  ExprField angle;
};
struct AxisAngleRotation {  // `{axis: [ax, ay, az], angle: th}`: axis in the parent's components, constant
  VectorField axis;
  ExprField angle;
};
struct DcmRotation {  // `{dcm: [[..], [..], [..]]}`: columns are the frame's axes in the parent's components
  std::array<std::array<ExprField, 3>, 3> dcm;
};
using FrameRotation = std::variant<ElementaryFrameRotation, AxisAngleRotation, DcmRotation>;

struct FrameSpec {
  std::string name;
  SourceLoc loc;
  std::string parent = "N";  // `parent:` (default N)
  SourceLoc parent_loc;
  std::string origin;        // `origin:` a point (empty: the parent's origin)
  SourceLoc origin_loc;
  std::vector<FrameRotation> rotations;
  std::vector<SourceLoc> rotation_locs;
};

struct PointSpec {
  std::string name;
  SourceLoc loc;
  std::string from;   // `from:` a point (empty: the origin of `frame`, or O)
  SourceLoc from_loc;
  std::string frame;  // `frame:` the axes `at` is given in (empty: N)
  SourceLoc frame_loc;
  VectorField at;     // `at: [a, b, c]`, in q and t
};

// A joint makes its child frame: revolute = the parent turned about `axis` by `angle` (an own-axis
// rotation), prismatic = the parent's axes moved along `axis` by `distance`; origin at `at`.
struct JointSpec {
  std::string name;
  SourceLoc loc;
  enum class Kind { revolute, prismatic } kind = Kind::revolute;
  std::string parent = "N", child, at;  // at: a point (empty: the parent's origin)
  SourceLoc parent_loc, child_loc, at_loc;
  int axis = 2;         // x, y, z of the parent (the same in the child for a revolute joint)
  SourceLoc axis_loc;
  ExprField coordinate;  // the joint angle or distance, in q and t
};

// A wheel rolling on the ground z = 0: `body` rolls, its centre at `centre`, its axle the `axle`
// axis of a frame. thin disk (`radius`) or torus (`radius` to the tube's centre line, `tube`).
struct WheelSpec {
  std::string name;
  SourceLoc loc;
  std::string body, centre, axle_frame;
  SourceLoc body_loc, centre_loc, axle_loc;
  int axle_axis = 1;
  ExprField radius, tube;  // tube 0: a thin disk
  enum class NoSlip { full, lateral } no_slip = NoSlip::full;  // lateral: knife edge (one row)
  // full no-slip along N's x and y (rows NAME_x, NAME_y) or along the wheel's rolling and lateral
  // directions (NAME_roll, NAME_slip): the same constraint, the reactions in other axes
  enum class Rows { ground, wheel } rows = Rows::ground;
  // `ground:` the surface z = h(x, y) it rolls on instead of z = 0 (README "Wheels on a surface z =
  // h(x, y)"): a plane in closed form, a curved surface with the contact's x, y as two coordinates.
  struct Ground {
    ExprField height;                     // in x, y (the placeholders below) and parameters
    GiNaC::symbol x{"x"}, y{"y"};         // a ground point's space x, y, local to `height`
    std::array<std::string, 2> contact;   // coordinates: the contact's x, y; empty for a plane
    std::array<SourceLoc, 2> contact_locs;
    SourceLoc loc;
  };
  std::optional<Ground> ground;
};

// A loop closed at two points: P - Q = 0 (its identically-zero components dropped).
struct ClosureSpec {
  std::string name;  // rows name_x, name_y, name_z
  SourceLoc loc;
  std::array<std::string, 2> points;
  std::array<SourceLoc, 2> point_locs;
};

// A named group of impressed forces and potentials (`effects:` in the model file), each a
// contribution to Q_i (Eq. 12). A scene enables some of them; the parser drops the others before
// anything is derived and adds the enabled ones to the model's always-on contributions.
struct Effect {
  std::string name;
  SourceLoc loc;
  std::string description;
  std::vector<ExprField> generalized_forces;  // one per coordinate (0 where none)
  std::vector<PointForce> forces;
  std::vector<BodyTorque> torques;
  ExprField potential_energy;  // V(q,t): Q_i -= dV/dq_i
  ExprField dissipation;       // Rayleigh D(q,q',t): Q_i -= dD/dq'_i
};

// What the emitted code computes besides rhs, kinematics and jacobian (a scene's `outputs:`).
struct OutputSelection {
  bool state = true, reactions = true, energy = true, residuals = true;
};

// What a model was specialized to (a scene's `effects:`, `fixed:` and `outputs:`), for the
// emitted header's top comment and for the runtime.
struct Specialization {
  std::string scene_file;                     // empty: no scene, the full model
  std::vector<std::string> enabled, disabled;  // effect names in model order
  struct Folded {
    std::string name, text;  // parameter and its value as the scene wrote it
  };
  std::vector<Folded> folded;
  std::vector<std::string> dropped_parameters, dropped_inputs;  // used only by disabled effects
  OutputSelection outputs;
};

struct ModelSpec {
  std::string file;
  std::string name;
  std::string description;  // the header comment of the model file
  SourceLoc name_loc;
  GiNaC::symbol t;
  std::vector<Coordinate> coordinates;
  std::vector<Parameter> parameters;
  std::vector<Input> inputs;
  ExprField kinetic_energy;                   // explicit T (0, empty text, when not given); added to the bodies'
  std::vector<Body> bodies;
  ExprField potential_energy;                 // V(q,t): Q_i -= dV/dq_i (0 when not given)
  ExprField dissipation;                      // Rayleigh D(q,q',t): Q_i -= dD/dq'_i (0 when not given)
  std::vector<PointForce> forces;
  std::vector<BodyTorque> torques;
  std::vector<Constraint> constraints;        // velocity form as written
  std::vector<HolonomicConstraint> holonomic_constraints;
  std::vector<RollingConstraint> rolling;
  // The vocabulary as written; kinematics::resolve (called by the parser) has already turned it into
  // bodies' motion and positions, forces' points and components, holonomic_constraints and rolling.
  std::vector<FrameSpec> frames;
  std::vector<PointSpec> points;
  std::vector<JointSpec> joints;
  std::vector<WheelSpec> wheels;
  std::vector<ClosureSpec> closures;
  std::vector<ExprField> generalized_forces;  // one per coordinate (0 where the file gives none)
  Completion completion = Completion::quasi_velocities;
  std::vector<QuasiVelocity> quasi_velocities;  // Completion::quasi_velocities
  std::vector<int> dependent;                   // Completion::dependent: coordinate indices
  std::vector<SourceLoc> dependent_locs;
  SourceLoc completion_loc;
  Formulation formulation = Formulation::maggi;  // `formulation:`; the CLI or a scene may override it
  SourceLoc formulation_loc;
  // The enabled effects as written, in model order. The parser has already added them to
  // generalized_forces, forces, torques, potential_energy and dissipation above, so later stages
  // need not look at them; disabled ones are gone (their names are in `specialization`).
  std::vector<Effect> effects;
  Specialization specialization;

  int n() const { return static_cast<int>(coordinates.size()); }
  // All constraint rows: velocity, holonomic (differentiated) and one per rolling direction.
  int m() const {
    size_t r = constraints.size() + holonomic_constraints.size();
    for (const auto& c : rolling) r += c.directions.size();
    return static_cast<int>(r);
  }
};

}  // namespace maggi

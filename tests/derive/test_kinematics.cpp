// src/kinematics: frames, points, joints, wheels and closures resolved into the bodies' motion,
// positions and rows, each against the closed form of the configuration it states ("the
// difference normalizes to zero"); rotation kinds that state the same rotation give the same
// motion; the wheel's contact point of a leaning disk and a torus (issue 16, items 1-3).
#include <catch2/catch.hpp>

#include "parse/parse.hpp"
#include "support/symbolic.hpp"

using namespace GiNaC;

namespace {

const char* kHead =
    "name: k\ncoordinates: [x, y, psi, theta, phi, s]\nparameters: {m: 1.0, r: 0.5, rho: 0.1}\n";

maggi::ModelSpec parsed(const std::string& body) {
  maggi::Diagnostics d;
  auto s = maggi::parse_model_text(std::string(kHead) + body, "test.yaml", d);
  INFO(maggi::format(d));
  REQUIRE(s);
  return *s;
}

struct Syms {
  ex x, y, psi, th, phi, s, psid, thd, phid, r, rho;
  explicit Syms(const maggi::ModelSpec& m)
      : x(m.coordinates[0].q),
        y(m.coordinates[1].q),
        psi(m.coordinates[2].q),
        th(m.coordinates[3].q),
        phi(m.coordinates[4].q),
        s(m.coordinates[5].q),
        psid(m.coordinates[2].qd),
        thd(m.coordinates[3].qd),
        phid(m.coordinates[4].qd),
        r(m.parameters[1].sym),
        rho(m.parameters[2].sym) {}
};

const char* kSpeeds =
    "quasi_velocities: {w1: \"x'\", w2: \"y'\", w3: \"psi'\", w4: \"theta'\", w5: \"phi'\", w6: \"s'\"}\n";

// The model's one rolling constraint touches the ground at (x, y, 0), below the centre (x, y, .).
void check_one_contact_below_centre(const maggi::ModelSpec& m) {
  Syms v(m);
  REQUIRE(m.rolling.size() == 1);
  const auto& c = m.rolling[0].contact.value;
  MAGGI_CHECK_SYMBOLIC_EQUAL(c[0], v.x);
  MAGGI_CHECK_SYMBOLIC_EQUAL(c[1], v.y);
  MAGGI_CHECK_SYMBOLIC_EQUAL(c[2], 0);
}

}  // namespace

TEST_CASE("a prismatic joint on a revolute one places its child's origin along the turned axis",
          "[kinematics]") {
  auto m = parsed(
      "joints:\n"
      "  arm: {type: revolute, child: A, axis: z, coordinate: psi}\n"
      "  slide: {type: prismatic, parent: A, child: S, axis: x, coordinate: s}\n"
      "points:\n  P: {frame: S, at: [0, r, 0]}\n"
      "bodies:\n  - {name: bead, type: particle, mass: m, point: P}\n" +
      std::string(kSpeeds));
  Syms v(m);
  const auto& p = m.bodies[0].position.value;
  // origin of S: s along A's x; P: r along S's y (S has A's axes)
  MAGGI_CHECK_SYMBOLIC_EQUAL(p[0], v.s * cos(v.psi) - v.r * sin(v.psi));
  MAGGI_CHECK_SYMBOLIC_EQUAL(p[1], v.s * sin(v.psi) + v.r * cos(v.psi));
  MAGGI_CHECK_SYMBOLIC_EQUAL(p[2], 0);
}

TEST_CASE("an axis-angle rotation and a dcm give the elementary rotation's axes and angular velocity",
          "[kinematics]") {
  auto m = parsed(
      "frames:\n"
      "  E: {rotation: [{own_z: psi}, {own_x: theta}]}\n"
      "  K: {rotation: [{axis: [0, 0, 2], angle: psi}, {parent_z: 0}, {own_x: theta}]}\n"
      "  C: {rotation: [{dcm: [[\"cos(psi)\", \"-sin(psi)\", 0], [\"sin(psi)\", \"cos(psi)\", 0], [0, 0, "
      "1]]},"
      " {own_x: theta}]}\n"
      "  P: {rotation: [{parent_x: theta}, {parent_z: psi}]}\n"
      "bodies:\n"
      "  - {name: e, type: rigid, mass: m, inertia: [1, 2, 3], position: [0, 0, 0], frame: E}\n"
      "  - {name: k, type: rigid, mass: m, inertia: [1, 2, 3], position: [0, 0, 0], frame: K}\n"
      "  - {name: c, type: rigid, mass: m, inertia: [1, 2, 3], position: [0, 0, 0], frame: C}\n"
      "  - {name: p, type: rigid, mass: m, inertia: [1, 2, 3], position: [0, 0, 0], frame: P}\n" +
      std::string(kSpeeds));
  Syms v(m);
  const auto& E = *m.bodies[0].motion;
  // omega of Rz(psi) Rx(theta): psi' e_z + theta' (A's x); in own axes
  // (theta', psi' sin(theta), psi' cos(theta))
  MAGGI_CHECK_SYMBOLIC_EQUAL(E.omega[0], v.thd * cos(v.psi));
  MAGGI_CHECK_SYMBOLIC_EQUAL(E.omega[1], v.thd * sin(v.psi));
  MAGGI_CHECK_SYMBOLIC_EQUAL(E.omega[2], v.psid);
  MAGGI_CHECK_SYMBOLIC_EQUAL(E.omega_b[0], v.thd);
  MAGGI_CHECK_SYMBOLIC_EQUAL(E.omega_b[1], v.psid * sin(v.th));
  MAGGI_CHECK_SYMBOLIC_EQUAL(E.omega_b[2], v.psid * cos(v.th));
  // about the parent's (fixed) axes in the order x then z is the same rotation as own z then own x
  for (int b = 1; b < 4; ++b) {
    INFO("body " << m.bodies[b].name);
    const auto& M = *m.bodies[b].motion;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) MAGGI_CHECK_SYMBOLIC_EQUAL(M.R[i][j], E.R[i][j]);
      MAGGI_CHECK_SYMBOLIC_EQUAL(M.omega[i], E.omega[i]);
      MAGGI_CHECK_SYMBOLIC_EQUAL(M.omega_b[i], E.omega_b[i]);
    }
  }
}

TEST_CASE("turns about one axis of N add up into one rotation, others stay products", "[kinematics]") {
  // A board turned by psi, a truck steered on it by -phi (a joint), a frame turned further about
  // the same vertical (about the parent's and its own z), and one tilted about its own x
  auto m = parsed(
      "frames:\n"
      "  B: {rotation: [{own_z: psi}]}\n"
      "  U: {parent: T, rotation: [{parent_z: theta}, {own_z: phi}]}\n"
      "  W: {parent: T, rotation: [{own_x: theta}]}\n"
      "joints:\n  steer: {type: revolute, parent: B, child: T, axis: z, coordinate: \"-phi\"}\n"
      "bodies:\n"
      "  - {name: bt, type: rigid, mass: m, inertia: [1, 2, 3], position: [0, 0, 0], frame: T}\n"
      "  - {name: bu, type: rigid, mass: m, inertia: [1, 2, 3], position: [0, 0, 0], frame: U}\n"
      "  - {name: bw, type: rigid, mass: m, inertia: [1, 2, 3], position: [0, 0, 0], frame: W}\n" +
      std::string(kSpeeds));
  Syms v(m);
  const auto &T = *m.bodies[0].motion, &U = *m.bodies[1].motion, &W = *m.bodies[2].motion;
  // structurally R_z(psi - phi) and R_z(psi + theta): cos and sin of the sum, not the product's
  // cos(psi) cos(phi) + sin(psi) sin(phi) (the same value at three operations more)
  CHECK(T.R[0][0].is_equal(cos(v.psi - v.phi)));
  CHECK(T.R[1][0].is_equal(sin(v.psi - v.phi)));
  CHECK(T.R[0][1].is_equal(-sin(v.psi - v.phi)));
  CHECK(T.R[2][2].is_equal(1));
  CHECK(U.R[0][0].is_equal(cos(v.psi + v.th)));
  CHECK(U.R[1][0].is_equal(sin(v.psi + v.th)));
  for (int i = 0; i < 2; ++i) {
    MAGGI_CHECK_SYMBOLIC_EQUAL(T.omega[i], 0);
    MAGGI_CHECK_SYMBOLIC_EQUAL(U.omega[i], 0);
    MAGGI_CHECK_SYMBOLIC_EQUAL(U.omega_b[i], 0);
  }
  MAGGI_CHECK_SYMBOLIC_EQUAL(T.omega[2], v.psid - v.phid);
  MAGGI_CHECK_SYMBOLIC_EQUAL(U.omega[2], v.psid + v.thd);
  MAGGI_CHECK_SYMBOLIC_EQUAL(U.omega_b[2], v.psid + v.thd);
  // W = R_z(psi - phi) R_x(theta), a product: its axes and angular velocity as for any other chain
  const ex a = v.psi - v.phi, ad = v.psid - v.phid;
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.R[0][0], cos(a));
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.R[0][1], -sin(a) * cos(v.th));
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.R[1][2], -cos(a) * sin(v.th));
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.R[2][2], cos(v.th));
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.omega[0], v.thd * cos(a));
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.omega[1], v.thd * sin(a));
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.omega[2], ad);
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.omega_b[0], v.thd);
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.omega_b[1], ad * sin(v.th));
  MAGGI_CHECK_SYMBOLIC_EQUAL(W.omega_b[2], ad * cos(v.th));
}

TEST_CASE("inertia given in a frame fixed in the body is turned into the body's axes", "[kinematics]") {
  auto m = parsed(
      "frames:\n  B: {rotation: [{own_z: psi}]}\n  T: {parent: B, rotation: [{own_x: \"pi/2\"}]}\n"
      "bodies:\n  - {name: b, type: rigid, mass: m, inertia: [1, 2, 3], inertia_frame: T, position: [0, 0, "
      "0], "
      "frame: B}\n" +
      std::string(kSpeeds));
  // T's y is B's z and T's z is -B's y: the moments 2 and 3 swap
  const auto& J = m.bodies[0].inertia;
  CHECK(J[0][0] == 1);
  CHECK(J[1][1] == 3);
  CHECK(J[2][2] == 2);
  CHECK(J[0][1].is_zero());
  CHECK(J[1][2].is_zero());
}

TEST_CASE("a leaning disk's and a torus' contact point is the lowest point in closed form", "[kinematics]") {
  const std::string frames =
      "frames:\n  A: {rotation: [{own_z: psi}]}\n  B: {parent: A, rotation: [{own_x: theta}]}\n"
      "  D: {parent: B, rotation: [{own_y: phi}]}\n"
      "points:\n  C: {at: [x, y, 0]}\n  G: {from: C, frame: B, at: [0, 0, r]}\n"
      "bodies:\n  - {name: d, type: rigid, mass: m, inertia: [1, 2, 1], point: G, frame: D}\n";
  SECTION("thin disk, full no-slip: contact (x, y, 0), rows along x and y, no height row") {
    auto m = parsed(frames + "wheels:\n  w: {body: d, centre: G, axle: {frame: D, axis: y}, radius: r}\n" +
                    kSpeeds);
    check_one_contact_below_centre(m);
    CHECK(m.rolling[0].names == std::vector<std::string>{"w_x", "w_y"});
    CHECK(m.holonomic_constraints.empty());
  }
  SECTION("knife edge: one row across the wheel, along the horizontal axle") {
    auto m = parsed(
        frames +
        "wheels:\n  w: {body: d, centre: G, axle: {frame: D, axis: y}, radius: r, no_slip: lateral}\n" +
        kSpeeds);
    Syms v(m);
    REQUIRE(m.rolling.size() == 1);
    REQUIRE(m.rolling[0].directions.size() == 1);
    const auto& l = m.rolling[0].directions[0].value;
    MAGGI_CHECK_SYMBOLIC_EQUAL(l[0], -sin(v.psi));
    MAGGI_CHECK_SYMBOLIC_EQUAL(l[1], cos(v.psi));
    MAGGI_CHECK_SYMBOLIC_EQUAL(l[2], 0);
  }
  SECTION("torus: the lowest point of the tube lies rho below the centre line's") {
    const std::string torus =
        "frames:\n  A: {rotation: [{own_z: psi}]}\n  B: {parent: A, rotation: [{own_x: theta}]}\n"
        "  D: {parent: B, rotation: [{own_y: phi}]}\n"
        "points:\n  C: {at: [x, y, 0]}\n  H: {from: C, at: [0, 0, rho]}\n  G: {from: H, frame: B, at: [0, 0, "
        "r]}\n"
        "bodies:\n  - {name: d, type: rigid, mass: m, inertia: [1, 2, 1], point: G, frame: D}\n"
        "wheels:\n  w: {body: d, centre: G, axle: {frame: D, axis: y}, radius: r, tube: rho}\n";
    auto m = parsed(torus + kSpeeds);
    check_one_contact_below_centre(m);
    CHECK(m.holonomic_constraints.empty());
  }
  SECTION("a torus whose centre is placed for a thin disk never touches the ground: an error at the centre") {
    maggi::Diagnostics d;
    auto m = maggi::parse_model_text(
        std::string(kHead) + frames +
            "wheels:\n  w: {body: d, centre: G, axle: {frame: D, axis: y}, radius: r, tube: rho}\n" + kSpeeds,
        "test.yaml", d);
    CHECK_FALSE(m);
    REQUIRE(d.all().size() == 1);
    CHECK(d.all()[0].message.find("never touches the ground") != std::string::npos);
    CHECK_FALSE(d.all()[0].hint.empty());
  }
}

TEST_CASE("on an incline (ground: {height}) the contact point and the knife edge's direction are the plane's",
          "[kinematics]") {
  // T: the incline, the space axes turned by 0.3 about y (T.z = (sin 0.3, 0, cos 0.3), the plane
  // z = -tan(0.3) x); C = T (x, y, 0) is on it, and G = C + r B.z (+ rho T.z for a torus) puts the
  // wheel on it at every q: the wheel must find C, and no height row (zero to rounding)
  const std::string frames =
      "frames:\n  T: {rotation: [{parent_y: 0.3}]}\n  A: {parent: T, rotation: [{own_z: psi}]}\n"
      "  B: {parent: A, rotation: [{own_x: theta}]}\n  D: {parent: B, rotation: [{own_y: phi}]}\n"
      "points:\n  C: {frame: T, at: [x, y, 0]}\n  H: {from: C, frame: T, at: [0, 0, rho]}\n"
      "  G: {from: C, frame: B, at: [0, 0, r]}\n  K: {from: H, frame: B, at: [0, 0, r]}\n";
  const std::string ground = ", ground: {height: \"-tan(0.3)*x\"}}\n";
  auto at = [](const ex& e, const Syms& v, double x, double y, double psi, double th) {
    const ex n = e.subs(lst{v.x == x, v.y == y, v.psi == psi, v.th == th, v.phi == 0.7, v.r == 0.5, v.rho == 0.1})
                     .evalf();
    REQUIRE(is_a<numeric>(n));
    return ex_to<numeric>(n).to_double();
  };
  const double b = 0.3;
  const double states[][4] = {{0.2, -0.4, 0.9, 0.3}, {-1.1, 0.6, -2.0, -0.8}, {0.0, 1.3, 2.7, 1.1}};
  SECTION("thin disk and torus: the contact is C, no height row") {
    for (const char* centre : {"G", "K"}) {
      const bool torus = std::string(centre) == "K";
      auto m = parsed(frames + "bodies:\n  - {name: d, type: rigid, mass: m, inertia: [1, 2, 1], point: " + centre +
                      ", frame: D}\nwheels:\n  w: {body: d, centre: " + centre +
                      ", axle: {frame: D, axis: y}, radius: r" + (torus ? ", tube: rho" : "") + ground + kSpeeds);
      Syms v(m);
      INFO(centre);
      REQUIRE(m.rolling.size() == 1);
      CHECK(m.holonomic_constraints.empty());
      const auto& c = m.rolling[0].contact.value;
      for (const auto& s : states) {
        const double Cx = std::cos(b) * s[0], Cy = s[1], Cz = -std::sin(b) * s[0];
        // double evaluation of sqrt(1 - (n.a)^2) and the rotations: 1e-14 of |C| ~ 1
        CHECK(std::abs(at(c[0], v, s[0], s[1], s[2], s[3]) - Cx) < 1e-14);
        CHECK(std::abs(at(c[1], v, s[0], s[1], s[2], s[3]) - Cy) < 1e-14);
        CHECK(std::abs(at(c[2], v, s[0], s[1], s[2], s[3]) - Cz) < 1e-14);
      }
    }
  }
  SECTION("knife edge: one row across the wheel in the plane, along A.y") {
    auto m = parsed(frames + "bodies:\n  - {name: d, type: rigid, mass: m, inertia: [1, 2, 1], point: G, frame: D}\n" +
                    "wheels:\n  w: {body: d, centre: G, axle: {frame: D, axis: y}, radius: r, no_slip: lateral" +
                    ground + kSpeeds);
    Syms v(m);
    REQUIRE(m.rolling.size() == 1);
    REQUIRE(m.rolling[0].directions.size() == 1);
    CHECK(m.rolling[0].names == std::vector<std::string>{"w_slip"});
    const auto& l = m.rolling[0].directions[0].value;
    for (const auto& s : states) {
      // A.y = Ry(b) Rz(psi) e_y = (-cos(b) sin(psi), cos(psi), sin(b) sin(psi))
      CHECK(std::abs(at(l[0], v, s[0], s[1], s[2], s[3]) + std::cos(b) * std::sin(s[2])) < 1e-14);
      CHECK(std::abs(at(l[1], v, s[0], s[1], s[2], s[3]) - std::cos(s[2])) < 1e-14);
      CHECK(std::abs(at(l[2], v, s[0], s[1], s[2], s[3]) - std::sin(b) * std::sin(s[2])) < 1e-14);
    }
  }
}

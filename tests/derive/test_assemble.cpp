// detail::assemble: T, Q and the velocity-form constraint rows formed from bodies, forces, torques,
// V(q,t), holonomic and rolling constraints, each checked against the textbook expression of the
// model's system ("the difference normalizes to zero"), and the parse errors of the new keys.
#include <catch2/catch.hpp>

#include "derive/detail/assemble.hpp"
#include "parse/parse.hpp"
#include "support/symbolic.hpp"

using namespace GiNaC;
using maggi::detail::Assembly;

namespace {

struct Loaded {
  maggi::ModelSpec spec;
  Assembly as;
  ex q(int i) const { return spec.coordinates[i].q; }
  ex qd(int i) const { return spec.coordinates[i].qd; }
  ex par(const std::string& name) const {
    for (const auto& p : spec.parameters)
      if (p.name == name) return p.sym;
    FAIL("no parameter " << name);
    return 0;
  }
  ex in(const std::string& name) const {
    for (const auto& u : spec.inputs)
      if (u.name == name) return u.sym;
    FAIL("no input " << name);
    return 0;
  }
};

Loaded load(const std::string& file, const maggi::SceneRequest* scene = nullptr) {
  maggi::Diagnostics d;
  auto spec = maggi::parse_model(std::string(MAGGI_SOURCE_DIR) + "/models/" + file, d, scene);
  INFO(maggi::format(d));
  REQUIRE(spec);
  auto as = maggi::detail::assemble(*spec, d);
  INFO(maggi::format(d));
  REQUIRE(as);
  return {*spec, *as};
}

}  // namespace

TEST_CASE("sled_bodies assembles the sled's T (60), Q and blade constraint (57)", "[assemble][sled]") {
  auto B = load("sled_bodies.yaml");
  auto S = load("sled.yaml");
  // sled.yaml's symbols are its own: map them by position onto sled_bodies'.
  exmap to_b;
  for (int i = 0; i < 3; ++i) {
    to_b[S.spec.coordinates[i].q] = B.q(i);
    to_b[S.spec.coordinates[i].qd] = B.qd(i);
  }
  for (size_t j = 0; j < S.spec.parameters.size(); ++j) to_b[S.spec.parameters[j].sym] = B.spec.parameters[j].sym;
  for (size_t j = 0; j < S.spec.inputs.size(); ++j) to_b[S.spec.inputs[j].sym] = B.spec.inputs[j].sym;
  MAGGI_CHECK_SYMBOLIC_EQUAL(B.as.T, S.as.T.subs(to_b));
  for (int i = 0; i < 3; ++i) MAGGI_CHECK_SYMBOLIC_EQUAL(B.as.Q[i], S.as.Q[i].subs(to_b));
  REQUIRE(B.as.constraints.size() == 1);
  MAGGI_CHECK_SYMBOLIC_EQUAL(B.as.constraints[0].expr, S.as.constraints[0].expr.subs(to_b));
  CHECK(B.as.constraints[0].name == "w_1");
}

TEST_CASE("cartesian pendulum: holonomic constraint differentiated, the original kept; V gives Q", "[assemble]") {
  auto P = load("cartesian_pendulum.yaml");
  ex x = P.q(0), y = P.q(1), m = P.par("m"), l = P.par("l"), g = P.par("g");
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.T, m / 2 * (pow(P.qd(0), 2) + pow(P.qd(1), 2)));
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[0], 0);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[1], -m * g);
  REQUIRE(P.as.constraints.size() == 1);
  const auto& c = P.as.constraints[0];
  CHECK(c.origin == maggi::detail::VelocityConstraint::Origin::holonomic);
  MAGGI_CHECK_SYMBOLIC_EQUAL(c.expr, 2 * x * P.qd(0) + 2 * y * P.qd(1));
  MAGGI_CHECK_SYMBOLIC_EQUAL(c.position, pow(x, 2) + pow(y, 2) - pow(l, 2));
  CHECK(c.loc.line > 0);
}

TEST_CASE("double pendulum: T and Q are Taylor's (11.38)-(11.41)", "[assemble]") {
  auto P = load("double_pendulum.yaml");
  ex t1 = P.q(0), t2 = P.q(1), w1 = P.qd(0), w2 = P.qd(1);
  ex m1 = P.par("m1"), m2 = P.par("m2"), l1 = P.par("l1"), l2 = P.par("l2"), g = P.par("g");
  ex T = (m1 + m2) / 2 * pow(l1 * w1, 2) + m2 * l1 * l2 * w1 * w2 * cos(t1 - t2) + m2 / 2 * pow(l2 * w2, 2);
  ex diff = (P.as.T - T).expand();
  // cos(t1 - t2) = cos t1 cos t2 + sin t1 sin t2: GiNaC does not expand it, so compare at that form.
  diff = diff.subs(cos(t1 - t2) == cos(t1) * cos(t2) + sin(t1) * sin(t2));
  MAGGI_CHECK_SYMBOLIC_EQUAL(diff, 0);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[0], -(m1 + m2) * g * l1 * sin(t1));
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[1], -m2 * g * l2 * sin(t2));
  CHECK(P.as.constraints.empty());
}

TEST_CASE("rolling disk: T and the rolling rows x' = r phi' cos(psi), y' = r phi' sin(psi)", "[assemble][disk]") {
  auto P = load("rolling_disk.yaml");
  ex x = P.q(0), y = P.q(1), psi = P.q(2), th = P.q(3), phi = P.q(4);
  ex xd = P.qd(0), yd = P.qd(1), psid = P.qd(2), thd = P.qd(3), phid = P.qd(4);
  ex m = P.par("m"), r = P.par("r"), g = P.par("g");
  ex A = m * r * r / 4, C = m * r * r / 2;
  // G = (x + r sin psi sin th, y - r cos psi sin th, r cos th); omega in the lean frame (e1, e2, e3):
  // (th', phi' + psi' sin th, psi' cos th).
  ex vx = xd + r * (cos(psi) * sin(th) * psid + sin(psi) * cos(th) * thd);
  ex vy = yd + r * (sin(psi) * sin(th) * psid - cos(psi) * cos(th) * thd);
  ex vz = -r * sin(th) * thd;
  ex T = m / 2 * (vx * vx + vy * vy + vz * vz) +
         (A * thd * thd + C * pow(phid + psid * sin(th), 2) + A * pow(psid * cos(th), 2)) / 2;
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.T, T);
  REQUIRE(P.as.constraints.size() == 2);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.constraints[0].expr, xd - r * phid * cos(psi));
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.constraints[1].expr, yd - r * phid * sin(psi));
  // gravity at G: Q = -m g d(r cos th)/dq
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[3], m * g * r * sin(th));
  for (int i : {0, 1, 2, 4}) MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[i], 0);
  (void)x, (void)y, (void)phi;
}

TEST_CASE("turntable ball: rheonomic rows v_P - Omega e_z x r_P = 0", "[assemble][turntable]") {
  auto P = load("turntable_ball.yaml");
  ex x = P.q(0), y = P.q(1), a = P.q(2), b = P.q(3), c = P.q(4);
  ex ad = P.qd(2), bd = P.qd(3), cd = P.qd(4);
  ex m = P.par("m"), r = P.par("r"), Om = P.par("Omega");
  ex wx = cos(c) * cos(b) * ad - sin(c) * bd, wy = sin(c) * cos(b) * ad + cos(c) * bd, wz = cd - sin(b) * ad;
  REQUIRE(P.as.constraints.size() == 2);
  // v_P = (x' - r wy, y' + r wx, 0), the table's point there moves with (-Omega y, Omega x, 0).
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.constraints[0].expr, P.qd(0) - r * wy + Om * y);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.constraints[1].expr, P.qd(1) + r * wx - Om * x);
  ex J = ex(2) / 5 * m * r * r;
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.T, m / 2 * (pow(P.qd(0), 2) + pow(P.qd(1), 2)) + J / 2 * (wx * wx + wy * wy + wz * wz));
}

TEST_CASE("diff drive: T, wheel torques and the three rolling rows", "[assemble][diff_drive]") {
  // the effect drive alone (the others have their own test below)
  maggi::SceneRequest drive_only;
  drive_only.scene_file = "drive_only";
  drive_only.all_effects = false;
  drive_only.effects = {{"drive", {}}};
  auto P = load("diff_drive.yaml", &drive_only);
  ex th = P.q(2), xd = P.qd(0), yd = P.qd(1), thd = P.qd(2), pRd = P.qd(3), pLd = P.qd(4);
  ex mc = P.par("mc"), Ic = P.par("Ic"), d = P.par("d"), mw = P.par("mw"), Ja = P.par("Ja"), Jd = P.par("Jd"),
     r = P.par("r"), b = P.par("b");
  ex T = (mc + 2 * mw) / 2 * (xd * xd + yd * yd) + mc * d * thd * (yd * cos(th) - xd * sin(th)) +
         (Ic + mc * d * d + 2 * mw * b * b + 2 * Jd) / 2 * thd * thd + Ja / 2 * (pRd * pRd + pLd * pLd);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.T, T);
  ex v = cos(th) * xd + sin(th) * yd;
  REQUIRE(P.as.constraints.size() == 3);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.constraints[0].expr, v + b * thd - r * pRd);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.constraints[1].expr, -sin(th) * xd + cos(th) * yd);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.constraints[2].expr, v - b * thd - r * pLd);
  for (int i : {0, 1, 2}) MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[i], 0);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[3], P.in("tau_R"));
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[4], P.in("tau_L"));
  CHECK(P.as.constraints[1].name == "no_slip");
}

TEST_CASE("diff drive: each effect's generalized forces, by hand", "[assemble][diff_drive][effects]") {
  auto P = load("diff_drive.yaml");
  ex x = P.q(0), th = P.q(2), xd = P.qd(0), yd = P.qd(1), pRd = P.qd(3), pLd = P.qd(4);
  ex mc = P.par("mc"), d = P.par("d"), mw = P.par("mw"), r = P.par("r"), g = P.par("g"), alpha = P.par("alpha"),
     Crr = P.par("Crr"), we = P.par("we"), rho = P.par("rho"), CdA = P.par("CdA"), ve = P.par("ve");
  (void)x;
  // drag: F = -rho/2 CdA |v| v at the axle midpoint, whose velocity is (x', y'): Q_x, Q_y only
  ex speed = sqrt(xd * xd + yd * yd + ve * ve);
  ex Qx = -rho / 2 * CdA * speed * xd, Qy = -rho / 2 * CdA * speed * yd;
  // slope: V = g sin(alpha) (mc x_G + 2 mw x): -dV/dx = -(mc + 2 mw) g sin(alpha),
  // -dV/dtheta = mc d g sin(alpha) sin(theta)
  Qx += -(mc + 2 * mw) * g * sin(alpha);
  ex Qth = mc * d * g * sin(alpha) * sin(th);
  // rolling resistance: Crr N r against each wheel's spin, N = (mc + 2 mw) g cos(alpha) / 2
  ex N = (mc + 2 * mw) * g * cos(alpha) / 2;
  ex QR = P.in("tau_R") - Crr * N * r * pRd / sqrt(pRd * pRd + we * we);
  ex QL = P.in("tau_L") - Crr * N * r * pLd / sqrt(pLd * pLd + we * we);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[0], Qx);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[1], Qy);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[2], Qth);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[3], QR);
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[4], QL);
  CHECK(P.spec.specialization.enabled == std::vector<std::string>{"drive", "rolling_resistance", "drag", "slope"});
}

TEST_CASE("sled_spring: the spring's V and Rayleigh D give M - k phi - c phi' on phi", "[assemble][effects]") {
  auto P = load("sled_spring.yaml");
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.Q[2], P.in("M") - P.par("k") * P.q(2) - P.par("c") * P.qd(2));
  MAGGI_CHECK_SYMBOLIC_EQUAL(P.as.V, P.par("k") / 2 * pow(P.q(2), 2));
}

TEST_CASE("angular velocity from elementary rotations: skew(omega) = R' R^T, omega_b = R^T omega", "[assemble][rotation]") {
  const char* text = R"(name: spin
coordinates: [p, q, s]
parameters: {k: 2}
bodies:
  - {name: B, type: rigid, mass: 1, inertia: [1, 2, 3], position: [0, 0, 0],
     orientation: [{body_z: p}, {space_x: "q + k*t"}, {body_y: s}, {space_z: "p*q"}]}
)";
  maggi::Diagnostics d;
  auto spec = maggi::parse_model_text(text, "spin.yaml", d);
  INFO(maggi::format(d));
  REQUIRE(spec);
  auto k = maggi::detail::body_kinematics(*spec, spec->bodies[0]);
  ex Rd[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rd[i][j] = maggi::detail::total_derivative(*spec, k.R[i][j]);
  auto RdRT = [&](int i, int j) { return Rd[i][0] * k.R[j][0] + Rd[i][1] * k.R[j][1] + Rd[i][2] * k.R[j][2]; };
  MAGGI_CHECK_SYMBOLIC_EQUAL(RdRT(2, 1), k.omega[0]);
  MAGGI_CHECK_SYMBOLIC_EQUAL(RdRT(0, 2), k.omega[1]);
  MAGGI_CHECK_SYMBOLIC_EQUAL(RdRT(1, 0), k.omega[2]);
  MAGGI_CHECK_SYMBOLIC_EQUAL(RdRT(0, 0), 0);
  for (int i = 0; i < 3; ++i)
    MAGGI_CHECK_SYMBOLIC_EQUAL(k.R[0][i] * k.omega[0] + k.R[1][i] * k.omega[1] + k.R[2][i] * k.omega[2], k.omega_b[i]);
}

namespace {
struct BadCase {
  const char* what;
  const char* text;
  int line, col;
  const char* message;
};
const char* kHead = "name: bad\ncoordinates: [x, y]\nparameters: {m: 1}\n";  // 3 lines
const BadCase kBad[] = {
    {"unknown key in a body", "bodies:\n  - {name: B, type: particle, mass: m, position: [x, y], colour: red}\n", 5, 58,
     "unknown key 'colour' in a body"},
    {"unknown body type", "bodies:\n  - {name: B, type: blob, mass: m, position: [x, y]}\n", 5, 21, "unknown body type 'blob'"},
    {"velocity in a position", "bodies:\n  - {name: B, type: particle, mass: m, position: [\"x'\", y]}\n", 5, 52,
     "velocity x' is not allowed here"},
    {"force on an undeclared body",
     "bodies:\n  - {name: B, type: particle, mass: m, position: [x, y]}\nforces:\n  - {body: C, force: [1, 0]}\n", 7, 12,
     "'C' is not a body"},
    {"heading on a particle", "bodies:\n  - {name: B, type: particle, mass: m, position: [x, y], heading: x}\n", 5, 58,
     "'heading' is only for planar bodies"},
    {"bad rotation axis",
     "bodies:\n  - {name: B, type: rigid, mass: m, inertia: [1, 1, 1], position: [x, y], orientation: [{body_w: x}]}\n", 5,
     90, "unknown rotation axis 'body_w'"},
    {"non-symmetric inertia",
     "bodies:\n  - {name: B, type: rigid, mass: m, inertia: [[1, 2, 0], [0, 1, 0], [0, 0, 1]], position: [x, y], "
     "orientation: [{body_z: x}]}\n",
     5, 51, "not symmetric"},
    {"scalar torque on a rigid body",
     "bodies:\n  - {name: B, type: rigid, mass: m, inertia: [1, 1, 1], position: [x, y], orientation: [{body_z: x}]}\n"
     "torques:\n  - {body: B, torque: x}\n",
     7, 23, "a scalar torque is only for planar bodies"},
    {"vector of wrong length", "bodies:\n  - {name: B, type: particle, mass: m, position: [x]}\n", 5, 50,
     "vector of 2 or 3 expressions"},
    {"velocity in a holonomic constraint",
     "kinetic_energy: \"x'^2\"\nholonomic_constraints: [\"x - y'\"]\ndependent: [x]\n", 5, 30,
     "velocity y' is not allowed here"},
    {"holonomic constraint free of q", "kinetic_energy: \"x'^2 + y'^2\"\nholonomic_constraints: [\"m - 1\"]\ndependent: [x]\n",
     5, 25, "does not depend on the coordinates"},
    {"neither T nor bodies", "inputs: [u]\n", 1, 1, "neither kinetic_energy nor bodies"},
    {"rolling direction the contact cannot move along",
     "bodies:\n  - {name: B, type: particle, mass: m, position: [x, y]}\nrolling:\n"
     "  - {body: B, contact: [x, y], directions: [[0, 0, 1]]}\ndependent: [x]\n",
     7, 45, "no component along direction 1"},
};
}  // namespace

TEST_CASE("malformed bodies, forces and constraints: file:line:col and a hint", "[assemble][diagnostics]") {
  for (const auto& c : kBad) {
    DYNAMIC_SECTION(c.what) {
      maggi::Diagnostics d;
      std::string text = std::string(kHead) + c.text;
      auto spec = maggi::parse_model_text(text, "bad.yaml", d);
      if (spec) {
        auto as = maggi::detail::assemble(*spec, d);
        CHECK_FALSE(as);
      }
      INFO(text);
      INFO(maggi::format(d));
      REQUIRE(d.all().size() == 1);
      const auto& e = d.all()[0];
      CHECK(e.loc.file == "bad.yaml");
      CHECK(e.loc.line == c.line);
      CHECK(e.loc.col == c.col);
      CHECK(e.message.find(c.message) != std::string::npos);
      CHECK_FALSE(e.hint.empty());
    }
  }
}

TEST_CASE("explicit kinetic_energy is added to the bodies'; forces at body offsets in body axes", "[assemble]") {
  const char* text = R"(name: mixed
coordinates: [x, y, h]
parameters: {m: 2, J: 3, a: 0.5, k: 7}
inputs: [F, M]
kinetic_energy: "k/2*h'^2"
bodies:
  - {name: P, type: planar, mass: m, inertia: J, position: [x, y], heading: h}
forces:
  - {body: P, offset: [a, 0], force: [0, F], frame: body}
torques:
  - {body: P, torque: [0, 0, M]}
)";
  maggi::Diagnostics d;
  auto spec = maggi::parse_model_text(text, "mixed.yaml", d);
  INFO(maggi::format(d));
  REQUIRE(spec);
  auto as = maggi::detail::assemble(*spec, d);
  REQUIRE(as);
  const auto& c = spec->coordinates;
  ex m = spec->parameters[0].sym, J = spec->parameters[1].sym, a = spec->parameters[2].sym, k = spec->parameters[3].sym;
  ex F = spec->inputs[0].sym, M = spec->inputs[1].sym, h = c[2].q;
  MAGGI_CHECK_SYMBOLIC_EQUAL(as->T, k / 2 * pow(c[2].qd, 2) + m / 2 * (pow(c[0].qd, 2) + pow(c[1].qd, 2)) +
                                        J / 2 * pow(c[2].qd, 2));
  // F along the body y axis at the body point (a, 0): Q = (-F sin h, F cos h, a F + M).
  MAGGI_CHECK_SYMBOLIC_EQUAL(as->Q[0], -F * sin(h));
  MAGGI_CHECK_SYMBOLIC_EQUAL(as->Q[1], F * cos(h));
  MAGGI_CHECK_SYMBOLIC_EQUAL(as->Q[2], a * F + M);
}

// maggi-gen linearize (issue 12): every expected eigenvalue is a closed form derived here, in the
// comments, from the mechanics (not from the tool's code).
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run/commands.hpp"
#include "run/linearize.hpp"
#include "run/session.hpp"
#include "support.hpp"
#include "support/tolerance.hpp"

using namespace maggi::run;
using namespace maggi::run::test;
namespace fs = std::filesystem;
using cplx = std::complex<double>;

namespace {

fs::path scene_dir() {
  const fs::path d = fs::path(MAGGI_TEST_CACHE_DIR).parent_path() / "linearize-scenes";
  fs::create_directories(d);
  return d;
}

// A scene file for `model` (relative to the repository) with the given YAML body.
std::string write_scene(const std::string& name, const std::string& model, const std::string& body) {
  const fs::path p = scene_dir() / (name + ".yaml");
  std::ofstream(p) << "model: " << source_path(model) << "\n" << body;
  return p.string();
}

struct Setup {
  Scene scene;
  Problem problem;
};

// The scene loaded for linearize and bound to the model emitted in `formulation` ("" the model's).
Setup setup(const std::string& scene_path, const std::string& model, const std::string& formulation = "") {
  maggi::Diagnostics d;
  auto sc = load_scene(scene_path, d, ScenePurpose::linearize);
  INFO(maggi::format(d));
  REQUIRE(sc);
  maggi::HeaderOptions opt;
  opt.formulation = formulation;
  auto m = emitted_model(model, opt);
  auto pb = bind_scene(*sc, m, d);
  INFO(maggi::format(d));
  REQUIRE(pb);
  return {*sc, *pb};
}

LinearSystem linearized(const Setup& s) {
  maggi::Diagnostics d;
  auto lin = Linearizer::make(s.scene, s.problem, d);
  INFO(maggi::format(d));
  REQUIRE(lin);
  auto sys = lin->linearize(d);
  INFO(maggi::format(d));
  REQUIRE(sys);
  return *sys;
}

std::string linearize_errors(const Setup& s) {
  maggi::Diagnostics d;
  auto lin = Linearizer::make(s.scene, s.problem, d);
  if (lin) lin->linearize(d);
  return maggi::format(d);
}

std::vector<cplx> eig(const Eigen::MatrixXd& A) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  std::vector<cplx> v(es.eigenvalues().data(), es.eigenvalues().data() + A.rows());
  std::sort(v.begin(), v.end(), [](cplx a, cplx b) {
    return std::abs(a.imag()) != std::abs(b.imag()) ? std::abs(a.imag()) < std::abs(b.imag())
                                                    : a.real() < b.real();
  });
  return v;
}

// Each expected value matched by the nearest computed eigenvalue within tol * scale.
void require_spectrum(const std::vector<cplx>& got, std::vector<cplx> want, double tol, double scale) {
  REQUIRE(got.size() == want.size());
  std::vector<bool> used(got.size(), false);
  for (const cplx& w : want) {
    std::size_t best = 0;
    double bd = 1e300;
    for (std::size_t i = 0; i < got.size(); ++i)
      if (!used[i] && std::abs(got[i] - w) < bd) bd = std::abs(got[i] - w), best = i;
    used[best] = true;
    INFO("expected " << w << ", nearest computed " << got[best] << ", |difference| " << bd << " > "
                     << tol * scale);
    CHECK(bd <= tol * scale);
  }
}

int run(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return linearize_main(int(args.size()), argv.data());
}

}  // namespace

// Double pendulum (point masses m1, m2 on rods l1, l2) hanging at rest. T = 1/2 q'^T M q',
// V = -(m1+m2) g l1 cos th1 - m2 g l2 cos th2, so about th = 0: M = [[(m1+m2) l1^2, m2 l1 l2],
// [m2 l1 l2, m2 l2^2]], K = diag((m1+m2) g l1, m2 g l2), and det(K - w^2 M) = 0 gives
// w^4 (M11 M22 - M12^2) - w^2 (K11 M22 + K22 M11) + K11 K22 = 0.
TEST_CASE("double pendulum: normal-mode frequencies and the second-order form", "[linearize]") {
  const double m1 = 1.3, m2 = 0.7, l1 = 0.9, l2 = 0.6, g = 9.81;
  const auto sc = write_scene("double_pendulum", "models/double_pendulum.yaml",
                              "parameters: {m1: 1.3, m2: 0.7, l1: 0.9, l2: 0.6, g: 9.81}\n"
                              "operating_point: {coordinates: {th1: 0, th2: 0}, speeds: {w1: 0, w2: 0}}\n");
  const auto s = setup(sc, "models/double_pendulum.yaml");
  const LinearSystem L = linearized(s);
  const double M11 = (m1 + m2) * l1 * l1, M12 = m2 * l1 * l2, M22 = m2 * l2 * l2, K11 = (m1 + m2) * g * l1,
               K22 = m2 * g * l2;
  const double a = M11 * M22 - M12 * M12, b = K11 * M22 + K22 * M11, c = K11 * K22;
  const double w1 = std::sqrt((b - std::sqrt(b * b - 4 * a * c)) / (2 * a)),
               w2 = std::sqrt((b + std::sqrt(b * b - 4 * a * c)) / (2 * a));
  CHECK(L.state_names == std::vector<std::string>{"th1", "th2", "w1", "w2"});
  CHECK(L.cyclic.empty());
  // symbolic Jacobian, backward-stable QR eigenvalues of a 4 x 4 of norm ~30: 1e-12 relative
  require_spectrum(eig(L.A), {{0, -w1}, {0, w1}, {0, -w2}, {0, w2}}, 1e-12, w2);
  const auto modes = modes_of(L);
  REQUIRE(modes.size() == 2);
  for (const Mode& md : modes) {
    CHECK(md.kind == "undamped oscillation");
    CHECK(std::abs(md.zeta) < 1e-12);
  }
  std::string why;
  const auto f = second_order_form(L, *s.problem.model, &why);
  INFO(why);
  REQUIRE(f);
  CHECK(f->mass_from_kinetic_energy);
  // M from the Hessian of T (exact for a quadratic up to rounding), K from A: 1e-12 relative
  const double Ms[2][2] = {{M11, M12}, {M12, M22}}, Ks[2][2] = {{K11, 0}, {0, K22}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      CHECK(maggi::test::close(f->M(i, j), Ms[i][j], 1e-12, M11));
      CHECK(maggi::test::close(f->K(i, j), Ks[i][j], 1e-12, K11));
      CHECK(std::abs(f->C(i, j)) <= 1e-12 * K11);
    }
}

// Cartesian pendulum x^2 + y^2 = l^2, hanging: one mode, omega = sqrt(g/l); the holonomic row
// removes one coordinate (and, in the null space, one speed) so no spurious zero or infinite
// eigenvalue remains. y is solved by Newton from the guess -0.6.
TEST_CASE("Cartesian pendulum: one mode sqrt(g/l), constrained direction removed, in both formulations",
          "[linearize]") {
  const double l = 0.7, g = 9.81;
  const auto sc = write_scene("cartesian_pendulum", "models/cartesian_pendulum.yaml",
                              "parameters: {m: 2.0, l: 0.7, g: 9.81}\n"
                              "operating_point:\n  coordinates: {x: 0, y: -0.6}\n"
                              "  velocities: {\"x'\": 0, \"y'\": 0}\n  solve: [y]\n");
  for (const char* formulation : {"maggi", "null_space"}) {
    INFO(formulation);
    const auto s = setup(sc, "models/cartesian_pendulum.yaml", formulation);
    const LinearSystem L = linearized(s);
    CHECK(L.solved == std::vector<std::string>{"y"});
    CHECK(std::abs(L.point.x[1] + l) <= 1e-14);  // Newton to rounding: |f|/|df/dq| <= 16 eps
    REQUIRE(L.A.rows() == 2);                    // (x, speed): y (and y') eliminated
    CHECK(L.state_names.front() == "x");
    // maggi: symbolic; null space: long-double differences (~1e-15): 1e-11 relative
    require_spectrum(eig(L.A), {{0, -std::sqrt(g / l)}, {0, std::sqrt(g / l)}}, 1e-11, std::sqrt(g / l));
  }
  // Newton cannot solve for x at x = 0 (df/dx = 2x = 0): the error names the model's row
  const auto bad =
      write_scene("cartesian_pendulum_bad", "models/cartesian_pendulum.yaml",
                  "operating_point:\n  coordinates: {x: 0, y: -0.5}\n  speeds: {v: 0}\n  solve: [x]\n");
  const std::string err = linearize_errors(setup(bad, "models/cartesian_pendulum.yaml", "maggi"));
  CHECK_THAT(err, Catch::Contains("Newton on the holonomic constraints did not converge: row 'string'"));
  CHECK_THAT(err, Catch::Contains("cartesian_pendulum_bad.yaml:2:"));
  CHECK_THAT(err, Catch::Contains("hint:"));
}

// Rolling disk (A about a diameter, C about the axle, contact-point moments A + m r^2 and
// C + m r^2), upright rolling at spin Omega. To first order in the lean theta: the heading obeys
// A psi'' = C Omega theta' (the spin's angular momentum turned by the lean rate), so
// psi' = (C Omega / A) theta; about the contact line (A + m r^2) theta'' = m g r theta -
// (C + m r^2) Omega psi' (gravity against the gyroscopic and centripetal moments). Hence
// theta'' = lambda^2 theta with lambda^2 = (m g r - (C + m r^2) C Omega^2 / A) / (A + m r^2), and
// upright rolling is stable for Omega^2 > m g r A / (C (C + m r^2)) (g / (3 r) for the uniform
// disk; e.g. Bloch, "Nonholonomic Mechanics and Control", Sec. 1.4).
TEST_CASE("rolling disk: upright stability threshold on the spin rate, both sides, steady turns",
          "[linearize]") {
  const double m = 1.0, r = 0.5, g = 9.81, A = m * r * r / 4, C = m * r * r / 2;
  const double omega_c = std::sqrt(m * g * r * A / (C * (C + m * r * r)));
  const auto lambda2 = [&](double W) {
    return (m * g * r - (C + m * r * r) * C * W * W / A) / (A + m * r * r);
  };
  const std::string scene = source_path("models/scenes/linearize/rolling_disk_upright.yaml");
  auto s = setup(scene, "models/rolling_disk.yaml");
  {
    const LinearSystem L = linearized(s);
    CHECK(L.cyclic == std::vector<std::string>{"x", "y", "psi", "phi"});
    CHECK(L.state_names == std::vector<std::string>{"theta", "yaw_rate", "lean_rate", "spin_rate"});
  }
  // both sides: two zero eigenvalues (spin and the steady-turn family) and +-sqrt(lambda^2)
  for (const double W : {0.5 * omega_c, 2 * omega_c, 10.0}) {
    INFO("spin " << W);
    Setup t = s;
    t.problem.x0[7] = W;
    const LinearSystem L = linearized(t);
    const double l2 = lambda2(W);
    const cplx root = l2 > 0 ? cplx(std::sqrt(l2), 0) : cplx(0, std::sqrt(-l2));
    // symbolic Jacobian; the double zero is not defective here: 1e-10 of the largest |lambda|
    require_spectrum(eig(L.A), {0, 0, root, -root}, 1e-10, std::max(1.0, std::abs(root)));
    const auto modes = modes_of(L);
    if (l2 > 0)
      CHECK(modes.front().kind == "unstable real");  // most unstable first
    else
      CHECK(std::any_of(modes.begin(), modes.end(),
                        [](const Mode& md) { return md.kind == "undamped oscillation"; }));
    CHECK(std::none_of(modes.begin() + (l2 > 0), modes.end(),
                       [](const Mode& md) { return md.lambda.real() > 1e-9; }));
  }
  // the threshold from a sweep, by root finding (1e-12 relative in the spin)
  maggi::Diagnostics d;
  auto lin = Linearizer::make(s.scene, s.problem, d);
  REQUIRE(lin);
  auto sw = lin->sweep({"spin_rate", 0.0, 10.0, 101}, d);
  INFO(maggi::format(d));
  REQUIRE(sw);
  REQUIRE(sw->critical.size() == 1);
  CHECK(!sw->critical[0].becomes_unstable);
  // root of the z^2 coefficient of the characteristic polynomial (smooth through the double
  // zero): the bracket is closed to 1e-12 relative, and the coefficient is accurate to rounding
  INFO("critical " << sw->critical[0].value << " closed form " << omega_c);
  CHECK(std::abs(sw->critical[0].value - omega_c) <= 2e-12 * omega_c);
  // branches continuous: no jump larger than the sweep's own step between neighbours
  double worst = 0;
  for (std::size_t k = 1; k < sw->branches.size(); ++k)
    for (std::size_t b = 0; b < sw->branches[k].size(); ++b)
      worst = std::max(worst, std::abs(sw->branches[k][b] - sw->branches[k - 1][b]));
  CHECK(worst < 2.0);  // |d lambda / d Omega| <= ~2 away from the threshold's square-root point

  // Steady turns (item 5): lean theta and the radius R of the contact point's circle given,
  // x'^2 + y'^2 = (R psi')^2; yaw and spin rates solved. The steady-turn relation of O'Reilly
  // (1996, Eq. 4.5; the model file's comment): (C + m r^2) (phi' + psi' sin th) psi' cos th =
  // A psi'^2 sin th cos th - m g r sin th.
  for (const double th : {0.1, 0.3})
    for (const double R : {1.0, 2.0, 5.0}) {
      INFO("lean " << th << " radius " << R);
      const auto sc = write_scene("disk_turn", "models/rolling_disk.yaml",
                                  fmt::format("operating_point:\n  coordinates: {{theta: {}}}\n"
                                              "  speeds: {{yaw_rate: -1, lean_rate: 0, spin_rate: 5}}\n"
                                              "  free: [yaw_rate, spin_rate]\n"
                                              "  conditions: [\"x'^2 + y'^2 - ({}*psi')^2\"]\n",
                                              th, R));
      const LinearSystem L = linearized(setup(sc, "models/rolling_disk.yaml"));
      const double W = L.point.x[5], ph = L.point.x[7];
      const double lhs = (C + m * r * r) * (ph + W * std::sin(th)) * W * std::cos(th);
      const double rhs = A * W * W * std::sin(th) * std::cos(th) - m * g * r * std::sin(th);
      CHECK(std::abs(lhs - rhs) <= 1e-9 * m * g * r);  // the solver's tolerance 1e-9 x scale
      std::vector<double> qd(5);
      s.problem.model->f64.kinematics(0, L.point.x.data(), L.point.p.data(), L.point.u.data(), qd.data());
      CHECK(std::abs(std::hypot(qd[0], qd[1]) - R * std::abs(W)) <= 1e-9 * R * std::abs(W));
      CHECK(L.free == std::vector<std::string>{"yaw_rate", "spin_rate"});
    }
  // a point that is not steady is refused, located, with the residual
  const auto lean = write_scene("disk_not_steady", "models/rolling_disk.yaml",
                                "operating_point:\n  coordinates: {theta: 0.2}\n  speeds: {spin_rate: 5}\n");
  const std::string err = linearize_errors(setup(lean, "models/rolling_disk.yaml"));
  CHECK_THAT(err,
             Catch::Contains("disk_not_steady.yaml:2:1: error: the operating point is not a steady motion: "
                             "d(lean_rate)/dt = "));
  CHECK_THAT(err, Catch::Contains("hint: "));
}

// Chaplygin sleigh, straight motion v, w = 0: Papastavridis (85)-(86) without forces,
// m v' - m s w^2 = 0 and m s v w + I w' = 0 (I about the contact point), linearized at w = 0:
// v' = 0, w' = -(m s v / I) w: eigenvalues 0 and -m s v / I (stable for s v > 0).
TEST_CASE("Chaplygin sleigh: straight-motion eigenvalues for s > 0 and s < 0", "[linearize]") {
  for (const double s_ : {0.3, -0.3}) {
    INFO("s = " << s_);
    const double m = 1.5, I = 0.7, v = 2.0;
    const auto sc = write_scene("sled", "models/sled.yaml",
                                fmt::format("parameters: {{m: {}, I: {}, s: {}}}\n"
                                            "operating_point: {{speeds: {{v: {}, w: 0}}}}\n",
                                            m, I, s_, v));
    const LinearSystem L = linearized(setup(sc, "models/sled.yaml"));
    CHECK(L.cyclic == std::vector<std::string>{"x", "y", "phi"});
    require_spectrum(eig(L.A), {0, -m * s_ * v / I}, 1e-13, m * std::abs(s_) * v / I);
    const auto modes = modes_of(L);
    CHECK(modes.front().kind == (s_ > 0 ? "zero" : "unstable real"));
    // B = d(v', w')/d(X, Y, M) at phi = 0: v' = X/m, w' = M/I (the Y across the blade is a reaction)
    CHECK(maggi::test::close(L.B(0, 0), 1 / m, 1e-9, 1 / m));
    CHECK(maggi::test::close(L.B(1, 2), 1 / I, 1e-9, 1 / I));
    CHECK(std::abs(L.B(1, 1)) <= 1e-9);
  }
}

// Chaplygin's ball (centre = geometric centre, moments A, B, C) spinning at Omega about the
// vertical body axis 3. Angular momentum about the contact point, K = I w + m r^2 (w - (w.g) g)
// (g the upward vertical in body axes), is conserved in space: K' + w x K = 0, and g' = g x w.
// Linearizing at w = Omega e3, g = e3 (dg3 = 0): the dg terms cancel and
// (A + m r^2) dw1' = Omega (B - C) dw2, (B + m r^2) dw2' = Omega (C - A) dw1, dw3' = 0, and
// dg' = Omega (dg2, -dg1) + (-dw2, dw1). Eigenvalues: 0, +-i Omega, and +-lambda with
// lambda^2 = Omega^2 (B - C)(C - A) / ((A + m r^2)(B + m r^2)): real (unstable) iff C lies between
// A and B (the intermediate axis), imaginary (stable) for the largest or the smallest.
TEST_CASE("Chaplygin ball: spin about the largest and smallest axes stable, the intermediate unstable",
          "[linearize]") {
  const double m = 1.0, r = 0.5, D = m * r * r, W = 4.0;
  struct Case {
    double A, B, C;
    bool unstable;
  };
  for (const Case c :
       {Case{0.06, 0.08, 0.10, false}, Case{0.08, 0.10, 0.06, false}, Case{0.06, 0.10, 0.08, true}}) {
    INFO("A B C = " << c.A << " " << c.B << " " << c.C);
    const auto sc = write_scene("ball", "models/chaplygin_ball.yaml",
                                fmt::format("parameters: {{m: {}, r: {}, A: {}, B: {}, C: {}}}\n"
                                            "operating_point: {{speeds: {{yaw_rate: {}}}}}\n",
                                            m, r, c.A, c.B, c.C, W));
    const LinearSystem L = linearized(setup(sc, "models/chaplygin_ball.yaml"));
    CHECK(L.cyclic == std::vector<std::string>{"x", "y", "psi"});
    const double l2 = W * W * (c.B - c.C) * (c.C - c.A) / ((c.A + D) * (c.B + D));
    const cplx lam = l2 > 0 ? cplx(std::sqrt(l2), 0) : cplx(0, std::sqrt(-l2));
    // symbolic Jacobian; all eigenvalues simple: 1e-10 of Omega
    require_spectrum(eig(L.A), {0, {0, W}, {0, -W}, lam, -lam}, 1e-10, W);
    const auto modes = modes_of(L);
    CHECK((modes.front().kind == "unstable real") == c.unstable);
    if (c.unstable) CHECK(maggi::test::close(modes.front().lambda.real(), std::sqrt(l2), 1e-10, W));
  }
}

// The same motion in other formulations: the eigenvalues of the minimal system do not depend on
// the state's layout (maggi's quasi-velocities, Hadamard's independent q', the null space's q'
// with the constraint rows removed by the tangent-space basis). The cyclic coordinates are named
// so the reduced dimension is the same in each (the null space keeps the heading the maggi
// layout drops on its own).
TEST_CASE("linearization is independent of the formulation", "[linearize]") {
  SECTION("sleigh: maggi, hadamard (sled_dependent), null space") {
    // heading 0.3, moving along the blade: y' = tan(phi) x' keeps the constraint
    const double yd = 1.2 * std::tan(0.3);
    const std::string exact =
        "operating_point:\n  coordinates: {x: 0, y: 0, phi: 0.3}\n"
        "  velocities: {\"x'\": 1.2, \"y'\": " +
        fmt::format("{:.17g}", yd) + ", \"phi'\": 0}\n  cyclic: [x, y]\n";
    std::vector<std::vector<cplx>> spectra;
    for (const auto& [model, formulation] :
         std::vector<std::pair<std::string, std::string>>{{"models/sled.yaml", "maggi"},
                                                          {"models/sled_dependent.yaml", "maggi"},
                                                          {"models/sled.yaml", "null_space"}}) {
      INFO(model << " " << formulation);
      const auto sc = write_scene("sled_formulation", model, exact);
      const LinearSystem L = linearized(setup(sc, model, formulation));
      REQUIRE(L.A.rows() == 3);
      spectra.push_back(eig(L.A));
    }
    for (std::size_t k = 1; k < spectra.size(); ++k) require_spectrum(spectra[k], spectra[0], 1e-10, 1.0);
  }
  SECTION("rolling disk upright: maggi vs null space") {
    const auto sc =
        write_scene("disk_formulation", "models/rolling_disk.yaml",
                    "operating_point:\n  coordinates: {theta: 0}\n"
                    "  velocities: {\"psi'\": 0, \"theta'\": 0, \"phi'\": 7}\n  cyclic: [x, y, phi]\n");
    const LinearSystem a = linearized(setup(sc, "models/rolling_disk.yaml", "maggi"));
    const LinearSystem b = linearized(setup(sc, "models/rolling_disk.yaml", "null_space"));
    REQUIRE(a.A.rows() == 5);
    REQUIRE(b.A.rows() == 5);
    CHECK(b.eliminated == std::vector<std::string>{"x_dot", "y_dot"});
    // the oscillation pair to 1e-10 (null space: long-double differences, ~1e-15); the zeros are
    // a Jordan block here (psi' integrates into psi), whose computed eigenvalues scatter like
    // sqrt(rounding): compared as a count below 1e-6 instead
    const auto ea = eig(a.A), eb = eig(b.A);
    std::vector<cplx> za, zb, pa, pb;
    for (const cplx& z : ea) (std::abs(z) < 1e-6 ? za : pa).push_back(z);
    for (const cplx& z : eb) (std::abs(z) < 1e-6 ? zb : pb).push_back(z);
    CHECK(za.size() == zb.size());
    require_spectrum(pb, pa, 1e-10, 10.0);
  }
}

TEST_CASE("linearize refuses a Jacobian with NaN, and the command writes the sweep", "[linearize]") {
  // I = 0 with s = 0: the sleigh's reduced mass matrix is singular, rhs gives NaN
  const auto sc = write_scene("sled_nan", "models/sled.yaml",
                              "parameters: {I: 0, s: 0}\noperating_point: {speeds: {v: 1, w: 0}}\n");
  const std::string err = linearize_errors(setup(sc, "models/sled.yaml"));
  CHECK_THAT(err, Catch::Contains("not finite at the operating point"));
  CHECK_THAT(err, Catch::Contains("no eigenvalues reported"));

  const fs::path csv = scene_dir() / "disk.csv", svg = scene_dir() / "disk.svg";
  fs::remove(csv), fs::remove(svg);
  CHECK(run({"linearize", source_path("models/scenes/linearize/rolling_disk_upright.yaml"), "--sweep",
             "spin_rate=1:4:31", "-o", csv.string(), "--plot", svg.string(), "-q"}) == 0);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  CHECK(header == "spin_rate,re_1,im_1,re_2,im_2,re_3,im_3,re_4,im_4");
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  CHECK(rows == 31);
  std::ifstream sv(svg);
  std::string first;
  std::getline(sv, first);
  CHECK(first.rfind("<svg", 0) == 0);
  CHECK(run({"linearize", source_path("models/scenes/linearize/rolling_disk_upright.yaml"), "--sweep",
             "spin_rate=1:4"}) == 2);
  CHECK(run({"linearize", source_path("models/scenes/linearize/sled_straight.yaml"), "--sweep",
             "nonesuch=0:1:3"}) == 1);
}

TEST_CASE("every shipped linearize scene runs through the command", "[linearize]") {
  for (const auto& e : fs::directory_iterator(source_path("models/scenes/linearize"))) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path().string());
    CHECK(run({"linearize", e.path().string(), "-q", "--second-order"}) == 0);
  }
}

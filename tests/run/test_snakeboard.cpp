// Issue 16, item 5: the snakeboard (models/snakeboard.yaml, written with frames, points, joints and
// wheels), compiled, against the Routh-Voss equations written here by hand; against the same
// system in expanded scalars (models/snakeboard_scalar.yaml; their operation counts are compared by
// tests/cli/frames_ops.sh) and with T written by hand (tests/run/fixtures/snakeboard_lagrangian.yaml);
// and along trajectories: with no inputs its energy, the rotor's absolute rate and the steering
// rate are conserved and the knife-edge rows hold to rounding; the serpentine scene
// (models/scenes/snakeboard_serpentine.yaml) moves it forward by its gait.
#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "run/integrate.hpp"
#include "run/report.hpp"
#include "support.hpp"

using namespace maggi::run;
using namespace maggi::run::test;

namespace {

constexpr const char* kFrames = "models/snakeboard.yaml";
constexpr const char* kScalar = "models/snakeboard_scalar.yaml";
constexpr const char* kLagrangian = "tests/run/fixtures/snakeboard_lagrangian.yaml";

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

struct Parameters {
  double mb, Jb, mr, Jr, mw, Jw, lf, lb;
};

Parameters parameters_of(const CompiledModel& m, const std::vector<double>& p) {
  auto at = [&](const char* name) {
    const int i = m.index_of_parameter(name);
    REQUIRE(i >= 0);
    return p[std::size_t(i)];
  };
  return {at("mb"), at("Jb"), at("mr"), at("Jr"), at("mw"), at("Jw"), at("lf"), at("lb")};
}

// The snakeboard by Routh-Voss, independent of maggi-gen. q = (x, y, theta, psi, phi): G = (x, y)
// the board's centre, theta its heading, psi the rotor against the board, phi the front truck's
// steering angle (the back truck's is -phi). The axles are at Pf = G + lf e_B, Pb = G - lb e_B
// (e_B = (cos theta, sin theta)); the trucks head along theta + phi and theta - phi.
//   T = (mb + mr)/2 |G'|^2 + Jb/2 theta'^2 + Jr/2 (theta' + psi')^2
//       + mw/2 (|Pf'|^2 + |Pb'|^2) + Jw/2 ((theta' + phi')^2 + (theta' - phi')^2),
//   Pf' = (x' - lf s theta', y' + lf c theta'),  Pb' = (x' + lb s theta', y' - lb c theta'),
// so with D = lf - lb: M_xx = M_yy = mb + mr + 2 mw, M_x,theta = -mw D sin(theta),
// M_y,theta = mw D cos(theta), M_theta,theta = Jb + Jr + 2 Jw + mw (lf^2 + lb^2),
// M_theta,psi = M_psi,psi = Jr, M_phi,phi = 2 Jw (the trucks' theta' phi' terms cancel), and only
// M_x,theta and M_y,theta depend on q: h = M' q' - dT/dq = (-mw D cos(theta), -mw D sin(theta), 0,
// 0, 0) theta'^2. Q = (0, 0, 0, tau_r, 2 tau_s): tau_r on the rotor and -tau_r on the board do work
// tau_r psi'; tau_s and -tau_s on the trucks do tau_s phi' - tau_s (-phi').
// Knife edges: the axle's velocity across its truck vanishes,
//   a_f q' = -sin(theta + phi) x' + cos(theta + phi) y' + lf cos(phi) theta' = 0,
//   a_b q' = -sin(theta - phi) x' + cos(theta - phi) y' - lb cos(phi) theta' = 0,
// and their derivatives a q'' + gamma = 0 with
//   gamma_f = -(theta' + phi') (cos(theta + phi) x' + sin(theta + phi) y') - lf sin(phi) phi' theta',
//   gamma_b = -(theta' - phi') (cos(theta - phi) x' + sin(theta - phi) y') + lb sin(phi) phi' theta'.
// M q'' + h = Q + a^T lambda, a q'' = -gamma: the saddle-point system, solved by Eigen.
struct HandSolution {
  Vec5 qd, qdd;
  Eigen::Vector2d lambda;
  Eigen::Matrix<double, 2, 5> a;
  double T;
  std::vector<double> xdot;  // in the header's state layout: [q', v', w_r', w_s']
};

HandSolution routh_voss(const Parameters& P, const double* x, double tau_r, double tau_s) {
  const double th = x[2], ph = x[4], v = x[5], w_r = x[6], w_s = x[7];
  const double c = std::cos(th), s = std::sin(th), cf = std::cos(th + ph), sf = std::sin(th + ph),
               cb = std::cos(th - ph), sb = std::sin(th - ph);
  HandSolution h;
  h.a << -sf, cf, P.lf * std::cos(ph), 0, 0,  //
      -sb, cb, -P.lb * std::cos(ph), 0, 0;
  // q' from the rows and the model's speeds v = cos(theta) x' + sin(theta) y', w_r = psi', w_s = phi'
  Mat5 K;
  K << h.a, Eigen::Matrix<double, 3, 5>::Zero();
  K.row(2) << c, s, 0, 0, 0;
  K(3, 3) = 1;
  K(4, 4) = 1;
  h.qd = K.fullPivLu().solve((Vec5() << 0, 0, v, w_r, w_s).finished());
  const double xd = h.qd[0], yd = h.qd[1], thd = h.qd[2], phd = h.qd[4];

  const double D = P.lf - P.lb, mt = P.mb + P.mr + 2 * P.mw;
  Mat5 M = Mat5::Zero();
  M(0, 0) = M(1, 1) = mt;
  M(0, 2) = M(2, 0) = -P.mw * D * s;
  M(1, 2) = M(2, 1) = P.mw * D * c;
  M(2, 2) = P.Jb + P.Jr + 2 * P.Jw + P.mw * (P.lf * P.lf + P.lb * P.lb);
  M(2, 3) = M(3, 2) = M(3, 3) = P.Jr;
  M(4, 4) = 2 * P.Jw;
  const Vec5 hq = (Vec5() << -P.mw * D * c, -P.mw * D * s, 0, 0, 0).finished() * thd * thd;
  const Vec5 Q = (Vec5() << 0, 0, 0, tau_r, 2 * tau_s).finished();
  const Eigen::Vector2d gamma(-(thd + phd) * (cf * xd + sf * yd) - P.lf * std::sin(ph) * phd * thd,
                              -(thd - phd) * (cb * xd + sb * yd) + P.lb * std::sin(ph) * phd * thd);
  Eigen::Matrix<double, 7, 7> S = Eigen::Matrix<double, 7, 7>::Zero();
  S.topLeftCorner<5, 5>() = M;
  S.topRightCorner<5, 2>() = -h.a.transpose();
  S.bottomLeftCorner<2, 5>() = h.a;
  Eigen::Matrix<double, 7, 1> rhs;
  rhs << Q - hq, -gamma;
  const Eigen::Matrix<double, 7, 1> z = S.fullPivLu().solve(rhs);
  h.qdd = z.head<5>();
  h.lambda = z.tail<2>();
  h.T = 0.5 * h.qd.dot(M * h.qd);
  // v' = d/dt (cos(theta) x' + sin(theta) y')
  const double vd = c * h.qdd[0] + s * h.qdd[1] + thd * (-s * xd + c * yd);
  h.xdot = {h.qd[0], h.qd[1], h.qd[2], h.qd[3], h.qd[4], vd, h.qdd[3], h.qdd[4]};
  return h;
}

std::vector<double> random_state(std::mt19937& gen) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), u(-1, 1);
  // phi within 1.3 of 0: the rows lose rank at cos(phi) = 0 (both trucks across the board)
  return {3 * u(gen), 3 * u(gen), angle(gen), angle(gen), 1.3 * u(gen), 2 * u(gen), 5 * u(gen), 2 * u(gen)};
}

Problem problem(std::shared_ptr<const CompiledModel> m, std::vector<double> x0, double t_end, double dt) {
  Problem pb;
  pb.model = m;
  pb.p = m->default_parameters;
  pb.u = std::vector<double>(std::size_t(m->n_inputs), 0.0);
  pb.x0 = std::move(x0);
  const int steps = int(std::lround(t_end / dt));
  for (int k = 0; k <= steps; ++k) pb.times.push_back(k * dt);
  return pb;
}

}  // namespace

TEST_CASE("snakeboard: rhs and reactions against Routh-Voss written by hand", "[snakeboard]") {
  const auto S = emitted_model(kFrames);
  REQUIRE(S->state_names == std::vector<std::string>{"x", "y", "theta", "psi", "phi", "v", "w_r", "w_s"});
  REQUIRE(S->input_names == std::vector<std::string>{"tau_r", "tau_s"});
  REQUIRE(S->reaction_names == std::vector<std::string>{"lambda_front_slip", "lambda_back_slip"});
  CHECK(S->n_holonomic == 0);  // the board rides at the wheel radius: no contact-height row
  std::mt19937 gen(1994);
  std::uniform_real_distribution<double> u(-1, 1), scale(0.5, 1.5);
  double worst_rhs = 0, worst_lambda = 0, worst_T = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<double> x = random_state(gen);
    // each parameter scaled on its own: lf != lb too, so the board's mass centre terms (D != 0)
    // and the front/back asymmetry of the rows are exercised
    std::vector<double> p(S->default_parameters);
    for (double& v : p) v *= scale(gen);
    const std::vector<double> in{2 * u(gen), 0.2 * u(gen)};
    const HandSolution h = routh_voss(parameters_of(*S, p), x.data(), in[0], in[1]);
    std::vector<double> f(8), lam(2);
    S->f64.rhs(0, x.data(), p.data(), in.data(), f.data());
    S->f64.reactions(0, x.data(), p.data(), in.data(), lam.data());
    const double T = S->f64.kinetic_energy(0, x.data(), p.data(), in.data());
    double size = 0, lsize = 0;
    for (double v : h.xdot) size = std::max(size, std::abs(v));
    for (double v : h.lambda) lsize = std::max(lsize, std::abs(v));
    for (int i = 0; i < 8; ++i) {
      INFO("trial " << trial << " " << S->state_names[i] << ": maggi-gen " << f[i] << ", Routh-Voss "
                    << h.xdot[i]);
      worst_rhs = std::max(worst_rhs, std::abs(f[i] - h.xdot[i]) / (1 + size));
      // Two solves of the same equations (maggi-gen: its completion's 3 x 3 system after
      // symbolic elimination; here a 5 x 5 and a 7 x 7 LU in double) with |phi| <= 1.3, so the
      // rows' conditioning is bounded by 1/cos(1.3) ~ 4 and the saddle point's by the mass ratios
      // (~1e3 with Jw/mb ~ 1e-3): roundings of 1e-16 amplified by that stay below 1e-13 (measured
      // 2.5e-15, printed below); 1e-12 x (1 + |rhs|) leaves that margin, and a wrong term is O(1).
      CHECK(std::abs(f[i] - h.xdot[i]) <= 1e-12 * (1 + size));
    }
    for (int k = 0; k < 2; ++k) {
      INFO("trial " << trial << " " << S->reaction_names[k] << ": maggi-gen " << lam[k] << ", Routh-Voss "
                    << h.lambda[k]);
      worst_lambda = std::max(worst_lambda, std::abs(lam[k] - h.lambda[k]) / (1 + lsize));
      // the multipliers of the same rows (M q'' = Q - h + a^T lambda, the header's convention), the
      // same solves: the same bound (measured 8.1e-15)
      CHECK(std::abs(lam[k] - h.lambda[k]) <= 1e-12 * (1 + lsize));
    }
    worst_T = std::max(worst_T, std::abs(T - h.T) / (1 + h.T));
    CHECK(std::abs(T - h.T) <= 1e-13 * (1 + h.T));  // a sum of a few products: rounding level
  }
  WARN("snakeboard vs Routh-Voss over 200 states: largest |diff| / (1 + |x'|) "
       << worst_rhs << ", reactions " << worst_lambda << ", T " << worst_T);
}

TEST_CASE("snakeboard in expanded scalars and from a hand-written T: the same rhs at random states",
          "[snakeboard]") {
  const auto F = emitted_model(kFrames);
  // kScalar: bodies with positions in the space axes and `rolling:` rows; kLagrangian: T and the
  // two velocity rows written out (the Routh-Voss above as a model file)
  for (const char* other : {kScalar, kLagrangian}) {
    INFO(other);
    const auto S = emitted_model(other);
    REQUIRE(F->state_names == S->state_names);
    REQUIRE(F->parameter_names == S->parameter_names);
    REQUIRE(F->input_names == S->input_names);
    REQUIRE(F->reaction_names == S->reaction_names);
    std::mt19937 gen(1616);
    std::uniform_real_distribution<double> u(-1, 1), scale(0.5, 1.5);
    double worst = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const std::vector<double> x = random_state(gen);
      std::vector<double> p(F->default_parameters);
      for (double& v : p) v *= scale(gen);
      const std::vector<double> in{2 * u(gen), 0.2 * u(gen)};
      std::vector<double> a(8), b(8);
      F->f64.rhs(0, x.data(), p.data(), in.data(), a.data());
      S->f64.rhs(0, x.data(), p.data(), in.data(), b.data());
      double size = 0;
      for (double v : b) size = std::max(size, std::abs(v));
      for (int i = 0; i < 8; ++i) {
        INFO("trial " << trial << " " << F->state_names[i] << ": frames " << a[i] << ", other " << b[i]);
        worst = std::max(worst, std::abs(a[i] - b[i]) / (1 + size));
        // The same equations, differently ordered arithmetic (rotations as products or sums of
        // angles, the axles' directions from the truck frames, T from the bodies or as written):
        // a few roundings amplified by the bounded conditioning of the 3 x 3 solve (|phi| <= 1.3);
        // the bound for a model written two ways
        CHECK(std::abs(a[i] - b[i]) <= 1e-13 * (1 + size));
      }
    }
    WARN("snakeboard: largest |difference| / (1 + |rhs|) frames vs " << other << " over 200 states "
                                                                     << worst);
  }
  // The operation counts (frames no more than scalars) are checked by the ctest entry
  // cli_frames_ops (tests/cli/frames_ops.sh): CSE's counts depend on GiNaC's term order, which
  // varies with the process's address layout and the symbols created before (+-2 operations
  // between runs of this executable), and is fixed only in a fresh maggi-gen process.
}

TEST_CASE("snakeboard without inputs: energy, rotor and steering rates conserved, rows at rounding",
          "[snakeboard]") {
  const auto S = emitted_model(kFrames);
  const Parameters P = parameters_of(*S, S->default_parameters);
  // Steering from phi = -0.8 at 0.08 rad/s through phi = 0 (the trucks parallel: the board runs
  // straight) to 0.8 at t = 20, with the rotor spinning: the board curves one way and then the
  // other, and the rotor's reaction on the board turns it against its own rows.
  const Problem pb = problem(S, {0, 0, 0.3, 0, -0.8, 0.5, 3.0, 0.08}, 20, 0.05);
  RunSettings rs;
  rs.method = Method::dopri5;
  rs.rtol = 1e-12;
  rs.atol = 1e-14;
  Trajectory<double> tr;
  const RunStats st = integrate(pb, rs, tr);
  const std::vector<double> E = energies(pb, tr);
  const double E0 = E.front();
  const std::vector<double> zero_u{0, 0};
  auto rotor_rate = [&](const double* x) {  // theta' + psi' = q'_theta + w_r
    std::vector<double> qd(5);
    S->f64.kinematics(0, x, pb.p.data(), zero_u.data(), qd.data());
    return qd[2] + x[6];
  };
  const double rotor0 = rotor_rate(tr.row(0)), steer0 = tr.row(0)[7];
  double dE = 0, drotor = 0, dsteer = 0, rows = 0, turn_min = 0, turn_max = 0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const double* x = tr.row(k);
    dE = std::max(dE, std::abs(E[k] - E0) / E0);
    drotor = std::max(drotor, std::abs(rotor_rate(x) - rotor0) / std::abs(rotor0));
    dsteer = std::max(dsteer, std::abs(x[7] - steer0) / std::abs(steer0));
    // the knife-edge rows of the hand derivation at the header's q' (not the header's residuals)
    const HandSolution h = routh_voss(P, x, 0, 0);
    std::vector<double> qd(5);
    S->f64.kinematics(0, x, pb.p.data(), zero_u.data(), qd.data());
    const Eigen::Vector2d r = h.a * Eigen::Map<const Vec5>(qd.data());
    rows = std::max(rows, r.cwiseAbs().maxCoeff() / (1 + Eigen::Map<const Vec5>(qd.data()).norm()));
    turn_min = std::min(turn_min, qd[2]);
    turn_max = std::max(turn_max, qd[2]);
  }
  const ResidualMaxima res = residual_maxima(pb, tr);
  INFO(st.steps << " steps; relative drift: energy " << dE << ", rotor rate " << drotor << ", steering rate "
                << dsteer << "; knife-edge rows (hand) " << rows << ", header's residuals " << res.velocity
                << "; theta' from " << turn_min << " to " << turn_max);
  // it turns both ways (the motion is not a trivial one)
  CHECK(turn_min < -0.05);
  CHECK(turn_max > 0.05);
  // dopri5 at rtol 1e-12 (atol 1e-14) over 20 time units, 557 steps: a local error below 1e-12
  // relative per step, which mostly cancels for a smooth conservative motion (measured drift
  // 8.4e-15 in energy, 1.8e-14 in the rotor rate); 1e-10 is the budget of 100 steps' full local
  // errors, and a wrong term of T, of Q or of a row gives an O(1) drift.
  CHECK(dE < 1e-10);
  // J_r (theta' + psi')' = tau_r = 0 and 2 Jw phi'' = 2 tau_s = 0 exactly (nothing else acts on
  // the rotor about its axis, and phi enters neither the rows nor M): the same budget (the
  // steering rate's w_s' is exactly 0, so it does not move at all)
  CHECK(drotor < 1e-10);
  CHECK(dsteer < 1e-10);
  // q' = kinematics(x) solves the rows at every state: rounding, whatever the integrator does
  // (measured 7.9e-17 relative by the hand rows, 1.7e-16 by the header's residuals)
  CHECK(rows < 1e-14);
  CHECK(res.velocity < 1e-14);
}

TEST_CASE("snakeboard_serpentine: the drive gait snakes the board forward, steering and rotor exact",
          "[snakeboard]") {
  const auto S = emitted_model(kFrames);
  Scene sc;
  const Problem pb = bound_scene("models/scenes/snakeboard_serpentine.yaml", S, &sc);
  Trajectory<double> tr;
  const RunStats st = integrate(pb, RunSettings::from(sc), tr);
  double dphi = 0, drotor = 0, theta_min = 0, theta_max = 0, y_max = 0;
  int heading_swings = 0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const double t = tr.t[k], *x = tr.row(k);
    // the gait the scene's torques prescribe (see the scene): phi = 0.5 sin(2t), theta + psi = sin(2t)
    dphi = std::max(dphi, std::abs(x[4] - 0.5 * std::sin(2 * t)));
    drotor = std::max(drotor, std::abs(x[2] + x[3] - std::sin(2 * t)));
    theta_min = std::min(theta_min, x[2]);
    theta_max = std::max(theta_max, x[2]);
    y_max = std::max(y_max, std::abs(x[1]));
    if (k > 0 && (tr.row(k - 1)[2] < 0) != (x[2] < 0)) ++heading_swings;
  }
  const double* end = tr.row(tr.t.size() - 1);
  const ResidualMaxima res = residual_maxima(pb, tr);
  INFO(st.steps << " steps; |phi - 0.5 sin 2t| " << dphi << ", |theta + psi - sin 2t| " << drotor
                << "; x(end) " << end[0] << ", max |y| " << y_max << ", theta in [" << theta_min << ", "
                << theta_max << "], " << heading_swings << " heading sign changes; velocity residual "
                << res.velocity);
  // dopri5 at the scene's rtol 1e-10 on motions of amplitude ~1, 1051 steps: global errors up to
  // ~1e-9 (measured 8.5e-12 and 2.2e-11); 1e-7 leaves that margin, and a wrong generalized force
  // or inertia gives O(0.1)
  CHECK(dphi < 1e-7);
  CHECK(drotor < 1e-7);
  // The serpentine: forward along x (measured 8.0 m in 20 s from rest), the heading swinging both
  // ways every half period of the gait (pi/2: 12 sign changes in 20 s, theta in [-0.70, 0.65]),
  // the path staying near the x axis (max |y| 0.29). Without the rows' coupling (or with the rotor's reaction
  // on the board missing) the board would not move at all.
  CHECK(end[0] > 5);
  CHECK(y_max < 0.2 * end[0]);
  CHECK(theta_min < -0.3);
  CHECK(theta_max > 0.3);
  CHECK(heading_swings >= 8);
  CHECK(res.velocity < 1e-13);  // q' from the speeds: the rows hold to rounding
}

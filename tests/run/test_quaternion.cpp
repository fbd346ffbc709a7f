// Issue 16, items 4 and 5 (the rolling ball): quaternion orientation, compiled and simulated.
//  - A torque-free rigid body with unequal moments written twice (models/rigid_body_quaternion.yaml,
//    models/rigid_body_euler.yaml, 3-1-3 angles): away from gimbal lock both give the same body
//    angular velocity and rotation matrix along a trajectory; through theta = 0, where the angles
//    are singular, the quaternion model stays finite and conserves energy and the spatial angular
//    momentum; the unit norm is a holonomic row that free drift, Baumgarte and the projection treat
//    as any other.
//  - Chaplygin's ball in quaternions (models/rolling_ball_quaternion.yaml) against Newton-Euler
//    written here (the angular momentum about the contact point), against chaplygin_ball.yaml (the
//    same system in Z-Y-X angles) at matched states, and along models/scenes/rolling_ball_tumble.yaml,
//    which starts in chaplygin_ball's gimbal lock.
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "run/integrate.hpp"
#include "run/report.hpp"
#include "support.hpp"
#include "support/tolerance.hpp"

using namespace maggi::run;
using namespace maggi::run::test;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

constexpr const char* kQuat = "models/rigid_body_quaternion.yaml";
constexpr const char* kEuler = "models/rigid_body_euler.yaml";
constexpr const char* kBall = "models/rolling_ball_quaternion.yaml";
constexpr const char* kChaplygin = "models/chaplygin_ball.yaml";

double parameter(const CompiledModel& m, const char* name) {
  const int i = m.index_of_parameter(name);
  REQUIRE(i >= 0);
  return m.default_parameters[std::size_t(i)];
}

std::vector<double> rhs(const CompiledModel& m, const std::vector<double>& x) {
  std::vector<double> out(std::size_t(m.n_state));
  std::vector<double> u(std::size_t(m.n_inputs), 0.0);
  m.f64.rhs(0.0, x.data(), m.default_parameters.data(), u.data(), out.data());
  return out;
}

Quaterniond quat(const double* e) {
  return Quaterniond(e[0], e[1], e[2], e[3]);
}

// R = Rz(psi) Rx(theta) Rz(phi), the 3-1-3 angles of rigid_body_euler.yaml
Quaterniond euler313(double psi, double theta, double phi) {
  return Quaterniond(Eigen::AngleAxisd(psi, Vector3d::UnitZ()) * Eigen::AngleAxisd(theta, Vector3d::UnitX()) *
                     Eigen::AngleAxisd(phi, Vector3d::UnitZ()));
}
// R = Rz(psi) Ry(theta) Rx(phi), chaplygin_ball.yaml's
Quaterniond zyx(double psi, double theta, double phi) {
  return Quaterniond(Eigen::AngleAxisd(psi, Vector3d::UnitZ()) * Eigen::AngleAxisd(theta, Vector3d::UnitY()) *
                     Eigen::AngleAxisd(phi, Vector3d::UnitX()));
}

Problem problem(std::shared_ptr<const CompiledModel> m, std::vector<double> x0, double t_end, double dt) {
  Problem pb;
  pb.model = m;
  pb.p = m->default_parameters;
  pb.u = m->default_inputs;
  pb.x0 = std::move(x0);
  const int steps = int(std::lround(t_end / dt));
  for (int k = 0; k <= steps; ++k) pb.times.push_back(k * dt);
  return pb;
}

RunSettings tight(Stabilization s = Stabilization::none, double rtol = 1e-12) {
  RunSettings rs;
  rs.method = Method::dopri5;
  rs.rtol = rtol;
  rs.atol = rtol * 1e-2;
  rs.stabilization = s;
  return rs;
}

// Invariants of a torque-free body about its fixed mass centre: T = w.Jw/2 and L = R J w (space axes).
struct FreeBodyInvariants {
  double energy;
  Vector3d momentum;
};
FreeBodyInvariants free_body(const Matrix3d& R, const Vector3d& wb, const Vector3d& J) {
  const Vector3d Jw = J.cwiseProduct(wb);
  return {wb.dot(Jw) / 2, R * Jw};
}

// Chaplygin's ball by Newton-Euler, independent of maggi-gen: the angular momentum about the
// contact point, K = J w + m r^2 (w - (w.g) g) = M w in body axes (g = R^T e_z the vertical in body
// axes), is constant in space (gravity and the contact force act through the contact point, which
// moves with the centre: dK_P/dt = -v_P x m v_G = 0), so K' + w x K = 0 in body axes; with
// g' = g x w (and (g x w).w = 0): M w' = -w x M w + m r^2 (w.g) (g x w).
Vector3d newton_euler_ball(const Vector3d& J, double m, double r, const Vector3d& g, const Vector3d& w) {
  const Matrix3d M = Matrix3d(J.asDiagonal()) + m * r * r * (Matrix3d::Identity() - g * g.transpose());
  const Vector3d rhs = -w.cross(M * w) + m * r * r * w.dot(g) * g.cross(w);
  return M.lu().solve(rhs);
}

struct BallInvariants {
  double energy;  // T = w.M w/2 (rotation about G plus m v^2/2 with v = r w x e_z)
  Vector3d K;     // the angular momentum about the contact point, space axes
};
BallInvariants ball(const Matrix3d& R, const Vector3d& wb, const Vector3d& J, double m, double r) {
  const Vector3d g = R.transpose() * Vector3d::UnitZ();
  const Matrix3d M = Matrix3d(J.asDiagonal()) + m * r * r * (Matrix3d::Identity() - g * g.transpose());
  return {wb.dot(M * wb) / 2, R * (M * wb)};
}

}  // namespace

TEST_CASE("free rigid body: quaternion and 3-1-3 angles agree along a trajectory away from gimbal lock",
          "[quaternion]") {
  const auto Q = emitted_model(kQuat);
  const auto E = emitted_model(kEuler);
  REQUIRE(Q->state_names == std::vector<std::string>{"e0", "e1", "e2", "e3", "w1", "w2", "w3"});
  REQUIRE(E->state_names == std::vector<std::string>{"psi", "theta", "phi", "w1", "w2", "w3"});
  CHECK(Q->n_pivots == 0);  // the quaternion completion divides by nothing
  CHECK(E->n_pivots == 1);  // the angles' by sin(theta)
  CHECK(Q->reaction_names == std::vector<std::string>{"lambda_body_norm"});
  // Spinning mostly about the axis of the largest moment C (stable), tilted by theta = 1 from the
  // space z axis: the body's z axis cones about the fixed angular momentum and theta stays far from
  // 0 and pi (checked below), where the angles would fail.
  const double psi = 0.3, theta = 1.0, phi = 0.5;
  const Vector3d w0(0.3, 0.4, 2.0);
  const Quaterniond e0 = euler313(psi, theta, phi);
  Trajectory<double> tq, te;
  integrate(problem(Q, {e0.w(), e0.x(), e0.y(), e0.z(), w0[0], w0[1], w0[2]}, 20, 0.05), tight(), tq);
  integrate(problem(E, {psi, theta, phi, w0[0], w0[1], w0[2]}, 20, 0.05), tight(), te);
  REQUIRE(tq.t.size() == te.t.size());
  double dw = 0, dR = 0, min_sin = 1;
  for (std::size_t k = 0; k < tq.t.size(); ++k) {
    const double *xq = tq.row(k), *xe = te.row(k);
    for (int i = 0; i < 3; ++i) dw = std::max(dw, std::abs(xq[4 + i] - xe[3 + i]));
    const Matrix3d Rq = quat(xq).toRotationMatrix();  // |e| = 1 to ~1e-12 (the drift test below)
    const Matrix3d Re = euler313(xe[0], xe[1], xe[2]).toRotationMatrix();
    dR = std::max(dR, (Rq - Re).cwiseAbs().maxCoeff());
    min_sin = std::min(min_sin, std::abs(std::sin(xe[1])));
  }
  INFO("max |w_quat - w_euler| " << dw << ", max |R_quat - R_euler| " << dR << ", min |sin(theta)| "
                                 << min_sin);
  REQUIRE(min_sin > 0.5);  // away from gimbal lock throughout
  // Two independent integrations at rtol 1e-12 of a motion with |w| ~ 2 over 20 time units (~6
  // turns): each has a global error of order 1e-13..1e-12 (errors grow linearly, the motion is
  // integrable; measured 2.7e-13 for w, 9.1e-13 for R); 1e-10 leaves two orders of margin for
  // other compilers, and a wrong convention (a transposed G, a sign) would give O(1).
  CHECK(dw < 1e-10);
  CHECK(dR < 1e-10);
}

TEST_CASE("free rigid body through theta = 0: the angles fail, the quaternion stays finite and conservative",
          "[quaternion]") {
  const auto Q = emitted_model(kQuat);
  const auto E = emitted_model(kEuler);
  const Vector3d J(parameter(*Q, "A"), parameter(*Q, "B"), parameter(*Q, "C"));
  // At e = (1, 0, 0, 0) the body axes are the space axes: 3-1-3 theta = 0, psi and phi turn about
  // the same axis and the angle rates are not determined by w (psi' = (w1 sin phi + w2 cos phi) / sin theta).
  {
    std::vector<double> xe{0.0, 0.0, 0.0, 2.0, 0.05, 0.05}, qd(3), piv(std::size_t(E->n_pivots));
    std::vector<double> u;
    E->f64.kinematics(0.0, xe.data(), E->default_parameters.data(), u.data(), qd.data());
    E->f64.pivots(0.0, xe.data(), E->default_parameters.data(), u.data(), piv.data());
    CHECK(piv[0] == 0.0);
    CHECK_FALSE((std::isfinite(qd[0]) && std::isfinite(qd[2])));
    INFO("Euler model's kinematics at theta = 0: psi' " << qd[0] << ", phi' " << qd[2]);
  }
  // Spin about the axis of the smallest moment A (stable) with a small wobble: the body's z axis
  // turns about the space x axis, so it passes through the space z axis (theta = 0) and its
  // opposite (theta = pi) twice a turn: 3-1-3 angles are singular there every half turn.
  const Vector3d w0(2.0, 0.05, 0.05);
  Trajectory<double> tr;
  const Problem pb = problem(Q, {1, 0, 0, 0, w0[0], w0[1], w0[2]}, 50, 0.01);
  const RunStats st = integrate(pb, tight(), tr);
  const FreeBodyInvariants I0 = free_body(Matrix3d::Identity(), w0, J);
  double dT = 0, dL = 0, dnorm = 0, min_sin = 1;
  int near_lock = 0;
  bool finite = true;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const double* x = tr.row(k);
    for (int i = 0; i < 7; ++i) finite = finite && std::isfinite(x[i]);
    const Quaterniond e = quat(x);
    const Matrix3d R = e.normalized().toRotationMatrix();
    const FreeBodyInvariants I = free_body(R, Vector3d(x[4], x[5], x[6]), J);
    dT = std::max(dT, std::abs(I.energy - I0.energy) / I0.energy);
    dL = std::max(dL, (I.momentum - I0.momentum).norm() / I0.momentum.norm());
    dnorm = std::max(dnorm, std::abs(e.norm() - 1));
    const double s = std::sqrt(std::max(0.0, 1 - R(2, 2) * R(2, 2)));  // |sin(theta)| of 3-1-3
    min_sin = std::min(min_sin, s);
    if (s < 0.05) ++near_lock;
  }
  INFO(st.steps << " steps; relative drift: energy " << dT << ", angular momentum " << dL
                << "; max ||e| - 1| " << dnorm << "; min |sin(theta)| " << min_sin << " (" << near_lock
                << " outputs below 0.05)");
  CHECK(finite);
  CHECK(min_sin < 0.05);   // it goes through the Euler angles' singular set (and starts on it)
  CHECK(near_lock >= 20);  // ~32 half turns in 50 time units
  // dopri5 at rtol 1e-12 over 50 time units (~16 turns), 5.3 k steps: measured 2.5e-14 (energy),
  // 2.1e-13 (momentum), 1.2e-12 (norm); 1e-10 leaves two orders of margin, an error in the
  // equations (or a NaN from the angles' singular set) gives O(1).
  CHECK(dT < 1e-10);
  CHECK(dL < 1e-10);
  CHECK(dnorm < 1e-10);
}

TEST_CASE("free rigid body: the unit norm is a holonomic row; free drift, Baumgarte and projection",
          "[quaternion]") {
  const auto Q = emitted_model(kQuat);
  REQUIRE(Q->n_holonomic == 1);
  const Problem pb = problem(Q, {1, 0, 0, 0, 2.0, 0.05, 0.05}, 200, 0.5);
  // a loose tolerance so that the free drift is visible
  const auto run = [&](Stabilization s) {
    Trajectory<double> tr;
    const RunStats st = integrate(pb, tight(s, 1e-6), tr);
    return std::pair{residual_maxima(pb, tr), st};
  };
  const auto [drift, drift_st] = run(Stabilization::none);
  const auto [proj, proj_st] = run(Stabilization::projection);
  const auto [baum, baum_st] = run(Stabilization::baumgarte);
  INFO("max |e.e - 1|: free " << drift.position << ", projected " << proj.position << ", Baumgarte "
                              << baum.position << "; projections " << proj_st.projections);
  // e.e' = 0 holds exactly for q' = [e, G^T]/2 [0; w] (G e = 0), so |e| drifts only by the
  // integrator's truncation error: visible at rtol 1e-6 over 200 time units, and bounded
  // (measured: free 1.3e-5, projected 8.9e-16 with 1657 projections, Baumgarte 3.6e-7)
  CHECK(drift.position > 1e-10);
  CHECK(drift.position < 1e-4);
  // the projection onto e.e = 1 after every step: rounding level
  CHECK(proj_st.projections > 0);
  CHECK(proj.position < 1e-13);
  CHECK(proj.position * 100 < drift.position);
  // Baumgarte's terms pull it back
  CHECK(baum.position < drift.position);
  // the velocity row e.e' = 0 holds by construction in the Maggi layout
  for (const auto* r : {&drift, &proj, &baum}) CHECK(r->velocity < 1e-12);
}

TEST_CASE("rolling ball (quaternion): rhs against Newton-Euler and against chaplygin_ball at matched states",
          "[quaternion]") {
  const auto B = emitted_model(kBall);
  const auto C = emitted_model(kChaplygin);
  REQUIRE(B->state_names == std::vector<std::string>{"x", "y", "e0", "e1", "e2", "e3", "w1", "w2", "w3"});
  REQUIRE(C->state_names ==
          std::vector<std::string>{"x", "y", "psi", "theta", "phi", "yaw_rate", "pitch_rate", "roll_rate"});
  CHECK(B->n_pivots == 0);
  CHECK(B->reaction_names == std::vector<std::string>{"lambda_ball_norm", "lambda_roll_x", "lambda_roll_y"});
  const double m = parameter(*B, "m"), r = parameter(*B, "r");
  const Vector3d J(parameter(*B, "A"), parameter(*B, "B"), parameter(*B, "C"));
  REQUIRE(C->default_parameters == B->default_parameters);
  std::mt19937 rng(1903);
  std::uniform_real_distribution<double> U(-1.2, 1.2);
  double worst_ne = 0, worst_ch = 0, worst_kin = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const double x = U(rng), y = U(rng), psi = 2 * U(rng), theta = U(rng), phi = 2 * U(rng);  // |theta| < 1.2
    const double dpsi = 2 * U(rng), dtheta = 2 * U(rng), dphi = 2 * U(rng);
    const double st = std::sin(theta), ct = std::cos(theta), sf = std::sin(phi), cf = std::cos(phi);
    // body-axis angular velocity of R = Rz(psi) Ry(theta) Rx(phi)
    const Vector3d wb(dphi - dpsi * st, dtheta * cf + dpsi * ct * sf, -dtheta * sf + dpsi * ct * cf);
    const Quaterniond e = zyx(psi, theta, phi);
    const Matrix3d R = e.toRotationMatrix();
    const std::vector<double> xb{x, y, e.w(), e.x(), e.y(), e.z(), wb[0], wb[1], wb[2]};
    const std::vector<double> fb = rhs(*B, xb);
    // Newton-Euler
    const Vector3d g = R.transpose() * Vector3d::UnitZ();
    const Vector3d wd = newton_euler_ball(J, m, r, g, wb);
    const double scale = 1 + wb.squaredNorm();  // w' is quadratic in w
    for (int i = 0; i < 3; ++i) worst_ne = std::max(worst_ne, std::abs(fb[6 + i] - wd[i]) / scale);
    // kinematics: the centre moves as v = r w x e_z, e' = e (0, w_b) / 2
    const Vector3d w = R * wb;
    const Quaterniond ed = e * Quaterniond(0, wb[0], wb[1], wb[2]);
    const double kin[6] = {r * w[1], -r * w[0], ed.w() / 2, ed.x() / 2, ed.y() / 2, ed.z() / 2};
    for (int i = 0; i < 6; ++i) worst_kin = std::max(worst_kin, std::abs(fb[i] - kin[i]) / (1 + wb.norm()));
    // chaplygin_ball at the same state: its angle accelerations give w_b' by differentiating wb above
    const std::vector<double> fc = rhs(*C, {x, y, psi, theta, phi, dpsi, dtheta, dphi});
    const double ddpsi = fc[5], ddtheta = fc[6], ddphi = fc[7];
    const Vector3d wd_c(
        ddphi - ddpsi * st - dpsi * ct * dtheta,
        ddtheta * cf - dtheta * sf * dphi + ddpsi * ct * sf - dpsi * st * dtheta * sf + dpsi * ct * cf * dphi,
        -ddtheta * sf - dtheta * cf * dphi + ddpsi * ct * cf - dpsi * st * dtheta * cf -
            dpsi * ct * sf * dphi);
    for (int i = 0; i < 3; ++i) worst_ch = std::max(worst_ch, std::abs(fb[6 + i] - wd_c[i]) / scale);
    worst_ch = std::max(
        {worst_ch, std::abs(fb[0] - fc[0]) / (1 + wb.norm()), std::abs(fb[1] - fc[1]) / (1 + wb.norm())});
  }
  INFO("max relative |w'_maggi - w'_newton_euler| " << worst_ne << ", |w'_maggi - w'_chaplygin_ball| "
                                                    << worst_ch << ", kinematics " << worst_kin);
  // Newton-Euler and the kinematics: a 3 x 3 solve and a few products in both, rounding level
  // (measured 4.4e-16 and 8.5e-17 relative to |w|^2 and |w|; 1e-13 and 1e-14 allow a few hundred
  // roundings of O(1) terms)
  CHECK(worst_ne < 1e-13);
  CHECK(worst_kin < 1e-14);
  // chaplygin_ball's angle accelerations divide by cos(theta) >= cos(1.2) = 0.36 and are mapped back
  // through the rates: a few more roundings, amplified by up to 1/cos^2(theta) ~ 8 (measured
  // 3.9e-16); the rhs-agreement bound for the same system written two ways is 1e-13
  CHECK(worst_ch < 1e-13);
}

TEST_CASE(
    "rolling_ball_tumble: from chaplygin_ball's gimbal lock, energy and K about the contact are conserved",
    "[quaternion]") {
  const auto B = emitted_model(kBall);
  Scene sc;
  const Problem pb = bound_scene("models/scenes/rolling_ball_tumble.yaml", B, &sc);
  const double m = pb.p[std::size_t(B->index_of_parameter("m"))],
               r = pb.p[std::size_t(B->index_of_parameter("r"))];
  const Vector3d J(pb.p[std::size_t(B->index_of_parameter("A"))],
                   pb.p[std::size_t(B->index_of_parameter("B"))],
                   pb.p[std::size_t(B->index_of_parameter("C"))]);
  Trajectory<double> tr;
  const RunStats st = integrate(pb, RunSettings::from(sc), tr);
  const auto inv = [&](std::size_t k) {
    const double* x = tr.row(k);
    return ball(quat(x + 2).normalized().toRotationMatrix(), Vector3d(x[6], x[7], x[8]), J, m, r);
  };
  const BallInvariants I0 = inv(0);
  const auto Ecsv = energies(pb, tr);
  double dT = 0, dK = 0, dJellett = 0, dcsv = 0, min_cos = 1, path = 0;
  int near_lock = 0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const BallInvariants I = inv(k);
    dT = std::max(dT, std::abs(I.energy - I0.energy) / I0.energy);
    dK = std::max(dK, (I.K - I0.K).norm() / I0.K.norm());
    dJellett = std::max(dJellett, std::abs(I.K[2] - I0.K[2]) / I0.K.norm());
    dcsv = std::max(dcsv, std::abs(Ecsv[k] - I.energy) / I0.energy);  // the header's T is Newton-Euler's
    // chaplygin_ball's pitch theta: R31 = -sin(theta), singular at cos(theta) = 0
    const Matrix3d R = quat(tr.row(k) + 2).normalized().toRotationMatrix();
    const double c = std::sqrt(std::max(0.0, 1 - R(2, 0) * R(2, 0)));
    min_cos = std::min(min_cos, c);
    if (c < 0.1) ++near_lock;
    if (k > 0) path += std::hypot(tr.row(k)[0] - tr.row(k - 1)[0], tr.row(k)[1] - tr.row(k - 1)[1]);
  }
  const ResidualMaxima res = residual_maxima(pb, tr);
  INFO(st.steps << " steps, " << st.rhs_evals << " rhs; relative drift: energy " << dT << ", K " << dK
                << ", K_z (Jellett) " << dJellett << "; |T_header - T_newton_euler| " << dcsv
                << "; min |cos(theta)| " << min_cos << " (" << near_lock << " outputs below 0.1); path "
                << path << "; residuals: position " << res.position << ", velocity " << res.velocity);
  CHECK(min_cos < 1e-6);  // starts in the lock (R31 = -1 to rounding: cos = sqrt(1 - R31^2) ~ 1e-8)
  CHECK(near_lock >= 3);  // and comes back near it
  CHECK(path > 1);        // it rolls, it does not spin in place
  // dopri5 at the scene's rtol 1e-12 over 20 time units, 4.7 k steps: measured 1.4e-12 (energy),
  // 1.1e-12 (K), 1.7e-13 (K_z), 1.3e-12 (|e|); 1e-10 leaves two orders of margin
  CHECK(dT < 1e-10);
  CHECK(dK < 1e-10);
  CHECK(dJellett < 1e-10);
  // The header's T is formed from q' = kinematics(x), whose omega_b = 2 G e' is |e|^2 times the state's
  // (exact on |e| = 1), so the two T differ by ~2 ||e|^2 - 1| relative: the position residual's.
  CHECK(dcsv < 1e-13 + 3 * res.position);
  CHECK(res.position < 1e-10);  // |e| = 1
  CHECK(res.velocity < 1e-12);  // rolling and norm rows hold by construction (q' from the speeds)
}

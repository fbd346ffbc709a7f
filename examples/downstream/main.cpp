// The force-free Chaplygin sleigh, integrated by this program's own Boost.Odeint loop on the
// header that maggi_add_model generated (free_sled.hpp: Papastavridis' (85)-(86) with the push
// compiled out), checked against the closed form and against conservation of T.
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>

#include "free_sled.hpp"

namespace {

using State = std::array<double, free_sled::n_state>;  // x, y, phi, v, w

// Closed form of the free sleigh (T = m v^2/2 + I w^2/2 conserved, m v' = m s w^2, I w' = -m s v w):
// v = c tanh(k t + u0), w = w_max / cosh(k t + u0), phi = phi0 + w_max/k (gd(k t + u0) - gd(u0)).
struct ClosedForm {
  double c, k, u0, w_max, phi0;
  ClosedForm(const free_sled::Parameters& p, const State& x0) {
    const double h = (p.m * x0[3] * x0[3] + p.I * x0[4] * x0[4]) / 2;
    c = std::sqrt(2 * h / p.m);
    k = p.s * std::sqrt(2 * h * p.m) / p.I;
    u0 = std::atanh(x0[3] / c);
    w_max = std::copysign(std::sqrt(2 * h / p.I), x0[4]);
    phi0 = x0[2];
  }
  static double gd(double u) { return 2 * std::atan(std::tanh(u / 2)); }  // Gudermannian
  double phi(double t) const { return phi0 + w_max / k * (gd(k * t + u0) - gd(u0)); }
  double v(double t) const { return c * std::tanh(k * t + u0); }
  double w(double t) const { return w_max / std::cosh(k * t + u0); }
};

}  // namespace

int main() {
  const free_sled::Parameters p;  // the model's defaults: m = 1, I = 0.4, s = 0.25
  const free_sled::Inputs u;      // no inputs left: the scene disables the push
  State x{0, 0, 0, 0.3, 2.0};     // the scene's initial state
  const ClosedForm exact(p, x);
  const double T0 = free_sled::kinetic_energy(0.0, x.data(), p, u);

  const auto system = [&](const State& s, State& dsdt, double t) {
    free_sled::rhs(t, s.data(), p, u, dsdt.data());
  };
  namespace odeint = boost::numeric::odeint;
  auto stepper = odeint::make_dense_output(1e-13, 1e-10, odeint::runge_kutta_dopri5<State>());
  double max_path_error = 0, max_energy_drift = 0;
  const auto observe = [&](const State& s, double t) {
    max_path_error = std::max({max_path_error, std::abs(s[2] - exact.phi(t)), std::abs(s[3] - exact.v(t)),
                               std::abs(s[4] - exact.w(t))});
    max_energy_drift =
        std::max(max_energy_drift, std::abs(free_sled::kinetic_energy(t, s.data(), p, u) - T0) / T0);
  };
  const std::size_t steps = odeint::integrate_const(stepper, system, x, 0.0, 20.0, 0.1, observe);

  std::printf("free sleigh (%s formulation), dopri5 rtol 1e-10, t = 0 .. 20: %zu steps\n",
              free_sled::formulation_kind, steps);
  std::printf("  final: x = %.10f, y = %.10f, phi = %.10f, v = %.10f, w = %.10f\n", x[0], x[1], x[2], x[3],
              x[4]);
  std::printf("  max |(phi, v, w) - closed form| = %.3g, max relative drift of T = %.3g\n", max_path_error,
              max_energy_drift);
  // Bounds: dopri5 at rtol 1e-10 keeps the local error per step near 1e-10 of the state, and the
  // free sleigh is not chaotic (v and w relax monotonically), so the global error over 20 time
  // units stays near that (measured 3.4e-11 in phi, v, w and 2.9e-11 in T); 1e-8 and 1e-9 leave
  // more than 30x margin. T is conserved exactly by the equations: its drift is the integrator's.
  const bool ok = max_path_error < 1e-8 && max_energy_drift < 1e-9;
  std::printf("%s\n", ok ? "OK" : "FAILED: outside the stated bounds (1e-8 path, 1e-9 energy)");
  return ok ? 0 : 1;
}

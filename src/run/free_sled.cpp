#include "run/free_sled.hpp"

#include <cmath>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <fmt/format.h>

namespace maggi::run {

std::optional<FreeSled> free_sled_from(const Problem& pb, std::string* why) {
  const CompiledModel& m = *pb.model;
  if (m.state_names != std::vector<std::string>{"x", "y", "phi", "v", "w"}) {
    if (why) *why = "the model's states are not x, y, phi, v, w";
    return std::nullopt;
  }
  const int im = m.index_of_parameter("m"), iI = m.index_of_parameter("I"), is = m.index_of_parameter("s");
  if (im < 0 || iI < 0 || is < 0) {
    if (why) *why = "the model has no parameters m, I, s";
    return std::nullopt;
  }
  FreeSled sled{pb.p[std::size_t(im)], pb.p[std::size_t(iI)], pb.p[std::size_t(is)],
                pb.x0[0], pb.x0[1], pb.x0[2], pb.x0[3], pb.x0[4]};
  // xdot = [v cos phi, v sin phi, w, s w^2, -(m s / I) v w] (Papastavridis (85)-(86), no forces)
  const double probes[3][5] = {{0.1, -0.2, 0.7, 0.3, 2.0}, {1.0, 2.0, -1.3, -0.8, 0.5},
                               {pb.x0[0], pb.x0[1], pb.x0[2], pb.x0[3], pb.x0[4]}};
  const double mm = double(sled.m), I = double(sled.I), s = double(sled.s);
  for (const auto& x : probes) {
    double f[5];
    m.f64.rhs(pb.t0(), x, pb.p.data(), pb.u.data(), f);
    const double g[5] = {x[3] * std::cos(x[2]), x[3] * std::sin(x[2]), x[4], s * x[4] * x[4],
                         -(mm * s / I) * x[3] * x[4]};
    for (int i = 0; i < 5; ++i) {
      if (std::abs(f[i] - g[i]) > 1e-12 * (1 + std::abs(g[i]))) {
        if (why)
          *why = fmt::format("the model's {}' = {:.10g} differs from the force-free sled's {:.10g}",
                             m.state_names[std::size_t(i)], f[i], g[i]);
        return std::nullopt;
      }
    }
  }
  return sled;
}

std::vector<long double> free_sled_solution(const FreeSled& sd, const std::vector<double>& times) {
  using L = long double;
  const L h = (sd.m * sd.v0 * sd.v0 + sd.I * sd.w0 * sd.w0) / 2;
  const L t0 = times.empty() ? 0 : times.front();
  std::vector<L> out;
  out.reserve(times.size() * 5);
  if (sd.w0 == 0) {  // no turning: a straight line at constant speed
    for (double t : times) {
      const L dt = L(t) - t0;
      out.insert(out.end(), {sd.x0 + sd.v0 * std::cos(sd.phi0) * dt,
                             sd.y0 + sd.v0 * std::sin(sd.phi0) * dt, sd.phi0, sd.v0, L(0)});
    }
    return out;
  }
  const L c = std::sqrt(2 * h / sd.m);
  const L k = sd.s * std::sqrt(2 * h * sd.m) / sd.I;
  const L u0 = std::atanh(sd.v0 / c);
  const L sg = sd.w0 >= 0 ? 1 : -1;
  const L wmax = sg * std::sqrt(2 * h / sd.I);
  const auto gd = [](L u) { return 2 * std::atan(std::tanh(u / 2)); };
  const auto v = [&](L t) { return c * std::tanh(k * (t - t0) + u0); };
  const auto w = [&](L t) { return wmax / std::cosh(k * (t - t0) + u0); };
  const auto phi = [&](L t) { return sd.phi0 + wmax / k * (gd(k * (t - t0) + u0) - gd(u0)); };
  // 31-point Kronrod on each output interval: the integrands are smooth (entire in t), so the
  // first estimate is already at round-off; the error estimate |K - G| is far more pessimistic
  using GK = boost::math::quadrature::gauss_kronrod<L, 31>;
  const L tol = 1e-15L;
  L X = sd.x0, Y = sd.y0, tp = t0;
  for (double td : times) {
    const L t = td;
    if (t > tp) {
      X += GK::integrate([&](L u) { return v(u) * std::cos(phi(u)); }, tp, t, 6, tol);
      Y += GK::integrate([&](L u) { return v(u) * std::sin(phi(u)); }, tp, t, 6, tol);
    }
    tp = t;
    out.insert(out.end(), {X, Y, phi(t), v(t), w(t)});
  }
  return out;
}

}  // namespace maggi::run

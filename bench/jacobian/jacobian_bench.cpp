// Jacobian accuracy and time per call, side by side in one process: the header's symbolic jacobian
// (SYM_NS, `maggi-gen --jacobian symbolic`; absent when the model is too large for one), its
// forward-mode AD jacobian (AD_NS, `--jacobian ad`), forward-mode AD on rhs's tape (TAPE_NS,
// `--jacobian tape`) and central differences of rhs (as the runtime's shim computes them for a
// header without a jacobian). Reference: the AD jacobian in long double
// (exact derivatives, rounded at 1e-19 relative), to which every double result is compared.
//   g++ -O2 -std=c++20 -include AD.hpp [-include SYM.hpp -DSYM_NS=...] [-include TAPE.hpp -DTAPE_NS=...]
//       -DAD_NS=... jacobian_bench.cpp
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <vector>

namespace {
namespace ad = ::AD_NS;
constexpr int n = ad::n_state;

using Clock = std::chrono::steady_clock;

// Time per call of each method, measured in interleaved batches (method 1, 2, ..., then again, 9
// rounds) so that a change of the machine's load hits all of them alike; the minimum over the
// rounds (the least disturbed batch) per method. Each call feeds part of its output back into x
// so that nothing is hoisted out of the loop.
struct Method {
  std::function<void(const double*, double*)> f;
  long reps = 1;
  double best = 1e300;
};
void time_methods(std::vector<Method>& ms, std::vector<double>& x, std::vector<double>& out) {
  auto batch = [&](Method& m) {
    auto t0 = Clock::now();
    for (long r = 0; r < m.reps; ++r) {
      m.f(x.data(), out.data());
      x[0] += 1e-300 * out[0];
    }
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  for (auto& m : ms)
    while (batch(m) < 0.02) m.reps *= 2;
  for (int round = 0; round < 9; ++round)
    for (auto& m : ms) m.best = std::min(m.best, batch(m) / m.reps);
}

// max |J - Jref| / max(1, max |Jref|) over the matrix
double rel_error(const std::vector<double>& J, const std::vector<long double>& Jref) {
  long double scale = 1, err = 0;
  for (auto v : Jref) scale = std::max(scale, std::abs(v));
  for (size_t i = 0; i < J.size(); ++i)
    err = std::max(err, std::abs(static_cast<long double>(J[i]) - Jref[i]));
  return static_cast<double>(err / scale);
}

void central_differences(double t, const double* x, const ad::Parameters& p, const ad::Inputs& u, double* J) {
  double xp[n], fp[n], fm[n];
  std::copy(x, x + n, xp);
  for (int j = 0; j < n; ++j) {
    const double h = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(x[j]));
    xp[j] = x[j] + h;
    ad::rhs<double>(t, xp, p, u, fp);
    xp[j] = x[j] - h;
    ad::rhs<double>(t, xp, p, u, fm);
    xp[j] = x[j];
    for (int i = 0; i < n; ++i) J[i * n + j] = (fp[i] - fm[i]) / (2 * h);
  }
}
}  // namespace

int main() {
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> state(-1.2, 1.2), input(-2, 2);
  const ad::Parameters p{};
  ad::Inputs u{};
  std::vector<double> ua(ad::n_inputs);
  for (auto& v : ua) v = input(rng);
  if constexpr (ad::n_inputs > 0) u = ad::inputs_from_array(ua.data());
  const auto pl = ad::cast_parameters<long double>(p);
  const auto ul = ad::cast_inputs<long double>(u);
  double err_ad = 0, err_cd = 0, err_sym = -1, err_tape = -1;
  // accuracy: worst over 10 random states
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<double> x(n), J(n * n);
    for (auto& v : x) v = state(rng);
    std::vector<long double> xl(x.begin(), x.end()), Jl(n * n);
    ad::jacobian<long double>(0.1L, xl.data(), pl, ul, Jl.data());
    ad::jacobian<double>(0.1, x.data(), p, u, J.data());
    err_ad = std::max(err_ad, rel_error(J, Jl));
    central_differences(0.1, x.data(), p, u, J.data());
    err_cd = std::max(err_cd, rel_error(J, Jl));
#ifdef SYM_NS
    SYM_NS::jacobian<double>(0.1, x.data(), SYM_NS::parameters_from_array(ad::parameter_defaults.data()),
                             SYM_NS::inputs_from_array(ua.data()), J.data());
    err_sym = std::max(err_sym, rel_error(J, Jl));
#endif
#ifdef TAPE_NS
    TAPE_NS::jacobian<double>(0.1, x.data(), TAPE_NS::parameters_from_array(ad::parameter_defaults.data()),
                              TAPE_NS::inputs_from_array(ua.data()), J.data());
    err_tape = std::max(err_tape, rel_error(J, Jl));
#endif
  }
  std::vector<double> x(n), J(n * n);
  for (auto& v : x) v = state(rng);
  std::vector<Method> ms;
  ms.push_back({[&](const double* xx, double* JJ) { ad::rhs<double>(0.1, xx, p, u, JJ); }});
  ms.push_back({[&](const double* xx, double* JJ) { ad::jacobian<double>(0.1, xx, p, u, JJ); }});
  ms.push_back({[&](const double* xx, double* JJ) { central_differences(0.1, xx, p, u, JJ); }});
#ifdef SYM_NS
  const auto ps = SYM_NS::parameters_from_array(ad::parameter_defaults.data());
  const auto us = SYM_NS::inputs_from_array(ua.data());
  ms.push_back({[&](const double* xx, double* JJ) { SYM_NS::jacobian<double>(0.1, xx, ps, us, JJ); }});
#endif
  double t_sym = -1e-6, t_tape = -1e-6;
#ifdef TAPE_NS
  const auto pt = TAPE_NS::parameters_from_array(ad::parameter_defaults.data());
  const auto ut = TAPE_NS::inputs_from_array(ua.data());
  ms.push_back({[&](const double* xx, double* JJ) { TAPE_NS::jacobian<double>(0.1, xx, pt, ut, JJ); }});
#endif
  time_methods(ms, x, J);
  const double t_rhs = ms[0].best, t_ad = ms[1].best, t_cd = ms[2].best;
  size_t next = 3;
#ifdef SYM_NS
  t_sym = ms[next++].best;
#endif
#ifdef TAPE_NS
  t_tape = ms[next++].best;
#endif
  // one line of key=value pairs for run.sh
  std::printf(
      "n_state=%d rhs_us=%.4g sym_us=%.4g ad_us=%.4g tape_us=%.4g cd_us=%.4g sym_err=%.3g ad_err=%.3g "
      "tape_err=%.3g cd_err=%.3g\n",
      n, t_rhs * 1e6, t_sym * 1e6, t_ad * 1e6, t_tape * 1e6, t_cd * 1e6, err_sym, err_ad, err_tape, err_cd);
}

// rhs and reactions per call of one model emitted with two split settings (namespaces split_a and split_b,
// headers included by bench/split_per_call.sh): CPU time, min of 9 interleaved batches; each call
// feeds part of its output back into the state so it cannot be hoisted out of the loop.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include HEADER_A
#include HEADER_B

namespace {
double now() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
template <class F>
double batch(F&& f, int reps) {
  const double t0 = now();
  for (int i = 0; i < reps; ++i) f();
  return (now() - t0) / reps;
}
double min_us(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()) * 1e6; }
}  // namespace

int main() {
  static_assert(split_a::n_state == split_b::n_state && split_a::n_constraints == split_b::n_constraints);
  constexpr int ns = split_a::n_state, m = split_a::n_constraints > 0 ? split_a::n_constraints : 1;
  double x[ns], xd[ns], lam[m];
  for (double& xi : x) xi = 0.3;
  const split_a::Parameters pa;
  const split_a::Inputs ua;
  const split_b::Parameters pb;
  const split_b::Inputs ub;
  std::vector<double> ra, rb, la, lb;
  for (int k = 0; k < 9; ++k) {
    ra.push_back(batch([&] { split_a::rhs(0.0, x, pa, ua, xd), x[ns - 1] = 0.3 + 1e-3 * xd[ns - 1]; }, 2000));
    rb.push_back(batch([&] { split_b::rhs(0.0, x, pb, ub, xd), x[ns - 1] = 0.3 + 1e-3 * xd[ns - 1]; }, 2000));
    la.push_back(batch([&] { split_a::reactions(0.0, x, pa, ua, lam), x[ns - 1] = 0.3 + 1e-3 * lam[0]; }, 2000));
    lb.push_back(batch([&] { split_b::reactions(0.0, x, pb, ub, lam), x[ns - 1] = 0.3 + 1e-3 * lam[0]; }, 2000));
  }
  std::printf("rhs us: A %.3f B %.3f B/A %.3f\n", min_us(ra), min_us(rb), min_us(rb) / min_us(ra));
  std::printf("reactions us: A %.3f B %.3f B/A %.3f\n", min_us(la), min_us(lb), min_us(lb) / min_us(la));
}

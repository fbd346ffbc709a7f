// Per-call time of right-hand sides, all in one process and with the same loop:
//   model_rhs  the emitted maggi-gen header (rhs_tu.cpp, its own TU)
//   sympy      the SymPy baseline's compiled C rhs(x, p, xdot) (--sympy-so, dlopen'ed)
//   hand       the hand-written sleigh RHS (sled_hand.cpp; only when built with -DWITH_HAND)
//   noop       an empty function in rhs_tu.cpp: loop + call overhead
// and numerical agreement of model_rhs with the other two at every case of --cases.
// Each iteration feeds part of the output back into the state (x[j] += 1e-12 xdot[j]) so the
// compiler cannot hoist the call; time per call = median over --batches batches of >= --min-batch s.
//
// cases file: first line "nx np nu", then one case per line: nx state values, np parameter values
// (parameter_names order), nu input values (input_names order).  Case 0 is the timed state.
// Output (stdout and --out FILE): one JSON object.
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

extern "C" int model_n_state();
extern "C" int model_n_parameters();
extern "C" int model_n_inputs();
extern "C" void model_set(const double* p, const double* u);
extern "C" void model_rhs(double t, const double* x, double* xdot);
extern "C" void noop_rhs(double t, const double* x, double* xdot);
#ifdef WITH_HAND
extern "C" void hand_set(const double* p, const double* u);
extern "C" void hand_rhs(double t, const double* x, double* xdot);
#endif

namespace {

struct Case {
  std::vector<double> x, p, u;
};

struct Timing {
  double median = 0, min = 0, max = 0;
  long batch = 0;
};

template <class F>
double run(F&& f, const std::vector<double>& x0, long iters) {
  const int nx = static_cast<int>(x0.size());
  std::vector<double> x = x0, xd(x0.size(), 0.0);
  const auto t0 = std::chrono::steady_clock::now();
  int j = 0;
  for (long k = 0; k < iters; ++k) {
    f(x.data(), xd.data());
    x[j] += 1e-12 * xd[j];  // feedback: the next call depends on this one
    if (++j == nx) j = 0;
  }
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count();
}

template <class F>
Timing percall(F&& f, const std::vector<double>& x0, double min_batch, int batches) {
  long iters = 1000;
  for (;;) {  // calibrate the batch size
    const double dt = run(f, x0, iters);
    if (dt >= min_batch || iters > 2000000000L) break;
    iters = static_cast<long>(iters * std::max(2.0, 1.25 * min_batch / std::max(dt, 1e-9)));
  }
  std::vector<double> v;
  for (int b = 0; b < batches; ++b) v.push_back(run(f, x0, iters) / iters);
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back(), iters};
}

double max_rel_diff(const std::vector<double>& a, const std::vector<double>& ref) {
  double scale = 1.0, d = 0.0;
  for (double r : ref) scale = std::max(scale, std::fabs(r));
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = std::fabs(a[i] - ref[i]);
    if (!(e <= d)) d = e;  // NaN propagates
  }
  return d / scale;
}

[[noreturn]] void die(const std::string& msg) {
  std::fprintf(stderr, "rhs_timing: %s\n", msg.c_str());
  std::exit(2);
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::isfinite(v) ? std::string(buf) : std::string("null");
}

std::string timing_json(const char* name, const Timing& t) {
  return std::string("\"") + name + "_percall_s\": " + num(t.median) + ", \"" + name +
         "_min_s\": " + num(t.min) + ", \"" + name + "_max_s\": " + num(t.max) + ", \"" + name +
         "_batch\": " + std::to_string(t.batch);
}

}  // namespace

int main(int argc, char** argv) {
  std::string cases_path, sympy_so, out_path;
  std::vector<int> hand_map;  // indices of m, I, s in the model's parameter vector
  bool hand = false;
  double min_batch = 0.2;
  int batches = 7;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) die("missing value after " + a);
      return argv[++i];
    };
    if (a == "--cases") cases_path = next();
    else if (a == "--sympy-so") sympy_so = next();
    else if (a == "--out") out_path = next();
    else if (a == "--min-batch") min_batch = std::atof(next().c_str());
    else if (a == "--batches") batches = std::atoi(next().c_str());
    else if (a == "--hand") {
      hand = true;
      std::string s = next();
      for (std::size_t pos = 0; pos <= s.size();) {
        std::size_t c = s.find(',', pos);
        if (c == std::string::npos) c = s.size();
        hand_map.push_back(std::atoi(s.substr(pos, c - pos).c_str()));
        pos = c + 1;
      }
      if (hand_map.size() != 3) die("--hand wants three indices (m,I,s)");
    } else die("unknown argument " + a);
  }
#ifndef WITH_HAND
  if (hand) die("--hand: built without -DWITH_HAND");
#endif
  if (cases_path.empty()) die("--cases FILE is required");

  // read the cases
  std::ifstream in(cases_path);
  int nx = 0, np = 0, nu = 0;
  if (!(in >> nx >> np >> nu)) die("cannot read " + cases_path);
  if (nx != model_n_state() || np != model_n_parameters() || nu != model_n_inputs())
    die("cases file sizes do not match the model");
  std::vector<Case> cases;
  for (;;) {
    Case c{std::vector<double>(nx), std::vector<double>(np), std::vector<double>(nu)};
    bool ok = true;
    for (auto* v : {&c.x, &c.p, &c.u})
      for (double& e : *v) ok = ok && static_cast<bool>(in >> e);
    if (!ok) break;
    cases.push_back(std::move(c));
  }
  if (cases.empty()) die("no cases in " + cases_path);

  using SympyRhs = void (*)(const double*, const double*, double*);
  SympyRhs sympy_rhs = nullptr;
  if (!sympy_so.empty()) {
    void* h = dlopen(sympy_so.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) die(std::string("dlopen: ") + dlerror());
    sympy_rhs = reinterpret_cast<SympyRhs>(dlsym(h, "rhs"));
    if (!sympy_rhs) die("no symbol rhs in " + sympy_so);
  }

  // agreement at every case
  double err_sympy = 0.0, err_hand = 0.0;
  std::vector<double> xm(nx), xr(nx);
  for (const Case& c : cases) {
    model_set(c.p.data(), c.u.data());
    model_rhs(0.0, c.x.data(), xm.data());
    if (sympy_rhs) {
      std::vector<double> pu = c.p;
      pu.insert(pu.end(), c.u.begin(), c.u.end());
      sympy_rhs(c.x.data(), pu.data(), xr.data());
      err_sympy = std::max(err_sympy, max_rel_diff(xm, xr));
      if (std::isnan(max_rel_diff(xm, xr))) err_sympy = NAN;
    }
#ifdef WITH_HAND
    if (hand) {
      const double ph[3] = {c.p[hand_map[0]], c.p[hand_map[1]], c.p[hand_map[2]]};
      hand_set(ph, c.u.data());
      hand_rhs(0.0, c.x.data(), xr.data());
      err_hand = std::max(err_hand, max_rel_diff(xm, xr));
      if (std::isnan(max_rel_diff(xm, xr))) err_hand = NAN;
    }
#endif
  }

  // per-call times at case 0
  const Case& c0 = cases[0];
  model_set(c0.p.data(), c0.u.data());
  std::string js = "{\"n_state\": " + std::to_string(nx) + ", \"cases\": " +
                   std::to_string(cases.size());
  js += ", " + timing_json("noop", percall([](const double* x, double* xd) { noop_rhs(0.0, x, xd); },
                                           c0.x, min_batch, batches));
  js += ", " + timing_json("model", percall([](const double* x, double* xd) { model_rhs(0.0, x, xd); },
                                            c0.x, min_batch, batches));
  if (sympy_rhs) {
    std::vector<double> pu = c0.p;
    pu.insert(pu.end(), c0.u.begin(), c0.u.end());
    const double* pp = pu.data();
    js += ", " + timing_json("sympy", percall([&](const double* x, double* xd) { sympy_rhs(x, pp, xd); },
                                              c0.x, min_batch, batches));
    js += ", \"check_sympy_max_rel_err\": " + num(err_sympy);
  }
#ifdef WITH_HAND
  if (hand) {
    const double ph[3] = {c0.p[hand_map[0]], c0.p[hand_map[1]], c0.p[hand_map[2]]};
    hand_set(ph, c0.u.data());
    js += ", " + timing_json("hand", percall([](const double* x, double* xd) { hand_rhs(0.0, x, xd); },
                                             c0.x, min_batch, batches));
    js += ", \"check_hand_max_rel_err\": " + num(err_hand);
  }
#endif
  js += "}";
  std::printf("%s\n", js.c_str());
  if (!out_path.empty()) std::ofstream(out_path) << js << "\n";
  return 0;
}

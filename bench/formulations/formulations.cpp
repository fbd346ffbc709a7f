// Per-call time of rhs in the maggi and null-space formulations of the same models, one process,
// one timing loop (bench/formulations/run.sh generates the headers and the two .inc lists).
// Each iteration feeds a little of the output back into the state (x_j += 1e-12 xdot_j) so the
// call cannot be hoisted; a state is a random admissible one (the null-space state from the maggi
// state's q and q' = kinematics), so both formulations evaluate the same motion. Time per call:
// median of 9 batches of >= 0.05 s.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "models.inc"

namespace {

using Fn = void (*)(const double* x, double* xd);

struct Pair {
  const char* name;
  int n_maggi, n_null;
  Fn maggi, null_space;
  void (*kinematics)(const double* x, double* qd);
  int n;
  const char *kind_maggi, *kind_null;
};

#define MAGGI_PAIR(S)                                                                                            \
  Pair {                                                                                                         \
    #S, S##_maggi::n_state, S##_null_space::n_state,                                                             \
        [](const double* x, double* xd) { S##_maggi::rhs(0.0, x, S##_maggi::Parameters{}, S##_maggi::Inputs{}, xd); }, \
        [](const double* x, double* xd) {                                                                        \
          S##_null_space::rhs(0.0, x, S##_null_space::Parameters{}, S##_null_space::Inputs{}, xd);               \
        },                                                                                                       \
        [](const double* x, double* qd) {                                                                        \
          S##_maggi::kinematics<double>(0.0, x, S##_maggi::Parameters{}, S##_maggi::Inputs{}, qd);               \
        },                                                                                                       \
        S##_maggi::n_coordinates, S##_maggi::formulation_kind, S##_null_space::formulation_kind                  \
  }

const std::vector<Pair> kPairs = {
#include "pairs.inc"
};

double per_call(Fn f, std::vector<double> x) {
  std::vector<double> xd(x.size());
  std::vector<double> batches;
  for (int b = 0; b < 9; ++b) {
    long iters = 1000;
    for (;;) {
      const auto t0 = std::chrono::steady_clock::now();
      for (long k = 0; k < iters; ++k) {
        f(x.data(), xd.data());
        x[std::size_t(k) % x.size()] += 1e-12 * xd[std::size_t(k) % x.size()];
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (s >= 0.05) {
        batches.push_back(s / double(iters));
        break;
      }
      iters *= 2;
    }
  }
  std::nth_element(batches.begin(), batches.begin() + 4, batches.end());
  return batches[4];
}

int ops_of(const std::string& dir, const std::string& stem) {
  std::ifstream in(dir + "/" + stem + ".json");
  std::string s((std::istreambuf_iterator<char>(in)), {});
  const auto at = s.find("\"ops_after_cse\": ");
  return at == std::string::npos ? -1 : std::stoi(s.substr(at + 17));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::FILE* csv = std::fopen((dir + "/formulations.csv").c_str(), "w");
  std::fprintf(csv, "model,kind,n_state_maggi,n_state_null,ops_maggi,ops_null,ns_maggi,ns_null,ratio\n");
  std::printf("%-19s %-9s %9s %9s %11s %13s %10s\n", "model", "maggi", "ops", "ops(null)", "ns/call", "ns/call(null)",
              "null/maggi");
  for (const auto& p : kPairs) {
    std::vector<double> x(std::size_t(p.n_maggi)), y(std::size_t(p.n_null)), qd(std::size_t(p.n));
    for (auto& v : x) v = u(rng);
    p.kinematics(x.data(), qd.data());
    for (int i = 0; i < p.n; ++i) y[std::size_t(i)] = x[std::size_t(i)], y[std::size_t(p.n + i)] = qd[std::size_t(i)];
    const double tm = per_call(p.maggi, x) * 1e9, tn = per_call(p.null_space, y) * 1e9;
    const std::string s = p.name;
    const int om = ops_of(dir, s + "_maggi"), on = ops_of(dir, s + "_null_space");
    std::printf("%-19s %-9s %9d %9d %11.1f %13.1f %9.2fx\n", p.name, p.kind_maggi, om, on, tm, tn, tn / tm);
    std::fprintf(csv, "%s,%s,%d,%d,%d,%d,%.2f,%.2f,%.3f\n", p.name, p.kind_maggi, p.n_maggi, p.n_null, om, on, tm, tn,
                 tn / tm);
  }
  std::fclose(csv);
  std::printf("(ops: after CSE, the symbolic part only; the null space adds the QR and LDL^T: O(n^3) flops per call)\n");
}

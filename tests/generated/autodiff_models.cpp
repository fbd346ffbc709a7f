#include "autodiff_models.hpp"

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>

#include "diff_drive.hpp"
#include "double_pendulum.hpp"
#include "rolling_disk.hpp"
#include "rolling_disk_ns.hpp"
#include "sled.hpp"
#include "sled_dependent.hpp"
#include "sled_ns.hpp"

namespace maggi::test {
namespace {

// A minimal dual number, independent of the headers' detail_::Dual: value and one derivative, the
// operations and functions the kernels use, found by argument-dependent lookup in this namespace.
struct Dual1 {
  double v = 0, d = 0;
  Dual1() = default;
  Dual1(double value, double der = 0) : v(value), d(der) {}
  Dual1& operator+=(const Dual1& b) { return *this = Dual1(v + b.v, d + b.d); }
  Dual1& operator-=(const Dual1& b) { return *this = Dual1(v - b.v, d - b.d); }
  Dual1& operator*=(const Dual1& b) { return *this = Dual1(v * b.v, d * b.v + v * b.d); }
  Dual1& operator/=(const Dual1& b) { return *this = Dual1(v / b.v, (d - v / b.v * b.d) / b.v); }
};
inline Dual1 operator+(Dual1 a, const Dual1& b) { return a += b; }
inline Dual1 operator-(Dual1 a, const Dual1& b) { return a -= b; }
inline Dual1 operator*(Dual1 a, const Dual1& b) { return a *= b; }
inline Dual1 operator/(Dual1 a, const Dual1& b) { return a /= b; }
inline Dual1 operator-(const Dual1& a) { return Dual1(-a.v, -a.d); }
inline bool operator<(const Dual1& a, const Dual1& b) { return a.v < b.v; }
inline bool operator>(const Dual1& a, const Dual1& b) { return a.v > b.v; }
inline bool operator<=(const Dual1& a, const Dual1& b) { return a.v <= b.v; }
inline bool operator>=(const Dual1& a, const Dual1& b) { return a.v >= b.v; }
inline bool operator==(const Dual1& a, const Dual1& b) { return a.v == b.v; }
inline bool operator!=(const Dual1& a, const Dual1& b) { return a.v != b.v; }
inline Dual1 sin(const Dual1& a) { return Dual1(std::sin(a.v), std::cos(a.v) * a.d); }
inline Dual1 cos(const Dual1& a) { return Dual1(std::cos(a.v), -std::sin(a.v) * a.d); }
inline Dual1 tan(const Dual1& a) { return Dual1(std::tan(a.v), (1 + std::tan(a.v) * std::tan(a.v)) * a.d); }
inline Dual1 exp(const Dual1& a) { return Dual1(std::exp(a.v), std::exp(a.v) * a.d); }
inline Dual1 log(const Dual1& a) { return Dual1(std::log(a.v), a.d / a.v); }
inline Dual1 sqrt(const Dual1& a) { return Dual1(std::sqrt(a.v), a.d / (2 * std::sqrt(a.v))); }
inline Dual1 pow(const Dual1& a, int k) { return Dual1(std::pow(a.v, k), k * std::pow(a.v, k - 1) * a.d); }
inline Dual1 pow(const Dual1& a, const Dual1& b) {  // constant exponents only, as the kernels print them
  return Dual1(std::pow(a.v, b.v), b.v * std::pow(a.v, b.v - 1) * a.d);
}

using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

template <class To, int N>
void seeded(const double* x, int directions, int first, To* out) {
  for (int i = 0; i < N; ++i) out[i] = To(x[i], Eigen::VectorXd::Zero(directions));
  for (int i = 0; i < N; ++i)
    if (first + i >= 0 && first + i < directions) out[i].derivatives()(first + i) = 1;
}

#define MAGGI_AUTODIFF_MODEL(NS)                                                                                   \
  AutodiffModel {                                                                                                  \
    #NS, NS::n_state, NS::n_inputs, std::vector<double>(NS::parameter_defaults.begin(), NS::parameter_defaults.end()), \
        [](double t, const double* x, const double* p, const double* u, double* J) {                               \
          constexpr int n = NS::n_state;                                                                           \
          AD xa[n], fa[n];                                                                                         \
          seeded<AD, n>(x, n, 0, xa);                                                                              \
          NS::rhs<AD>(AD(t), xa, NS::cast_parameters<AD>(NS::parameters_from_array(p)),                            \
                      NS::cast_inputs<AD>(NS::inputs_from_array(u)), fa);                                          \
          for (int i = 0; i < n; ++i)                                                                              \
            for (int j = 0; j < n; ++j) J[i * n + j] = fa[i].derivatives().size() ? fa[i].derivatives()(j) : 0.0; \
        },                                                                                                         \
        [](double t, const double* x, const double* p, const double* u, double* B) {                               \
          constexpr int n = NS::n_state, r = NS::n_inputs;                                                         \
          AD xa[n], ua[r > 0 ? r : 1], fa[n];                                                                      \
          seeded<AD, n>(x, r, -n, xa);                                                                             \
          seeded<AD, r>(u, r, 0, ua);                                                                              \
          NS::rhs<AD>(AD(t), xa, NS::cast_parameters<AD>(NS::parameters_from_array(p)), NS::inputs_from_array(ua), \
                      fa);                                                                                         \
          for (int i = 0; i < n; ++i)                                                                              \
            for (int j = 0; j < r; ++j) B[i * r + j] = fa[i].derivatives().size() ? fa[i].derivatives()(j) : 0.0; \
        },                                                                                                         \
        [](double t, const double* x, const double* p, const double* u, int j, double* col) {                      \
          constexpr int n = NS::n_state;                                                                           \
          Dual1 xd[n], fd[n];                                                                                      \
          for (int i = 0; i < n; ++i) xd[i] = Dual1(x[i], i == j ? 1.0 : 0.0);                                     \
          NS::rhs<Dual1>(Dual1(t), xd, NS::cast_parameters<Dual1>(NS::parameters_from_array(p)),                   \
                         NS::cast_inputs<Dual1>(NS::inputs_from_array(u)), fd);                                    \
          for (int i = 0; i < n; ++i) col[i] = fd[i].d;                                                            \
        },                                                                                                         \
        [](double t, const double* x, const double* p, const double* u, double* g) {                               \
          constexpr int n = NS::n_state;                                                                           \
          AD xa[n];                                                                                                \
          seeded<AD, n>(x, n, 0, xa);                                                                              \
          const AD T = NS::kinetic_energy<AD>(AD(t), xa, NS::cast_parameters<AD>(NS::parameters_from_array(p)),    \
                                              NS::cast_inputs<AD>(NS::inputs_from_array(u)));                      \
          for (int i = 0; i < n; ++i) g[i] = T.derivatives().size() ? T.derivatives()(i) : 0.0;                    \
        }                                                                                                          \
  }

}  // namespace

const std::vector<AutodiffModel>& autodiff_models() {
  static const std::vector<AutodiffModel> models = {
      MAGGI_AUTODIFF_MODEL(sled),       MAGGI_AUTODIFF_MODEL(sled_dependent), MAGGI_AUTODIFF_MODEL(rolling_disk),
      MAGGI_AUTODIFF_MODEL(diff_drive), MAGGI_AUTODIFF_MODEL(double_pendulum), MAGGI_AUTODIFF_MODEL(sled_ns),
      MAGGI_AUTODIFF_MODEL(rolling_disk_ns),
  };
  return models;
}

}  // namespace maggi::test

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

// Fixed-size derivatives, one per state and input (a constant such as the kernels' Scalar(2) then
// carries zero derivatives of the full size; Eigen's dynamic-size derivatives leave them empty).
template <int N>
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

// rhs on AD with d/dx_j in direction j and d/du_j in direction n_state + j: J and B at once

#define MAGGI_AUTODIFF_MODEL(NS)                                                                                   \
  AutodiffModel {                                                                                                  \
    #NS, NS::n_state, NS::n_inputs, std::vector<double>(NS::parameter_defaults.begin(), NS::parameter_defaults.end()), \
        [](double t, const double* x, const double* p, const double* u, double* J, double* B) {                    \
          constexpr int n = NS::n_state, r = NS::n_inputs, N = n + r;                                              \
          using S = AD<N>;                                                                                         \
          S xa[n], ua[r > 0 ? r : 1], fa[n];                                                                       \
          for (int i = 0; i < n; ++i) xa[i] = S(x[i], N, i);                                                       \
          for (int i = 0; i < r; ++i) ua[i] = S(u[i], N, n + i);                                                   \
          NS::rhs<S>(S(t), xa, NS::cast_parameters<S>(NS::parameters_from_array(p)), NS::inputs_from_array(ua), fa); \
          for (int i = 0; i < n; ++i) {                                                                            \
            for (int j = 0; j < n; ++j) J[i * n + j] = fa[i].derivatives()(j);                                     \
            for (int j = 0; j < r; ++j) B[i * r + j] = fa[i].derivatives()(n + j);                                 \
          }                                                                                                        \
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
          constexpr int n = NS::n_state, r = NS::n_inputs, N = n + r;                                              \
          using S = AD<N>;                                                                                         \
          S xa[n];                                                                                                 \
          for (int i = 0; i < n; ++i) xa[i] = S(x[i], N, i);                                                       \
          const S T = NS::kinetic_energy<S>(S(t), xa, NS::cast_parameters<S>(NS::parameters_from_array(p)),        \
                                            NS::cast_inputs<S>(NS::inputs_from_array(u)));                         \
          for (int i = 0; i < n; ++i) g[i] = T.derivatives()(i);                                                   \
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

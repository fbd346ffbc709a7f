// Numeric comparison with a stated tolerance; a failure prints both values and the residual
// (MuJoCo's tolerance helper, Drake's CompareMatrices).
#pragma once
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace maggi::test {

// |actual - expected| <= tol * (|expected| + scale): relative, with `scale` (the magnitude of the
// quantity's vector) guarding components that happen to be near zero.
inline bool close(double actual, double expected, double tol, double scale) {
  return std::abs(actual - expected) <= tol * (std::abs(expected) + scale);
}

inline double norm_inf(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s = std::max(s, std::abs(x));
  return s;
}

struct VectorMismatch {
  std::string text;
  bool ok = true;
};

// `scale` is the magnitude of the terms the quantity is computed from: a reaction that is a small
// difference of O(1) terms can only be as accurate as those terms.
inline VectorMismatch compare(const std::vector<double>& actual, const std::vector<double>& expected, double tol,
                              const std::string& what, double term_scale = 0) {
  VectorMismatch r;
  double scale = std::max(norm_inf(expected), term_scale);
  std::ostringstream os;
  os.precision(17);
  for (size_t i = 0; i < expected.size(); ++i) {
    if (!close(actual[i], expected[i], tol, scale) || !std::isfinite(actual[i])) {
      r.ok = false;
      os << what << "[" << i << "]: actual " << actual[i] << ", expected " << expected[i] << ", residual "
         << actual[i] - expected[i] << ", allowed " << tol * (std::abs(expected[i]) + scale) << "\n";
    }
  }
  r.text = os.str();
  return r;
}

}  // namespace maggi::test

#define MAGGI_CHECK_VECTORS(actual, expected, tol, what) MAGGI_CHECK_VECTORS_SCALED(actual, expected, tol, what, 0)
#define MAGGI_CHECK_VECTORS_SCALED(actual, expected, tol, what, scale)     \
  do {                                                                      \
    auto mismatch_ = ::maggi::test::compare((actual), (expected), (tol), (what), (scale)); \
    INFO(mismatch_.text);                                                   \
    CHECK(mismatch_.ok);                                                    \
  } while (0)

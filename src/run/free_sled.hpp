// Closed-form solution of the force-free Chaplygin sleigh (the `analytic: free_sled` scenes):
// m v^2 + I w^2 = 2h, v = c tanh(k t + u0), w = sgn(w0) sqrt(2h/I) sech(k t + u0),
// c = sqrt(2h/m), k = s sqrt(2hm)/I, u0 = atanh(v0/c), phi from the Gudermannian, x and y by
// Gauss-Kronrod quadrature of v cos(phi), v sin(phi) in long double
// (as shared/anchors/scipy/work_precision_sled.py, which uses 30-digit mpmath).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "run/scene.hpp"

namespace maggi::run {

struct FreeSled {
  long double m, I, s;                // I about the contact point
  long double x0, y0, phi0, v0, w0;
};

// The sled's data from a bound problem; nullopt (reason in *why) if the model's right-hand side
// is not the force-free sled's (checked numerically at a few states).
std::optional<FreeSled> free_sled_from(const Problem& pb, std::string* why);

// States [x, y, phi, v, w] at each time (times ascending, times[0] = t of the initial state),
// row-major (times.size() x 5).
std::vector<long double> free_sled_solution(const FreeSled& sled, const std::vector<double>& times);

}  // namespace maggi::run

// Internal pieces of the derive stage.
#pragma once
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "derive/derive.hpp"

namespace maggi::detail {

struct Symbols {
  int n = 0;
  GiNaC::symbol t;
  std::vector<GiNaC::symbol> q, qd, qdd;
};

std::vector<GiNaC::ex> euler_lagrange(const GiNaC::ex& T, const Symbols& s, std::vector<GiNaC::ex>* momenta);

// Rows of Eq. (19): coefficients a^k_i = d(row)/dq'_i and a^k_{n+1} = row at q' = 0.
// Returns false (and says where) when the row is not linear in the velocities.
bool linear_row(const GiNaC::ex& row, const Symbols& s, std::vector<GiNaC::ex>& coeffs, GiNaC::ex& offset);

}  // namespace maggi::detail

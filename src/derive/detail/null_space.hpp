// The null-space formulation's symbolic part (issue 6): everything the emitted code needs to
// project Maggi's equations numerically on a basis of the null space of a, with no symbolic solve
// of a and so no pivot that can vanish.
#pragma once
#include <ginac/ginac.h>

#include <vector>

#include "derive/derive.hpp"

namespace maggi::detail {

// Fills S.M, S.h, S.gamma, S.residual and the state description (speeds = the q' symbols) from
// E_i (already in S.E), Q, the model's constraint rows (S.rows, S.offsets) and the momenta
// p_i = dT/dq'_i.
void null_space_equations(MaggiSystem& S, const std::vector<GiNaC::ex>& momenta);

}  // namespace maggi::detail

// SUNDIALS CVODE (variable-order Adams-Moulton and BDF) on a bound Problem, in double only
// (SUNDIALS' realtype is double here). Called by integrate() for the cvode_* methods.
#pragma once
#include "run/integrate.hpp"
#include "run/stabilization.hpp"

namespace maggi::run {

// Fills `out` on the problem's grid (CVODE's own interpolant, CVodeGetDky inside CVode's
// CV_NORMAL mode, unless settings.dense is false: then it stops on every output time) and adds
// steps, rejected steps, rhs and Jacobian evaluations to `stats`. Throws IntegrationError.
// Baumgarte terms go into the rhs and Jacobian; projection goes through CVODE's own interface
// (CVodeSetProjFn: SUNDIALS 6.4 supports it for BDF only, so cvode_adams with projection is an error).
void integrate_cvode(const Problem& problem, const RunSettings& settings, Trajectory<double>& out,
                     RunStats& stats, Stabilizer<double>& stab);

}  // namespace maggi::run

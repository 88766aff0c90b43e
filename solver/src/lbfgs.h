// NLopt LD_LBFGS on a preconditioned problem. Both models hand over an objective in variables
// u in which the Gauss-Newton Hessian at the start is ~2 I (see affine.cpp and scalar.cpp), so
// that one set of tolerances suits every data set, whatever the field's magnitude.
//
// How the refinement ended is told twice: `termination` keeps NLopt's own result names for the
// record, `end_state` says in words whether the point is converged or only the best one found.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace rig::solver::internal {

// Returns the value at u and, when gradient is non-null, writes its gradient.
using Objective = std::function<double(const double* u, double* gradient)>;

struct LbfgsResult {
  std::vector<double> u;  // the best point seen over every run (never worse than the start)
  double value = 0;
  // NLopt's name of each run's result, in order, joined by " -> " (e.g. "FTOL_REACHED", or
  // "ROUNDOFF_LIMITED -> XTOL_REACHED" when a retry followed).
  std::string termination;
  std::string end_state;   // in words, never a bare NLopt code (SolverSummary::end_state)
  bool converged = false;  // a run met a convergence tolerance at the returned point
  int evaluations = 0;     // over every run
  int runs = 0;            // 1, or 2 when the retry ran
};

// Minimises from u = 0 with at most max_evaluations objective evaluations in all.
//
// LBFGS that ends with FAILURE or ROUNDOFF_LIMITED (NLopt's C++ API throws both) has, in our
// preconditioned problems, almost always stalled within round-off of the minimum: its line search
// cannot find a decrease that double precision resolves. It is then retried once with another
// local method, LD_SLSQP (dense BFGS), from the best point found, with what is left of the
// budget; if that does not converge either, the best point found (the start when nothing was
// better) is the answer and end_state says so. Non-finite values are left to the caller to
// refuse (the best point is only ever replaced by a finite, smaller value).
LbfgsResult minimise_lbfgs(int dimension, const Objective& objective, int max_evaluations);

// The end state of a refinement that was skipped (the closed form is the answer).
inline constexpr const char* kNotRefinedEndState = "closed form (not refined)";

}  // namespace rig::solver::internal

// NLopt LD_LBFGS on a preconditioned problem. Both models hand over an objective in variables
// u in which the Gauss-Newton Hessian at the start is ~2 I (see affine.cpp and scalar.cpp), so
// that one set of tolerances suits every data set, whatever the field's magnitude.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace rig::solver::internal {

// Returns the value at u and, when gradient is non-null, writes its gradient.
using Objective = std::function<double(const double* u, double* gradient)>;

struct LbfgsResult {
  std::vector<double> u;  // the best point seen (never worse than the start)
  double value = 0;
  std::string termination;  // NLopt's name of the result, e.g. "FTOL_REACHED"
  int evaluations = 0;
};

// Minimises from u = 0 with at most max_evaluations objective evaluations.
LbfgsResult minimise_lbfgs(int dimension, const Objective& objective, int max_evaluations);

}  // namespace rig::solver::internal

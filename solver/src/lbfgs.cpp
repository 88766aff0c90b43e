// NLopt LD_LBFGS driver. NLopt's C++ API throws on ROUNDOFF_LIMITED and FAILURE, which for a
// line-search quasi-Newton method mostly means "cannot improve further at double precision";
// we keep the best point seen and report the name instead.
#include "lbfgs.h"

#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

namespace rig::solver::internal {
namespace {

// Relative change of the (mean-per-reading) objective at which LBFGS stops.
constexpr double kFtolRel = 1e-13;
// Step in u at which LBFGS stops: u is in nT of RMS residual change per reading.
constexpr double kXtolAbs = 1e-7;

struct Tracker {
  const Objective* objective;
  std::vector<double> best_u;
  double best_value = std::numeric_limits<double>::infinity();
  int evaluations = 0;
};

double trampoline(unsigned n, const double* u, double* gradient, void* data) {
  auto* tracker = static_cast<Tracker*>(data);
  const double value = (*tracker->objective)(u, gradient);
  ++tracker->evaluations;
  if (value < tracker->best_value) {
    tracker->best_value = value;
    tracker->best_u.assign(u, u + n);
  }
  return value;
}

}  // namespace

LbfgsResult minimise_lbfgs(int dimension, const Objective& objective, int max_evaluations) {
  const auto n = static_cast<unsigned>(dimension);
  nlopt::opt opt(nlopt::LD_LBFGS, n);
  Tracker tracker{&objective, std::vector<double>(n, 0.0)};
  opt.set_min_objective(trampoline, &tracker);
  opt.set_ftol_rel(kFtolRel);
  opt.set_xtol_abs(kXtolAbs);
  opt.set_maxeval(max_evaluations);

  std::vector<double> u(n, 0.0);
  double value = 0;
  LbfgsResult result;
  try {
    const nlopt::result code = opt.optimize(u, value);
    result.termination = nlopt_result_to_string(static_cast<nlopt_result>(code));
  } catch (const nlopt::roundoff_limited&) {
    result.termination = "ROUNDOFF_LIMITED";
  } catch (const std::runtime_error&) {
    result.termination = "FAILURE";
  }
  if (tracker.evaluations == 0) {  // stopped before evaluating: the start is the answer
    tracker.best_value = objective(tracker.best_u.data(), nullptr);
  }
  result.u = tracker.best_u;
  result.value = tracker.best_value;
  result.evaluations = tracker.evaluations;
  return result;
}

}  // namespace rig::solver::internal

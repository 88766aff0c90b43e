// NLopt LD_LBFGS driver with one retry (LD_SLSQP) after a stall, and the end state in words.
#include "lbfgs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

namespace rig::solver::internal {
namespace {

// Relative change of the (mean-per-reading) objective at which a run stops.
constexpr double kFtolRel = 1e-13;
// Step in u at which a run stops: u is in nT of RMS residual change per reading.
constexpr double kXtolAbs = 1e-7;
// Evaluations the retry after a stall may use at most: in the models' problems it converges in
// well under 30 from LBFGS's best point; an objective it cannot improve must not take the
// whole budget.
constexpr int kRetryEvaluations = 100;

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

// One NLopt run from tracker->best_u (the best point so far) with at most `budget` evaluations;
// returns NLopt's name of its result. The C++ API throws on the negative results: caught here,
// where they are an expected end of a run, and turned back into their names.
std::string run(nlopt::algorithm algorithm, unsigned n, Tracker* tracker, int budget) {
  nlopt::opt opt(algorithm, n);
  opt.set_min_objective(trampoline, tracker);
  opt.set_ftol_rel(kFtolRel);
  opt.set_xtol_abs(kXtolAbs);
  opt.set_maxeval(budget);
  std::vector<double> u = tracker->best_u;
  double value = 0;
  try {
    return nlopt_result_to_string(static_cast<nlopt_result>(opt.optimize(u, value)));
  } catch (const nlopt::roundoff_limited&) {
    return "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    return "FORCED_STOP";
  } catch (const std::runtime_error&) {
    return "FAILURE";
  }
}

bool is_converged(const std::string& code) {
  return code == "SUCCESS" || code == "FTOL_REACHED" || code == "XTOL_REACHED" ||
         code == "FTOL_ABS_REACHED" || code == "STOPVAL_REACHED";
}

bool is_stall(const std::string& code) { return code == "FAILURE" || code == "ROUNDOFF_LIMITED"; }

// What a converging run's result says, for end_state.
std::string converged_words(const std::string& code) {
  if (code == "FTOL_REACHED") return "converged (relative tolerance of the cost reached)";
  if (code == "XTOL_REACHED") return "converged (step tolerance reached)";
  return "converged";
}

// Why a stalled run stopped, in words a person reads; `who` is "LBFGS" or "NLopt".
std::string stall_words(const std::string& code, const std::string& who) {
  return code == "ROUNDOFF_LIMITED" ? who + " ended with a round-off limit"
                                    : who + " could make no further progress (line search)";
}

std::string best_of(const Tracker& tracker, bool at_start) {
  if (at_start) {
    return "the fit is the start point: none of " + std::to_string(tracker.evaluations) +
           " evaluations improved on it";
  }
  return "the fit is the best of " + std::to_string(tracker.evaluations) + " evaluations";
}

}  // namespace

LbfgsResult minimise_lbfgs(int dimension, const Objective& objective, int max_evaluations) {
  const auto n = static_cast<unsigned>(dimension);
  const std::vector<double> start(n, 0.0);
  Tracker tracker{&objective, start};

  LbfgsResult result;
  const std::string first = run(nlopt::LD_LBFGS, n, &tracker, max_evaluations);
  std::string last = first;
  result.termination = first;
  result.runs = 1;
  const int left = max_evaluations - tracker.evaluations;
  const int retry_budget = std::min(left, kRetryEvaluations);
  if (is_stall(first) && retry_budget > 0 && std::isfinite(tracker.best_value)) {
    last = run(nlopt::LD_SLSQP, n, &tracker, retry_budget);
    result.termination += " -> " + last;
    result.runs = 2;
  }
  // The retry used up its own allowance, not the caller's: a stall, not the evaluation limit.
  const bool retry_exhausted = result.runs == 2 && last == "MAXEVAL_REACHED" && retry_budget < left;
  if (tracker.evaluations == 0) {  // stopped before evaluating: the start is the answer
    tracker.best_value = objective(tracker.best_u.data(), nullptr);
  }
  const bool at_start = tracker.best_u == start;

  result.converged = is_converged(last);
  if (result.converged) {
    result.end_state = converged_words(last);
    if (result.runs == 2) {
      result.end_state +=
          ", on a retry with SLSQP from the best point after " + stall_words(first, "LBFGS");
    }
  } else if (retry_exhausted) {
    result.end_state = "stopped at the best point found: " + stall_words(first, "LBFGS") +
                       ", and a retry with SLSQP did not converge within " +
                       std::to_string(retry_budget) + " evaluations; " + best_of(tracker, at_start);
  } else if (is_stall(last)) {
    result.end_state = "stopped at the best point found: " + stall_words(last, "NLopt") +
                       (result.runs == 2 ? " (LBFGS, then a retry with SLSQP)" : "") + "; " +
                       best_of(tracker, at_start);
  } else if (last == "MAXEVAL_REACHED") {
    result.end_state = "stopped at the evaluation limit (" + std::to_string(max_evaluations) +
                       "), not known to be converged; " + best_of(tracker, at_start);
  } else {
    result.end_state = "stopped at the best point found (NLopt result " + last + "); " +
                       best_of(tracker, at_start);
  }
  result.u = tracker.best_u;
  result.value = tracker.best_value;
  result.evaluations = tracker.evaluations;
  return result;
}

}  // namespace rig::solver::internal

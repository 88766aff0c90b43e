// How a plan's times and predicted uncertainty read on the terminal: `rig validate` and
// `rig design` print them alike.
#pragma once

#include <ostream>
#include <string>

#include "rig/procedures/plan.h"

namespace rig::cli {

// "moves 1 min 49 s, settling 24.0 s, sampling 48.0 s: 3 min 01 s"
std::string times(const procedures::TimeEstimate& t);

// The standard errors the design predicts, a line per unit, and the figures of merit.
void print_prediction(std::ostream& out, const procedures::Plan& plan);

}  // namespace rig::cli

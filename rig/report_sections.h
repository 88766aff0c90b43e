// Report sections that only some fits have (report_sections.cpp).
#pragma once

#include <ostream>

#include "rig/solver/fit.h"

namespace rig::cli {

void print_orthogonality(std::ostream& out, const solver::FitResult& r);
void print_lab_field(std::ostream& out, const solver::FitResult& r);
void print_composition(std::ostream& out, const solver::FitResult& r);

}  // namespace rig::cli

// Report sections that only some fits have, and the matrix and vector printing every section
// shares (report_sections.cpp).
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "rig/app/review/uncertainty.h"
#include "rig/solver/fit.h"

namespace rig::cli {

// "  M = [ 1.000  -0.002 ...]" over three rows, signs aligned; "  b = [..] nT".
void print_matrix(std::ostream& out, const std::string& name, const solver::Mat3& m, int decimals);
void print_vector(std::ostream& out, const std::string& name, const solver::Vec3& v, int decimals);

void print_orthogonality(std::ostream& out, const solver::FitResult& r);
void print_lab_field(std::ostream& out, const solver::FitResult& r);
void print_composition(std::ostream& out, const solver::FitResult& r);
// Each parameter's predicted and achieved standard error, and the 2x flag (report_uncertainty.cpp).
void print_uncertainty(std::ostream& out, const std::optional<app::UncertaintyCheck>& check);
void print_thermal(std::ostream& out, const solver::FitResult& r);  // report_thermal.cpp
void print_drift(std::ostream& out, const solver::FitResult& r);    // report_drift.cpp

}  // namespace rig::cli

#include "rig/procedures/procedure.h"

#include <cmath>
#include <numbers>

namespace rig::procedures {

namespace {

std::string location(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

std::string join(const std::vector<Diagnostic>& problems) {
  std::string out;
  for (const Diagnostic& d : problems) {
    if (!out.empty()) out += '\n';
    out += d.to_string();
  }
  return out;
}

}  // namespace

std::string Diagnostic::to_string() const { return location(file, line) + ": " + message; }

ProcedureError::ProcedureError(std::string file, int line, const std::string& message)
    : std::runtime_error(location(file, line) + ": " + message),
      file_(std::move(file)),
      line_(line),
      problems_{Diagnostic{file_, line_, message}} {}

ProcedureError::ProcedureError(std::vector<Diagnostic> problems)
    : std::runtime_error(join(problems)),
      file_(problems.empty() ? std::string() : problems.front().file),
      line_(problems.empty() ? 0 : problems.front().line),
      problems_(std::move(problems)) {}

Eigen::Vector3d LabField::direction() const {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  const double i = inclination_deg * kDegToRad;
  const double d = declination_deg * kDegToRad;
  // North-east-down components of a field dipping by the inclination below the horizontal.
  return Eigen::Vector3d(std::cos(i) * std::cos(d), std::cos(i) * std::sin(d), std::sin(i));
}

int Procedure::line_of(const std::string& key) const {
  const auto it = lines.find(key);
  return it == lines.end() ? 0 : it->second;
}

int Procedure::fit_model_line() const {
  const int model = line_of("fit.model");
  return model ? model : line_of("fit");
}

}  // namespace rig::procedures

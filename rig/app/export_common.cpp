#include "export_common.h"

#include <cstdio>
#include <stdexcept>

namespace rig::app::internal {

Correction deployed_correction(const solver::FitResult& r) {
  if (r.composition) return {r.composition->M, r.composition->b};
  return {r.M, r.b};
}

void require_correction(const db::FitRecord& fit, const char* format) {
  if (fit.result.model == solver::Model::kOrthogonality)
    throw std::invalid_argument(
        "fit " + std::to_string(fit.id) +
        " is an orthogonality fit: it has C but no correction to export as " + format +
        "; use --format json");
}

std::string exact(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string provenance(const Report& report) {
  const solver::FitResult& r = report.fit.result;
  return "session " + std::to_string(report.session.id) + ", fit " + std::to_string(report.fit.id) +
         " (" + std::string(solver::to_string(r.model)) + ", " +
         std::string(solver::to_string(r.loss)) +
         (r.composition ? ", composed with the sensor's own calibration" : "") + "), " +
         report.fit.created;
}

}  // namespace rig::app::internal

// What the export formats share (private to rig/app): the correction a deployed sensor applies
// and the refusal of fits that have none.
#pragma once

#include <string>
#include <vector>

#include "rig/app/export/export_formats.h"
#include "rig/app/review/report.h"
#include "rig/solver/fit.h"

namespace rig::app::internal {

// The correction a deployed sensor applies: the composed one when the fit has it.
struct Correction {
  const solver::Mat3& M;
  const solver::Vec3& b;
};
Correction deployed_correction(const solver::FitResult& r);

// Throws std::invalid_argument for an orthogonality fit (it has C but no correction).
void require_correction(const db::FitRecord& fit, const char* format);

// printf %.17g: the double round-trips.
std::string exact(double value);

// The first line of every exported text file: what it is, from which session and fit.
std::string provenance(const Report& report);

// The fit's standing as every file carries it (issue 23): one line for comments, and the
// name,value rows of the CSV format (its text quoted as CSV quotes).
std::string standing_comment(const db::FitRecord& fit);
std::vector<std::pair<std::string, std::string>> standing_rows(const db::FitRecord& fit);
std::string csv_field(const std::string& text);

// The raw reading behind one of the fit's readings (export_formats.h, RawReadings), by its
// label and set; throws std::invalid_argument naming the reading when the store has none.
const solver::Vec3& raw_of(const RawReadings& raw, const solver::ReadingResult& reading);

// Total-field errors of one correction over the fit's readings, against each reading's own
// truth: |F| for a paired fit (recovered from the stored error: T = |M (Fm - b)| - after), or
// the lab field's |B| for a composed correction.
struct ReadingTruth {
  const solver::ReadingResult* reading;
  const solver::Vec3* measured_nT;
  double truth_nT;
};
std::vector<ReadingTruth> reading_truths(const Report& report, const RawReadings& raw);

}  // namespace rig::app::internal

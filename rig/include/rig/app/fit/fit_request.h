// What a person asks of `rig fit` (or of the web form), turned into a FitRequest: options left
// unset fall back to the procedure the session ran (its [fit]), then to the defaults. Options
// the chosen model would ignore are refused, not silently dropped.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "rig/app/fit/session_fit.h"
#include "rig/app/review/report.h"

namespace rig::app {

// Named after the command line's options, which the messages quote.
struct FitChoices {
  std::optional<std::string> model;  // affine | scalar | attitude | orthogonality
  std::optional<std::string> loss;   // l2 | huber | cauchy
  std::optional<double> loss_scale_nT;
  std::optional<double> outlier_threshold;
  std::string orthogonality_file;  // --orthogonality C.toml
  std::optional<int64_t> orthogonality_from;
  std::string lab_field;  // "X,Y,Z" nT, table frame
  std::optional<int64_t> lab_field_from;
  std::optional<std::string> phase;
  std::string chain;                   // "+z,+x,+y"
  std::optional<std::string> compose;  // attitude | scalar
  bool no_cross_validation = false;
  bool include_unstable = false;        // also fit steps stored unstable
  std::optional<std::string> drift;     // reference | none (issue 28)
  std::optional<std::string> thermal;   // linear | quadratic (issue 31)
  std::optional<int64_t> test_session;  // evaluate on that session's readings too
};

// Throws std::invalid_argument for a malformed value or an option the model would ignore.
FitRequest fit_request(const FitChoices& choices, const db::SessionRecord& session);

// Fits the session, judges the fit (judge_fit: stored rejected with its reasons, or a
// candidate), stores it and returns its report.
Report fit_and_store(db::Store& store, int64_t session_id, const FitRequest& request);

// The same fit and verdict, stored nowhere (rig fit --dry-run): the report's fit has id 0.
Report fit_preview(const db::Store& store, int64_t session_id, const FitRequest& request);

}  // namespace rig::app

// Predicted beside achieved (issue 27): each parameter's standard error as the fit achieved it
// and as the profile's noise model predicts it for the session's own design (its attitudes as
// stored, the samples each step took, the model fitted). Shown by the report (text, JSON, HTML)
// and the certificate; computed here once for all of them.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/db/store.h"

namespace rig::app {

inline constexpr std::string_view kUnexplainedErrorText =
    "the rig has an error the noise model does not explain (drift, attitude error, motion)";

struct UncertaintyRow {
  std::string name;  // A11, M12, b3, ...
  std::string unit;  // "ppm" (entries of A or M) or "nT" (b)
  double predicted = 0;
  double achieved = 0;
  double ratio = 0;  // achieved / predicted
};

struct UncertaintyCheck {
  // Why there is no prediction ("" when there is one): an import has no profile, the profile
  // has no noise model, the model has no such prediction (orthogonality), too few attitudes.
  std::string missing;
  std::string basis;  // what the prediction assumed (the design's fields, samples, noise)
  std::vector<UncertaintyRow> parameters;
  double worst_ratio = 0;
  // worst_ratio > solver::kUnexplainedErrorRatio: kUnexplainedErrorText applies.
  bool unexplained = false;
  std::optional<double> predicted_test_after_rms_nT, achieved_test_after_rms_nT;
};

// From the session's stored profile (noise_nT, averaging_floor_nT, chain) and steps: the fit's
// attitudes (its outliers left out, as the fit left them), each with its step's sample count;
// the field there is the stored reference reading (paired models: the field the fit saw), or
// R^T B through the chain from the stored measured (else commanded) angles and the fit's lab
// field (attitude model). Never throws for what the session lacks: that is `missing`.
UncertaintyCheck check_uncertainty(const db::Store& store, const db::SessionRecord& session,
                                   const db::FitRecord& fit);

// {"missing": null or text, "basis", "parameters": [{"name", "unit", "predicted", "achieved",
// "ratio"}], "worst_ratio", "unexplained", "flag": null or kUnexplainedErrorText,
// "predicted_test_after_rms_nT", "achieved_test_after_rms_nT"}.
nlohmann::json uncertainty_json(const UncertaintyCheck& check);

// The rows every renderer prints (text, HTML report, certificate): name, predicted, achieved,
// "achieved / predicted" as "1.04x", unit; the figures to 3 significant digits.
std::vector<std::vector<std::string>> uncertainty_rows(const UncertaintyCheck& check);
inline constexpr std::string_view kUncertaintyHeaders[] = {"parameter", "predicted", "achieved",
                                                           "achieved/predicted", "unit"};

// "3.1x predicted: the rig has an error ..." or "" when the fit is within the noise model's 2x.
std::string unexplained_error_text(const UncertaintyCheck& check);

// "Test after-RMS: predicted 1.2 nT, achieved 1.3 nT" or "" without test attitudes.
std::string test_after_rms_text(const UncertaintyCheck& check);

}  // namespace rig::app

// A batch's review (issue 29): one row per sensor of a batch run, what `rig batch ID` and
// `/batches/ID` render, and the batch-wide acceptance `rig accept --batch ID` does.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rig/db/store.h"

namespace rig::app {

// A sensor whose parameter lies further than this many robust standard deviations (1.4826
// MAD, at least kOutlierFloorNt) from its siblings' median is an outlier of the batch.
inline constexpr double kOutlierSigmas = 5.0;
inline constexpr double kOutlierFloorNt = 1.0;

struct BatchRow {
  std::string slot;
  std::optional<std::string> serial;
  int64_t session_id = 0;
  db::SessionStatus status = db::SessionStatus::kCreated;
  std::optional<std::string> status_reason;
  // The fit it would export: the accepted one, else the latest; none before any fit.
  std::optional<db::FitRecord> fit;
  std::string verdict;  // the fit's standing ("candidate", "accepted", ...), or why none
  // Key parameters of the fit: b (nT) and after RMS (nT).
  std::optional<solver::Vec3> offset_nT;
  std::optional<double> after_rms_nT;
  // "b_x 412.0 nT (batch median 35.2)" for each parameter far from the siblings'.
  std::vector<std::string> outliers;
};

struct BatchView {
  db::BatchRecord batch;
  std::vector<BatchRow> rows;
};

// Throws db::NotFound for an unknown batch.
BatchView batch_view(const db::Store& store, int64_t batch_id);
nlohmann::json batch_json(const BatchView& view);

// Where a session sits in a batch: the batch, and the slot its sensor was in. None for a
// session not in one.
struct BatchPlace {
  int64_t batch_id = 0;
  std::string slot;
};
std::optional<BatchPlace> batch_place(const db::Store& store, int64_t session_id);

struct BatchAcceptance {
  std::vector<db::FitRecord> accepted;  // candidates that passed their gates, now accepted
  // The others, one line each: "slot3 (SN-C) session 7: rejected: after RMS 12 nT > 5 nT".
  std::vector<std::string> left;
};
// Accepts, by `by`, every member's latest fit that is a candidate having passed its gates (one
// already accepted stays so); lists the rest with why.
BatchAcceptance accept_batch(db::Store& store, int64_t batch_id, const std::string& by);

}  // namespace rig::app

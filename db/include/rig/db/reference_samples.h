// The reference magnetometer's samples of a session (issue 28; schema v11): what a fixed
// magnetometer beside the rig read through the run, so that the fit can take the lab field's
// drift out. A sample without a field is a read that failed: the reference was not there then.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "rig/db/store.h"
#include "rig/solver/reading.h"

namespace rig::db {

struct ReferenceSample {
  int64_t time_us = 0;                   // UTC, microseconds since 1970
  std::optional<solver::Vec3> field_nT;  // none: the reference did not answer
};

// Stores samples of the session, in one transaction, or inside the caller's (the step's). A
// sample at a time already stored for the session is the same instant read twice: kept once.
void add_reference_samples(Store& store, int64_t session_id,
                           std::span<const ReferenceSample> samples);
// In time order. NotFound for an unknown session.
std::vector<ReferenceSample> reference_samples(const Store& store, int64_t session_id);

struct ReferenceSummary {
  int64_t samples = 0;   // with a field
  int64_t failures = 0;  // reads that failed
  std::optional<int64_t> first_us, last_us;
};
ReferenceSummary reference_summary(const Store& store, int64_t session_id);

}  // namespace rig::db

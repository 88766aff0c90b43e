// What `rig fit`, `rig run` and `rig demo` share: turning a stored session into the inputs of
// one of the solver's models, fitting it, and nothing else (no printing, no storing).
//
//   affine, scalar  the session's reference/carrier pairs (Store::reading_pairs)
//   attitude        one phase's readings against the lab field rotated into the sensor frame
//                   through the kinematic chain: F = R^T B_lab
//   orthogonality   the plane-scan steps (labels scan-<axis>-f|b<angle>, procedures/plane_scan.h)
//   scalar --thermal one phase's readings against the lab field's total |B_lab|, as the attitude
//                   model reads them (issue 31): a paired reference is this sensor's own reading
//                   at the same temperature, so its total carries the tempcos the fit is after
//
// The rig profile behind a session is the one stored with it (a run): it gives the kinematic
// chain and the site's field. An import has none and borrows none: the attitude model and
// --compose on an import need --lab-field / --lab-field-from and --chain.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rig/db/store.h"
#include "rig/drivers/profile.h"
#include "rig/procedures/procedure.h"
#include "rig/solver/fit.h"
#include "rig/solver/reading_columns.h"

namespace rig::app {

// Where the attitude model's lab field comes from.
struct LabFieldChoice {
  std::optional<solver::Vec3> given_nT;  // --lab-field X,Y,Z
  std::optional<int64_t> from_session;   // --lab-field-from SESSION: estimated from its readings
};

// `rig fit --drift` (issue 28): the lab field's drift taken out by the reference magnetometer
// logged through the run (the default when the session has its samples), by the revisits of
// one attitude (`[drift] revisit_every`: the default when they were run and no reference was
// logged), or not.
enum class DriftChoice { kDefault, kReference, kRevisits, kNone };

struct FitRequest {
  solver::FitOptions options;                 // model, loss, ...; C when given as a file
  std::optional<int64_t> orthogonality_from;  // C from that session's latest orthogonality fit
  LabFieldChoice lab_field;
  std::optional<std::string> phase;  // attitude: which phase (default: carrier, else the only)
  std::optional<drivers::KinematicChain> chain;  // default: the session's profile's
  // Also fit the sensor's own calibration (attitude or scalar) on the reference phase and
  // compose it with the carrier compensation (affine fits only).
  std::optional<solver::Model> compose;
  // Also fit steps stored unstable (left out by default: issue 9).
  bool include_unstable = false;
  DriftChoice drift = DriftChoice::kDefault;
  // The quality gates beyond "not worse than before" (the procedure's [acceptance]).
  procedures::Acceptance acceptance;
  // `rig fit --test-session` (issue 31): the fit's test set is that session's readings (the same
  // model's inputs), each corrected at its own temperature when the fit is thermal.
  std::optional<int64_t> test_session;
};

// The attitude model and the scalar model across temperature: one phase against the lab field.
inline bool reads_lab_field(const solver::FitOptions& options) {
  return options.model == solver::Model::kAttitude ||
         (options.model == solver::Model::kScalar && options.thermal);
}

struct SessionFit {
  solver::FitOptions options;  // as used: with C and the lab field filled in
  solver::FitResult result;
  // The stored pairs a paired fit was made from: the store then keeps it compactly.
  std::optional<db::PairSource> pairs;
  // When `pairs` is set, those pairs as the fit read them, in the order of result.readings: what
  // the fit's summary draws each reading's field from (review/report_summary.h).
  solver::ReadingColumns fitted;
};

// What the procedure's [fit] asks for (its options and FitSources).
FitRequest procedure_request(const procedures::Procedure& procedure);

// The sessions a procedure's [fit] names (orthogonality_from, lab_field_from) exist and can
// give what is asked of them, so that a run does not find out after its last step. Throws
// std::invalid_argument naming the procedure and the session.
void check_fit_sources(const db::Store& store, const procedures::Procedure& procedure);

// Throws std::invalid_argument (exit 2) for a request the session cannot serve (no pairs, no
// such phase, no lab field, no orthogonality fit in the named session), solver::DataError when
// the data cannot determine the model, db::NotFound for unknown sessions.
SessionFit fit_session(const db::Store& store, int64_t session_id, const FitRequest& request);

// The fit's warning that the lab field moved more than the noise over the run and no drift
// correction was applied (issue 28), for the front ends to say on their own (rig fit's stderr).
std::optional<std::string> uncorrected_drift_warning(const solver::FitResult& result);

// "+z,+x,+y" <-> chain; nullopt when malformed.
std::optional<drivers::KinematicChain> parse_chain(const std::string& text);
std::string chain_text(const drivers::KinematicChain& chain);

}  // namespace rig::app

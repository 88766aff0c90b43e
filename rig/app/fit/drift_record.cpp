// The fit's drift record (drift_record.h).
#include "fit/drift_record.h"

namespace rig::app {

solver::DriftRecord drift_record(const DriftOutcome& drift) {
  solver::DriftRecord out;
  out.correction = !drift.applied ? "none" : drift.revisits ? "revisits" : "reference";
  out.moved_nT = drift.moved_nT;
  if (drift.revisits) {
    // The revisits' estimate has no noise model of its own (the visits' scatter is in the
    // fit's residual): no reference term for the certificate.
    out.figures["readings_left_out"] = drift.left_out;
    return out;
  }
  out.reference_logged = drift.logged;
  if (drift.logged) out.reference_noise_nT = drift.reference_noise_nT;
  if (drift.applied) out.correction_sigma_nT = drift.correction_sigma_nT;
  out.without_reference = drift.without_reference;
  out.scalar_only = drift.scalar_only;
  return out;
}

void add_uncorrected_comparison(const db::Store& store, int64_t session_id,
                                const FitRequest& request, solver::FitResult& result) {
  if (!result.drift || !solver::drift_corrected(*result.drift)) return;
  FitRequest without = request;
  without.drift = DriftChoice::kNone;
  const SessionFit uncorrected = fit_session(store, session_id, without);
  result.drift->uncorrected_fit_set = uncorrected.result.fit_set;
  result.drift->uncorrected_test_set = uncorrected.result.test_set;
}

}  // namespace rig::app

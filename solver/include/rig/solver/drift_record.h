// What a fit did about the lab field's drift (issue 28), stored with the fit so that the
// report, the exports and the certificate read it rather than work it out again. A value type
// (db stores it in the fit's result); the corrections themselves are in drift.h.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "rig/solver/statistics.h"

namespace rig::solver {

struct DriftRecord {
  // The correction applied, as `rig fit --drift` names it: "none", "reference", "revisits", or
  // whatever a later method is called. Readers show the name as given.
  std::string correction = "none";
  bool reference_logged = false;  // the session has reference magnetometer samples
  double moved_nT = 0.0;          // how far the field moved over the run (0: not known)
  // The reference's own noise per axis, and what remains of it in a corrected reading (the
  // smoothed reference's sigma per axis): the certificate's term for the correction.
  std::optional<double> reference_noise_nT;
  std::optional<double> correction_sigma_nT;
  int without_reference = 0;  // readings left uncorrected: a gap in the reference
  int scalar_only = 0;        // readings left uncorrected: a reference total only
  // Any other figure a correction stores with it (name -> value), shown as given.
  std::map<std::string, double> figures;
  // The same fit made again without the correction (--drift none), when one was applied: its
  // sets' before/after, for the report's table with and without the correction.
  std::optional<SetSummary> uncorrected_fit_set;
  std::optional<SetSummary> uncorrected_test_set;
};

// A correction was applied (anything but "none").
inline bool drift_corrected(const DriftRecord& d) { return d.correction != "none"; }

}  // namespace rig::solver

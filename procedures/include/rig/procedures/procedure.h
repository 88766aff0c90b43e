// A procedure file (TOML, DESIGN.md "Procedure file"): the phases, the sampling rule, the
// attitudes and the model to fit at the end. Parsed once, validated at the boundary, then
// handed to the planner and the run engine as plain data.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rig/drivers/kinematics.h"
#include "rig/solver/fit.h"
#include "rig/solver/reading.h"

namespace rig::procedures {

// One problem found in a procedure (an error or a warning), where it was written.
struct Diagnostic {
  std::string file;
  int line = 0;  // 0 when the problem has no single line
  std::string message;

  std::string to_string() const;  // "file:line: message"
};

// A problem in a procedure file: what() is "file:line: what is wrong" (exit 2). When several
// problems were found at once, what() holds one such line per problem and problems() has them
// all; file() and line() are the first one's.
class ProcedureError : public std::runtime_error {
 public:
  ProcedureError(std::string file, int line, const std::string& message);
  explicit ProcedureError(std::vector<Diagnostic> problems);  // problems must not be empty
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  const std::vector<Diagnostic>& problems() const noexcept { return problems_; }

 private:
  std::string file_;
  int line_;
  std::vector<Diagnostic> problems_;
};

// One phase of the run, e.g. `reference` (no carrier) then `carrier` (carrier in place).
struct Phase {
  std::string name;
  std::map<std::string, bool> fixture_outputs;  // set before the phase's first move
  std::optional<std::string> prompt;            // the operator confirms this before the phase
  int line = 0;                                 // its [[phase]] header, for messages
};

struct SamplingRule {
  int samples_per_attitude = 10;
  double rate_hz = 10.0;                            // sampling rate the engine paces reads at
  std::chrono::milliseconds settle_time{500};       // in-position held this long before sampling
  std::chrono::milliseconds settle_timeout{60000};  // in-position (and settle) within this
  std::optional<double> max_stddev_nT;              // per axis; unstable samples are retaken
  int retries = 2;                                  // extra sampling attempts when unstable
};

enum class Ordering { kAsWritten, kShortestTime };

// `order` (issue 27): how the phases meet the attitudes. By phase (the default): every
// attitude in the first phase, then every attitude in the next (two tours for the paired
// method). Per attitude: at each attitude every phase in turn, the fixture switched between
// them (one tour, and a reading's reference taken seconds before it); only for a fixture that
// switches in seconds (the profile's `[fixture] switch_s`) and phases without a prompt.
enum class PhaseOrder { kByPhase, kPerAttitude };
const char* to_string(PhaseOrder order);  // "by-phase", "per-attitude": as the file writes it

// One attitude to visit, in the plan's order; every phase visits the same attitudes.
struct PlannedAttitude {
  std::string label;
  solver::ReadingSet set = solver::ReadingSet::kFit;
  drivers::Attitude attitude;
  int line = 0;  // where it was written or generated, for messages
};

// `[[generate]] kind = "sphere"`: a near-uniform cover of `count` sensor directions. Which
// attitudes reach them depends on the rig's limits and kinematic chain, so plan() resolves it
// (generators.h, sphere_cover()).
struct SphereGenerator {
  int count = 0;
  std::string prefix = "s";  // labels s01, s02, ...
  solver::ReadingSet set = solver::ReadingSet::kFit;
  int line = 0;
  std::size_t position = 0;  // its attitudes go before Procedure::attitudes[position]
};

// `[[generate]] kind = "plane-scan"`: the sensor turned about each of `axes` through 360
// degrees in steps of `step_deg` (and back), for the orthogonality model. How the rig turns
// each axis depends on its chain and limits, so plan() resolves it (plane_scan.h).
struct PlaneScanGenerator {
  double step_deg = 30.0;    // 360 / step_deg is a whole number
  std::string axes = "xyz";  // sensor axes, scanned in this order, no repeats
  bool backward = true;      // the return pass 360 - step .. 0, for hysteresis
  solver::ReadingSet set = solver::ReadingSet::kFit;
  int line = 0;
  std::size_t position = 0;  // its attitudes go before Procedure::attitudes[position]

  int points_per_axis() const noexcept;  // forward 0..360 inclusive, plus the return pass
};

// `[holdout] random = N, seed = S`: N fit attitudes, chosen by a seeded shuffle that gives the
// same choice on every platform, become test attitudes. Without it the sets are as written.
struct RandomHoldout {
  int count = 0;
  std::uint64_t seed = 0;
  int line = 0;
};

// Nominal direction of the lab's field, in the table frame (x: heading zero, horizontal;
// z: down, along the outer axis at the zero attitude). Only the direction matters: it is
// what the sphere cover and the conditioning check rotate into the sensor frame. The default
// inclination of 60 degrees is a generic mid-latitude field (the paper's lab, Shijiazhuang at
// ~38 N, sees one in the mid-50s); any value well away from 0 and 90 behaves alike.
struct LabField {
  double inclination_deg = 60.0;
  double declination_deg = 0.0;

  Eigen::Vector3d direction() const;  // unit vector, table frame
};

// [fit] keys naming where the fit's other inputs come from; `rig` resolves the sessions
// against the store when it fits (rig fit's --orthogonality-from, --lab-field-from, --compose).
struct FitSources {
  std::optional<std::int64_t> orthogonality_from;  // session whose orthogonality fit gives C
  std::optional<std::int64_t> lab_field_from;      // session to estimate the lab field from
  std::optional<solver::Model> compose;            // the sensor's own model: attitude or scalar
};

// [acceptance]: what a fit of this procedure must meet to be accepted. A fit that breaks a
// limit (or is worse after than before on any set) is stored rejected with the reasons, and
// export refuses it (rig::app::judge_fit).
struct Acceptance {
  std::optional<double> max_after_rms_nT;  // on the fit set, the test set and cross-validated
  std::optional<double> max_abs_error_nT;  // the largest |after| of any reading not an outlier
  std::optional<double> max_condition;     // of the fit's design (FitResult::condition_number)
  std::optional<double> min_coverage;      // 0..1: share of the sphere the field directions cover
};

// `[temperature]` (issue 31): the attitude sequence is run at each point in turn, once the
// chamber's air and the sensor have met the soak rule there. A point that does not soak within
// `timeout` stops the run with that said; nothing is sampled out of soak.
//   points = [-20, 20, 60]; soak = { within_C = 0.2, for_min = 5 }; timeout_min = 120
struct TemperaturePlan {
  std::vector<double> points_c;
  std::optional<double> within_c;            // none: the profile's [chamber] soak
  std::optional<std::chrono::seconds> hold;  // none: the profile's
  std::chrono::seconds timeout{7200};        // per point, from its setpoint to soaked
  int line = 0;
};

// `[drift] revisit_every = N, revisit = "label"` (issue 28): each phase returns to one fixed
// attitude (the first written, or the one labelled) every N steps, and at its start and end, so
// that the fit can tell the lab field's drift from the repeats (revisits.h).
struct Revisits {
  int every = 0;
  std::optional<std::string> label;  // none: the first attitude in written order
  int line = 0;
};

struct Procedure {
  std::string name;
  std::filesystem::path source;
  std::string text;  // as read: stored with the session
  std::vector<Phase> phases;
  SamplingRule sampling;
  std::vector<PlannedAttitude> attitudes;  // explicit + generated, holdout applied, unordered
  Ordering ordering = Ordering::kAsWritten;
  PhaseOrder phase_order = PhaseOrder::kByPhase;
  solver::FitOptions fit;  // the model to fit at the end and its options
  FitSources fit_sources;
  Acceptance acceptance;
  std::optional<TemperaturePlan> temperature;
  std::optional<Revisits> revisits;
  // `database_wait_s`: how long a step's commit waits for another program's write lock on the
  // database (a `rig import` of many readings, one suspended with Ctrl-Z), the table at rest,
  // before the run fails (issue 24).
  std::chrono::milliseconds database_wait{60000};

  // Added by the planner's side (see plan.h): the engine should take its attitudes from
  // plan(), which resolves these and orders each phase.
  //
  // `attitudes` above is complete (generated and holdout applied) only when
  // needs_profile() is false; otherwise the random holdout is also applied by plan().
  std::vector<SphereGenerator> sphere_generators;
  std::vector<PlaneScanGenerator> plane_scan_generators;
  std::optional<RandomHoldout> holdout;
  LabField lab_field;
  // Line of some keys, for messages: "name", "fit", "fit.model", "holdout", "sampling", ...
  std::map<std::string, int> lines;

  bool needs_profile() const noexcept {
    return !sphere_generators.empty() || !plane_scan_generators.empty();
  }
  int line_of(const std::string& key) const;  // 0 when not written
  // Where a problem with the fit's model is reported: `fit.model`, else `[fit]`, else 0.
  int fit_model_line() const;
};

// Parses and checks a procedure on its own (limits, fixture outputs and the model's needs are
// checked against a profile by plan(), plan.h). Throws ProcedureError listing every problem.
Procedure parse_procedure(const std::string& text, const std::string& source_name);
Procedure load_procedure(const std::filesystem::path& path);

}  // namespace rig::procedures

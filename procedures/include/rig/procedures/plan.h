// Planning a procedure for one rig: resolve the generators that need the rig, check every
// attitude against the rig's limits and the model's needs, order each phase and estimate how
// long everything takes. `rig validate` prints a Plan; the run engine walks one.
//
// Time model per step (motion.h): move (slowest axis' trapezoid), then settle (the sampling
// rule's dwell, counted in full), then sampling (samples / rate). Phase 1 starts at the home
// attitude (0, 0, 0); every later phase starts where the one before ended (no homing between
// phases). Retries of unstable samples are not counted.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rig/drivers/profile.h"
#include "rig/procedures/motion.h"
#include "rig/procedures/procedure.h"
#include "rig/solver/prediction.h"

namespace rig::procedures {

struct TimeEstimate {
  double move_s = 0.0;
  double settle_s = 0.0;
  double sample_s = 0.0;
  double soak_s = 0.0;  // reaching and soaking at each temperature point (issue 31)
  // Waiting for the fixture's switch (the profile's `[fixture] switch_s`) beyond the move and
  // the settling it overlaps (issue 27).
  double switch_s = 0.0;

  double total_s() const noexcept { return move_s + settle_s + sample_s + soak_s + switch_s; }
  TimeEstimate& operator+=(const TimeEstimate& other) noexcept;
};

struct PlanStep {
  PlannedAttitude target;       // label, set, attitude as written or generated, line
  drivers::Attitude commanded;  // what to command: target.attitude, continuous axes unwrapped
                                // so that the table goes the way the estimate assumed
  TimeEstimate estimate;
};

struct PhasePlan {
  Phase phase;
  drivers::Attitude start;      // where the table is when the phase begins (commanded angles)
  std::vector<PlanStep> steps;  // run order
  TimeEstimate total;
  double as_written_move_s = 0.0;  // the same phase's moves in written order, for comparison
};

// The attitudes' fitness for the model, computed from nominal field directions
// (R^T lab_field) through the rig's kinematic chain.
struct DesignCheck {
  int fit_attitudes = 0;  // fit-set attitudes (after the holdout)
  int test_attitudes = 0;
  int distinct_fit = 0;         // fit attitudes with distinct rotations
  int required_fit = 0;         // the model's minimum: affine 4, scalar 9
  double condition_number = 0;  // of the model's design with unit-norm columns (as the solver)
  // The parameters' standard errors and the test after-RMS this design predicts (solver
  // prediction.h), from the profile's [magnetometer] noise_nT and averaging_floor_nT, the
  // samples per attitude and the lab field: none without a noise model, for a plane scan, or
  // when the design cannot determine the model. `prediction_basis` says what it assumed.
  std::optional<solver::Prediction> prediction;
  std::string prediction_basis;
};

// A step's sampling with every magnetometer of a profile of several (issue 29): each tick
// reads them all (magnetometer_bus.h), in `modbus_requests` requests taking about `read_s`.
struct BatchSampling {
  std::size_t sensors = 0;
  std::size_t modbus_requests = 0;
  std::size_t serial_line_sensors = 0;  // they stream; read without a request
  double read_s = 0.0;                  // one tick's requests
  double tick_s = 0.0;                  // 1 / the sampling rate
  double window_s = 0.0;                // samples_per_attitude ticks
  double sampling_s = 0.0;              // what a step's sampling takes: the window, or longer
};

// The revisits `[drift]` inserted (revisits.h): of which attitude, how often, and what they
// add to the run (counted in `total`).
struct RevisitSummary {
  std::string label;
  int every = 0;
  int visits = 0;  // over every phase
  TimeEstimate time;
};

struct Plan {
  std::string procedure_name;
  std::string procedure_file;
  std::string profile_name;
  Ordering ordering = Ordering::kAsWritten;
  // Per attitude: every phase has the same steps in the same order, the first phase's with
  // the moves, the others' at the attitude just reached; run_phases() interleaves them.
  PhaseOrder phase_order = PhaseOrder::kByPhase;
  std::vector<PlannedAttitude> attitudes;  // resolved, holdout applied, written order
  std::vector<PhasePlan> phases;
  TimeEstimate total;
  DesignCheck design;
  std::vector<Diagnostic> warnings;
  // The procedure's temperature points, with the soak rule resolved against the profile's
  // [chamber]: the phases run once per point (run_phases), and `total` counts them all and
  // the soaks (temperature_points.h).
  std::optional<TemperaturePlan> temperature;
  drivers::SoakRule soak;
  std::optional<BatchSampling> batch_sampling;  // a profile of several magnetometers
  std::optional<RevisitSummary> revisits;
};

// Everything plan() finds: the plan when there is no error, and every error and warning.
struct PlanOutcome {
  std::optional<Plan> plan;
  std::vector<Diagnostic> errors;
  std::vector<Diagnostic> warnings;
};

// Never throws for a problem of the procedure: it is an error in the outcome.
PlanOutcome check_plan(const Procedure& procedure, const drivers::RigProfile& profile);

// The run engine's entry point: the plan, or ProcedureError listing every error.
Plan plan(const Procedure& procedure, const drivers::RigProfile& profile);

// Resolves generators and the holdout: the full attitude list in written order. Throws
// ProcedureError.
std::vector<PlannedAttitude> resolve_attitudes(const Procedure& procedure,
                                               const drivers::RigProfile& profile);

// Steps (with estimates and commanded angles) for visiting `order` of `attitudes` from
// `start` under `procedure.sampling`.
std::vector<PlanStep> estimate_steps(const std::vector<PlannedAttitude>& attitudes,
                                     const drivers::Attitude& start, const SamplingRule& sampling,
                                     const AxisLimitsSet& limits);

// "1 h 02 min 05 s", "3 min 20 s", "12.5 s".
std::string format_duration(double seconds);

// A run's time left (issue 26), for the console and the live page alike: the plan's estimate
// of the steps to come scaled by how the steps done kept to theirs (measured time over their
// estimate; 1 before any), bounded to [0.25, 4] so that one odd step cannot swing it wildly.
// Homing and operator prompts belong in none of the three.
double scaled_estimate_s(double estimate_s, double done_measured_s, double done_estimate_s);

}  // namespace rig::procedures

// Designing a procedure for an uncertainty (issue 27, `rig design`): the attitudes, and the
// samples at each, that reach a target standard error in the least rig time, or the least
// uncertainty within a number of minutes.
//
// - Candidates: a grid of attitudes inside the profile's limits (kDesignLimitMargin_deg in from
//   each end; a continuous axis all the way round), each with the field it shows the sensor
//   (R^T B, the kinematic chain, the prediction's lab field).
// - Selection, for each number of fit attitudes from the model's minimum plus 4 (redundancy, so
//   that outliers are still found) upwards: a Fedorov-style exchange (Fedorov 1972, "Theory of
//   optimal experiments"; here the best single swap of a chosen attitude for a candidate, repeated
//   until none improves) on the model's information matrix (solver point_information()), whose
//   objective is the rig time the set needs: at the target, its tour's move time (a
//   nearest-neighbour tour, the planner's motion model), settling and the samples that the target
//   then needs; within minutes, the worst standard error at the samples the time leaves.
// - Each number's best set is then planned for real (check_plan(): the planner's shortest-time
//   order of both tours, settle times) and its samples per attitude chosen as the fewest that meet
//   the target in the exact prediction (DesignCheck::prediction), up to the averaging floor; the
//   fastest (or, within minutes, the least uncertain) wins.
// - `test` held-out attitudes are added, each the candidate whose direction is furthest from the
//   fit set's and the other test attitudes' (so they cover what the fit does not).
// - A paired design on a profile whose fixture switches in seconds (`[fixture] switch_s`) is
//   planned in both orders, two tours and per attitude (procedure.h PhaseOrder), and takes the
//   faster; a manual fixture keeps two tours. Design::order_reason says which and why.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rig/drivers/profile.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"

namespace rig::procedures {

inline constexpr double kDesignLimitMargin_deg = 0.5;  // the sphere cover keeps as much
// Without an averaging floor, samples per attitude stop here (a minute at 10 Hz): more is a
// design nobody would run.
inline constexpr int kDesignMaxSamples = 600;
inline constexpr int kDesignExtraAttitudes = 8;  // fit-set sizes tried above the minimum
// The sizes stop early once this many in a row after the best have not bettered it (the rig time
// grows with the attitudes once the samples per attitude are few).
inline constexpr int kDesignPatience = 3;

struct DesignTarget {
  // Standard errors to reach: the worst of b (nT) and the worst entry of A or M (ppm); either may
  // be absent (then it does not constrain).
  std::optional<double> offset_nT;
  std::optional<double> matrix_ppm;
  // Or the rig time to stay within: the least worst standard error it allows, b and the matrix
  // counted alike as the field error they cause (a matrix entry times |B|, in nT).
  std::optional<double> minutes;
};

struct DesignRequest {
  solver::Model model = solver::Model::kAffine;  // affine, scalar or attitude
  DesignTarget target;
  int test_attitudes = 2;
  SamplingRule sampling;  // rate, settle and stability; samples_per_attitude is chosen
  std::string name = "design";
};

// One fit-set size's best, as tried (for the design's provenance).
struct DesignTrial {
  int fit_attitudes = 0;
  int samples = 0;     // 0: this size cannot meet the target (or fit the minutes)
  double total_s = 0;  // planned rig time at those samples
  double worst_offset_nT = 0;
  double worst_matrix_ppm = 0;
};

struct Design {
  Procedure procedure;  // explicit attitudes, both sets; ordering shortest-time
  Plan plan;            // check_plan() of it on the profile, with its prediction
  int candidates = 0;   // attitudes the grid offered
  std::vector<DesignTrial> trials;
  std::string order_reason;  // the phase order chosen, and why: "per-attitude: one tour ..."
};

// Throws std::invalid_argument for a request it cannot serve (orthogonality model, no target, a
// profile without [magnetometer] noise_nT) and when no design within the limits, the sizes tried
// and the samples allowed meets the target or fits the minutes: the message says the best one.
Design design_procedure(const DesignRequest& request, const drivers::RigProfile& profile);

// The noise a prediction assumes (`rig validate`, `rig design`, and a report's predicted beside
// achieved): the profile's [magnetometer] model, which must have noise_nT (std::bad_optional_access
// otherwise), and for the paired models (affine, scalar) the reference phase's too (errors in
// variables).
solver::DesignNoise prediction_noise(solver::Model model, const drivers::RigProfile& profile);

}  // namespace rig::procedures

// How well a set of attitudes determines the model (plan.h, DesignCheck).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rig/drivers/profile.h"
#include "rig/procedures/design.h"
#include "rig/procedures/plan.h"
#include "toml_fields.h"

namespace rig::procedures::internal {

// Errors: too few distinct fit attitudes for the model, a degenerate design. Warnings: a
// condition number above the procedure's fit.condition_warning.
DesignCheck check_design(const Procedure& procedure, const std::vector<PlannedAttitude>& attitudes,
                         const drivers::RigProfile& profile, Problems& errors, Problems& warnings);

// Model orthogonality (scan_design_check.cpp): a plane scan about each of x, y and z in the fit
// set, each with at least solver::kMinDistinctAngles distinct angles and no gap over
// solver::kMaxAngleGapDeg; the condition number is the worst scan's sinusoid design
// [1 cos sin] (solver fit_sinusoid()). Warns when the lab field lies near a scan axis.
DesignCheck check_scan_design(const Procedure& procedure,
                              const std::vector<PlannedAttitude>& attitudes,
                              const drivers::RigProfile& profile, Problems& errors,
                              Problems& warnings);

// The rotations (attitude_rotation(), profile's chain) of the fit attitudes, in order; counts
// the fit and test attitudes into `check`.
std::vector<Eigen::Matrix3d> fit_rotations(const std::vector<PlannedAttitude>& attitudes,
                                           const drivers::RigProfile& profile, DesignCheck& check);

// The field the prediction rotates into the sensor frame: the profile's surveyed [site] field
// when it has one, else the procedure's direction at a typical 50 000 nT; `basis` says which.
Eigen::Vector3d prediction_field(const Procedure& procedure, const drivers::RigProfile& profile,
                                 std::string& basis);

// Condition number of `design` with each column scaled to unit norm, as the solver reports it.
double normalised_condition(Eigen::MatrixXd design);
// Attitudes with distinct rotations (to 1e-6 per entry).
int count_distinct(const std::vector<Eigen::Matrix3d>& rotations);

}  // namespace rig::procedures::internal

// FitOptions validation and the names of models and losses used at every interface.
#include <Eigen/LU>
#include <cmath>
#include <string>

#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

bool fail(std::string* error, const std::string& reason) {
  if (error) *error = reason;
  return false;
}

bool lab_field_is_valid(const LabField& lab, std::string* error) {
  if (!lab.field_nT.allFinite()) return fail(error, "the lab field is not finite");
  // A zero field gives one reference, R^T 0, at every attitude: nothing to fit.
  if (!(lab.field_nT.norm() > 0)) return fail(error, "the lab field is zero");
  if (!lab.std_error_nT.allFinite() || (lab.std_error_nT.array() < 0).any()) {
    return fail(error, "the lab field's standard errors must be finite and not negative");
  }
  return true;
}

}  // namespace

std::string_view to_string(Model model) {
  switch (model) {
    case Model::kAffine:
      return "affine";
    case Model::kScalar:
      return "scalar";
    case Model::kAttitude:
      return "attitude";
    case Model::kOrthogonality:
      return "orthogonality";
  }
  return "affine";
}

std::string_view to_string(Loss loss) {
  switch (loss) {
    case Loss::kL2:
      return "l2";
    case Loss::kHuber:
      return "huber";
    case Loss::kCauchy:
      return "cauchy";
  }
  return "l2";
}

std::optional<Model> model_from_string(std::string_view text) {
  if (text == "affine") return Model::kAffine;
  if (text == "scalar") return Model::kScalar;
  if (text == "attitude") return Model::kAttitude;
  if (text == "orthogonality") return Model::kOrthogonality;
  return std::nullopt;
}

std::optional<Loss> loss_from_string(std::string_view text) {
  if (text == "l2") return Loss::kL2;
  if (text == "huber") return Loss::kHuber;
  if (text == "cauchy") return Loss::kCauchy;
  return std::nullopt;
}

bool FitOptions::is_valid(std::string* error) const {
  if (!(std::isfinite(loss_scale_nT) && loss_scale_nT >= 0)) {
    return fail(error,
                "loss_scale_nT must be a positive number of nT, or 0 (kAutoLossScale) to estimate "
                "it from the data");
  }
  if (!(std::isfinite(outlier_threshold) && outlier_threshold > 0)) {
    return fail(error, "outlier_threshold must be positive");
  }
  if (k_folds < 2) return fail(error, "k_folds must be at least 2");
  if (leave_one_out_max < 0) return fail(error, "leave_one_out_max must not be negative");
  if (!(condition_warning >= 1)) return fail(error, "condition_warning must be at least 1");
  if (max_iterations < 1) return fail(error, "max_iterations must be at least 1");
  if (orthogonality) {
    if (!orthogonality->allFinite()) return fail(error, "orthogonality matrix C is not finite");
    if (!(std::abs(orthogonality->determinant()) > 1e-9)) {
      return fail(error, "orthogonality matrix C is singular");
    }
  }
  if (lab_field && !lab_field_is_valid(*lab_field, error)) return false;
  if (model == Model::kAttitude && !lab_field) {
    return fail(error,
                "model attitude needs the lab field (FitOptions::lab_field): its references "
                "are R^T B_lab");
  }
  return true;
}

}  // namespace rig::solver

// Gathering the fit set and dispatching to a model.
#include "fit_data.h"

#include <cmath>
#include <string>

#include "affine.h"
#include "rig/solver/huge_pages.h"
#include "scalar.h"

namespace rig::solver::internal {
namespace {

// 12 unknowns (eq. 15), 3 equations per attitude.
constexpr int kAffineMinAttitudes = 4;

void check_finite(const ReadingPair& reading) {
  const bool finite = reading.measured_nT.allFinite() &&
                      std::isfinite(reading.reference_total_nT) &&
                      (!reading.reference_nT || reading.reference_nT->allFinite());
  if (!finite) throw DataError("reading '" + reading.label + "' has a non-finite field value");
  if (!(reading.reference_total_nT > 0)) {
    throw DataError("reading '" + reading.label + "' has a reference total field <= 0 nT");
  }
}

}  // namespace

FitData gather_fit_data(const std::vector<ReadingPair>& readings, Model model) {
  FitData data;
  data.readings = &readings;
  for (std::size_t i = 0; i < readings.size(); ++i) {
    check_finite(readings[i]);
    if (readings[i].set != ReadingSet::kFit) continue;
    if (on_affine_path(model) && !readings[i].has_reference_vector()) {
      throw DataError("reading '" + readings[i].label +
                      "' has only a reference total, no reference vector: the affine model "
                      "needs vectors; use --model scalar for total-field references");
    }
    data.index.push_back(i);
  }
  if (data.index.empty()) throw DataError("no readings in the fit set");
  const auto n = static_cast<Eigen::Index>(data.index.size());
  data.measured.resize(3, n);
  data.total.resize(n);
  if (on_affine_path(model)) data.reference.resize(3, n);
  advise_huge_pages(data.measured.data(), sizeof(double) * 3 * static_cast<std::size_t>(n));
  advise_huge_pages(data.reference.data(),
                    sizeof(double) * 3 * static_cast<std::size_t>(data.reference.cols()));
  for (Eigen::Index k = 0; k < n; ++k) {
    const ReadingPair& reading = readings[data.index[static_cast<std::size_t>(k)]];
    data.measured.col(k) = reading.measured_nT;
    data.total(k) = reading.reference_total_nT;
    if (on_affine_path(model)) data.reference.col(k) = *reading.reference_nT;
  }
  return data;
}

FitData subset(const FitData& data, const std::vector<char>& keep) {
  FitData out;
  subset_into(data, keep, &out);
  return out;
}

void subset_into(const FitData& data, const std::vector<char>& keep, FitData* out) {
  Eigen::Index n = 0;
  for (const char k : keep) n += k ? 1 : 0;
  out->readings = data.readings;
  out->index.clear();
  out->index.reserve(static_cast<std::size_t>(n));
  // conservativeResize keeps the allocation when the size only shrinks or stays.
  out->measured.conservativeResize(3, n);
  out->total.conservativeResize(n);
  out->reference.conservativeResize(3, data.reference.cols() > 0 ? n : 0);
  Eigen::Index j = 0;
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    if (!keep[static_cast<std::size_t>(i)]) continue;
    out->index.push_back(data.index[static_cast<std::size_t>(i)]);
    out->measured.col(j) = data.measured.col(i);
    out->total(j) = data.total(i);
    if (data.reference.cols() > 0) out->reference.col(j) = data.reference.col(i);
    ++j;
  }
}

int count_distinct_attitudes(const FitData& data, int limit) {
  std::vector<Attitude> seen;
  for (const std::size_t i : data.index) {
    const Attitude& a = (*data.readings)[i].attitude;
    bool found = false;
    for (const Attitude& s : seen) found = found || s == a;
    if (!found) {
      seen.push_back(a);
      if (static_cast<int>(seen.size()) >= limit) break;
    }
  }
  return static_cast<int>(seen.size());
}

Estimate estimate_model(Model model, const FitData& data, const EstimateRequest& request) {
  if (model == Model::kScalar) return fit_scalar(data.measured, data.total, request);
  const int distinct = count_distinct_attitudes(data, kAffineMinAttitudes);
  if (distinct < kAffineMinAttitudes) {
    throw DataError("affine: " + std::to_string(distinct) +
                    " distinct attitudes in the fit set; the model has 12 unknowns (3 "
                    "equations per attitude) and needs at least 4");
  }
  return fit_affine(data.reference, data.measured, request);
}

}  // namespace rig::solver::internal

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

void check_finite(const ReadingColumns& readings, std::size_t i) {
  const auto k = static_cast<Eigen::Index>(i);
  const double total = readings.reference_total()(k);
  const bool finite =
      readings.measured().col(k).allFinite() && std::isfinite(total) &&
      (!readings.has_reference_vector(i) || readings.reference().col(k).allFinite());
  if (!finite) {
    throw DataError("reading '" + std::string(readings.label(i)) +
                    "' has a non-finite field value");
  }
  if (!(total > 0)) {
    throw DataError("reading '" + std::string(readings.label(i)) +
                    "' has a reference total field <= 0 nT");
  }
}

template <typename Map, typename Columns>
void view(Map* map, const Columns& columns) {
  new (map) Map(columns.data(), columns.rows(), columns.cols());  // Eigen's way to re-seat a Map
}

}  // namespace

void FitData::view_own() {
  view(&reference, own_reference);
  view(&measured, own_measured);
  new (&total) Eigen::Map<const Eigen::VectorXd>(own_total.data(), own_total.size());
}

FitData gather_fit_data(const ReadingColumns& readings, Model model) {
  FitData data;
  data.readings = &readings;
  data.index.reserve(readings.size());
  for (std::size_t i = 0; i < readings.size(); ++i) {
    check_finite(readings, i);
    if (readings.set(i) != ReadingSet::kFit) continue;
    if (on_affine_path(model) && !readings.has_reference_vector(i)) {
      throw DataError("reading '" + std::string(readings.label(i)) +
                      "' has only a reference total, no reference vector: the affine model "
                      "needs vectors; use --model scalar for total-field references");
    }
    data.index.push_back(i);
  }
  if (data.index.empty()) throw DataError("no readings in the fit set");
  const auto n = static_cast<Eigen::Index>(data.index.size());
  if (data.index.size() == readings.size()) {  // every reading: the columns themselves
    if (on_affine_path(model)) view(&data.reference, readings.reference());
    view(&data.measured, readings.measured());
    new (&data.total) Eigen::Map<const Eigen::VectorXd>(readings.reference_total().data(), n);
    return data;
  }
  data.own_measured.resize(3, n);
  data.own_total.resize(n);
  if (on_affine_path(model)) data.own_reference.resize(3, n);
  advise_huge_pages(data.own_measured.data(), sizeof(double) * 3 * static_cast<std::size_t>(n));
  advise_huge_pages(data.own_reference.data(),
                    sizeof(double) * 3 * static_cast<std::size_t>(data.own_reference.cols()));
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = static_cast<Eigen::Index>(data.index[static_cast<std::size_t>(k)]);
    data.own_measured.col(k) = readings.measured().col(i);
    data.own_total(k) = readings.reference_total()(i);
    if (on_affine_path(model)) data.own_reference.col(k) = readings.reference().col(i);
  }
  data.view_own();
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
  out->own_measured.conservativeResize(3, n);
  out->own_total.conservativeResize(n);
  out->own_reference.conservativeResize(3, data.reference.cols() > 0 ? n : 0);
  Eigen::Index j = 0;
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    if (!keep[static_cast<std::size_t>(i)]) continue;
    out->index.push_back(data.index[static_cast<std::size_t>(i)]);
    out->own_measured.col(j) = data.measured.col(i);
    out->own_total(j) = data.total(i);
    if (data.reference.cols() > 0) out->own_reference.col(j) = data.reference.col(i);
    ++j;
  }
  out->view_own();
}

int count_distinct_attitudes(const FitData& data, int limit) {
  std::vector<Attitude> seen;
  for (const std::size_t i : data.index) {
    const Attitude a = data.readings->attitude(i);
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

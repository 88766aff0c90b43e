#include "rig/app/review/batch.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "rig/app/fit/fits.h"

namespace rig::app {

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string shown(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

// Each parameter across the sensors that have it: a row far from the median is flagged.
void flag_outliers(std::vector<BatchRow>& rows) {
  struct Parameter {
    const char* name;
    std::optional<double> (*of)(const BatchRow&);
  };
  static const Parameter kParameters[] = {
      {"b_x",
       [](const BatchRow& r) {
         return r.offset_nT ? std::optional(r.offset_nT->x()) : std::nullopt;
       }},
      {"b_y",
       [](const BatchRow& r) {
         return r.offset_nT ? std::optional(r.offset_nT->y()) : std::nullopt;
       }},
      {"b_z",
       [](const BatchRow& r) {
         return r.offset_nT ? std::optional(r.offset_nT->z()) : std::nullopt;
       }},
      {"after RMS", [](const BatchRow& r) { return r.after_rms_nT; }},
  };
  for (const Parameter& p : kParameters) {
    std::vector<double> values;
    for (const auto& r : rows) {
      if (const auto v = p.of(r)) values.push_back(*v);
    }
    if (values.size() < 3) continue;  // two sensors cannot say which one is off
    const double m = median(values);
    std::vector<double> deviations;
    for (const double v : values) deviations.push_back(std::abs(v - m));
    const double sigma = std::max(1.4826 * median(deviations), kOutlierFloorNt);
    for (auto& r : rows) {
      const auto v = p.of(r);
      if (v && std::abs(*v - m) > kOutlierSigmas * sigma)
        r.outliers.push_back(std::string(p.name) + " " + shown(*v) + " nT (batch median " +
                             shown(m) + ")");
    }
  }
}

std::string member_name(const BatchRow& row) {
  return row.slot + (row.serial ? " (" + *row.serial + ")" : "") + " session " +
         std::to_string(row.session_id);
}

}  // namespace

std::optional<BatchPlace> batch_place(const db::Store& store, int64_t session_id) {
  const auto batch = store.batch_of(session_id);
  if (!batch) return std::nullopt;
  for (const db::BatchMember& m : store.batch(*batch).members) {
    if (m.session_id == session_id) return BatchPlace{*batch, m.slot};
  }
  return std::nullopt;
}

BatchView batch_view(const db::Store& store, int64_t batch_id) {
  BatchView view{store.batch(batch_id), {}};
  for (const auto& m : view.batch.members) {
    const db::SessionRecord session = store.session(m.session_id);
    BatchRow row;
    row.slot = m.slot;
    row.serial = session.sensor;
    row.session_id = m.session_id;
    row.status = session.status;
    row.status_reason = session.status_reason;
    const db::SessionFitHeads heads = store.fit_heads(m.session_id);
    const auto& head = heads.accepted ? heads.accepted : heads.latest;
    if (head) {
      row.fit = store.fit(m.session_id, head->id, db::FitReadings::kWithout);
      row.verdict = std::string(to_string(fit_standing(*row.fit)));
      row.offset_nT = row.fit->result.b;
      row.after_rms_nT = head->after_rms_nT;
    } else {
      row.verdict = "no fit";
    }
    view.rows.push_back(std::move(row));
  }
  flag_outliers(view.rows);
  return view;
}

nlohmann::json batch_json(const BatchView& view) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : view.rows) {
    nlohmann::json fit = nullptr;
    if (r.fit)
      fit = {{"id", r.fit->id},
             {"model", solver::to_string(r.fit->result.model)},
             {"standing", r.verdict},
             {"standing_text", standing_text(*r.fit)},
             {"b_nT", {r.offset_nT->x(), r.offset_nT->y(), r.offset_nT->z()}},
             {"after_rms_nT", r.after_rms_nT ? nlohmann::json(*r.after_rms_nT) : nullptr}};
    rows.push_back({{"slot", r.slot},
                    {"serial", r.serial ? nlohmann::json(*r.serial) : nullptr},
                    {"session", r.session_id},
                    {"status", db::to_string(r.status)},
                    {"status_reason", r.status_reason ? nlohmann::json(*r.status_reason) : nullptr},
                    {"verdict", r.verdict},
                    {"fit", fit},
                    {"outliers", r.outliers}});
  }
  return {{"batch", view.batch.id},
          {"created", view.batch.created},
          {"host", view.batch.host ? nlohmann::json(*view.batch.host) : nullptr},
          {"sensors", rows}};
}

BatchAcceptance accept_batch(db::Store& store, int64_t batch_id, const std::string& by) {
  BatchAcceptance out;
  for (const auto& m : store.batch(batch_id).members) {
    const db::SessionRecord session = store.session(m.session_id);
    BatchRow row;
    row.slot = m.slot;
    row.serial = session.sensor;
    row.session_id = m.session_id;
    const std::string name = member_name(row);
    const db::SessionFitHeads heads = store.fit_heads(m.session_id);
    if (!heads.latest) {
      out.left.push_back(name + ": no fit (" + std::string(db::to_string(session.status)) +
                         (session.status_reason ? ": " + *session.status_reason : "") + ")");
      continue;
    }
    const db::FitHead& latest = *heads.latest;
    if (latest.status == db::FitStatus::kAccepted) {
      out.left.push_back(name + ": fit " + std::to_string(latest.id) + " already accepted");
      continue;
    }
    if (latest.status != db::FitStatus::kCandidate) {
      out.left.push_back(name + ": fit " + std::to_string(latest.id) + ": " +
                         standing_text(latest));
      continue;
    }
    out.accepted.push_back(accept_fit(store, m.session_id, latest.id, by, false));
  }
  return out;
}

}  // namespace rig::app

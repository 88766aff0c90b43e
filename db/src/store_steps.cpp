// The store's steps and samples (store.cpp), and the reading pairs fits are made from.
#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <random>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "rig/db/fit_json.h"
#include "rig/db/label_rule.h"
#include "rig/db/store.h"
#include "rig/solver/huge_pages.h"
#include "utf8.h"
#include "write_scope.h"

namespace rig::db {
namespace {

using solver::Vec3;

Statement& bind_vec(Statement& s, int first, const std::optional<Vec3>& v) {
  for (int i = 0; i < 3; ++i) {
    if (v) {
      s.bind(first + i, (*v)(i));
    } else {
      s.bind_null(first + i);
    }
  }
  return s;
}

std::optional<Vec3> get_vec(const Statement& s, int first) {
  if (s.is_null(first)) return std::nullopt;
  return Vec3(s.get_double(first), s.get_double(first + 1), s.get_double(first + 2));
}

solver::ReadingSet set_from_column(const Statement& s, int column) {
  const std::string text = s.get_text(column);
  const auto set = solver::reading_set_from_string(text);
  // The schema's CHECK admits only fit and test; anything else is a corrupt file.
  if (!set) throw Error("unknown reading set '" + text + "' in the database", SQLITE_CORRUPT);
  return *set;
}

StepStatus step_status_from_string(std::string_view text) {
  if (text == "pending") return StepStatus::kPending;
  if (text == "completed") return StepStatus::kCompleted;
  if (text == "failed") return StepStatus::kFailed;
  throw Error("unknown step status '" + std::string(text) + "'", SQLITE_CORRUPT);
}

constexpr const char* kStepColumns =
    "id, session_id, phase, idx, label, reading_set, cmd_phi_deg, cmd_gamma_deg, "
    "cmd_theta_deg, meas_phi_deg, meas_gamma_deg, meas_theta_deg, mean_x_nt, mean_y_nt, "
    "mean_z_nt, std_x_nt, std_y_nt, std_z_nt, total_nt, started, finished, status, "
    "(SELECT count(*) FROM samples WHERE step_id = steps.id), unstable, "
    "(SELECT air_c FROM step_chamber WHERE step_id = steps.id) ";

StepRecord read_step(const Statement& s) {
  StepRecord r;
  r.id = s.get_int(0);
  r.session_id = s.get_int(1);
  r.phase = s.get_text(2);
  r.index = static_cast<int>(s.get_int(3));
  r.label = s.get_text(4);
  r.set = set_from_column(s, 5);
  r.commanded = {s.get_double(6), s.get_double(7), s.get_double(8)};
  if (!s.is_null(9))
    r.measured = solver::Attitude{s.get_double(9), s.get_double(10), s.get_double(11)};
  r.mean_nT = get_vec(s, 12);
  r.stddev_nT = get_vec(s, 15);
  r.total_nT = s.get_optional_double(18);
  r.started = s.get_optional_text(19);
  r.finished = s.get_optional_text(20);
  r.status = step_status_from_string(s.get_text(21));
  r.sample_count = static_cast<int>(s.get_int(22));
  r.unstable = s.get_int(23) != 0;
  r.chamber_C = s.get_optional_double(24);
  return r;
}

}  // namespace

int64_t Store::add_step(int64_t session_id, const Step& step, std::span<const Sample> samples) {
  WriteScope scope(db_);
  require_session(session_id);
  refuse_steps_for_imported(session_id);
  StepCounts counts;
  const int64_t step_id = insert_step(session_id, step, samples, &counts);
  add_counts(session_id, counts);
  scope.commit();
  return step_id;
}

// What a new step adds to its session's counts (schema v5). The pairing rule is that of the
// reading_pairs view: a completed carrier step with a mean and a completed reference step of
// the same label with a mean or a total; the step completes a pair when its partner is there.
void Store::count_step(int64_t session_id, const Step& step, StepCounts* counts) const {
  ++counts->steps;
  if (step.status != StepStatus::kCompleted) return;
  ++counts->completed;
  const bool field = step.mean_nT || step.total_nT;
  if (field) ++counts->fields;
  const bool carrier = step.phase == kCarrierPhase && step.mean_nT;
  const bool reference = step.phase == kReferencePhase && field;
  if (!carrier && !reference) return;
  auto partner_use = db_.cached(
      "SELECT 1 FROM steps WHERE session_id = ? AND phase = ? AND label = ? "
      "AND status = 'completed' AND (mean_x_nt IS NOT NULL OR (? AND total_nt IS NOT NULL))");
  Statement& partner = *partner_use;
  partner.bind(1, session_id)
      .bind(2, carrier ? kReferencePhase : kCarrierPhase)
      .bind(3, step.label)
      .bind(4, static_cast<int64_t>(carrier ? 1 : 0));  // a reference may give a total only
  if (partner.step()) ++counts->pairs;
}

void Store::add_counts(int64_t session_id, const StepCounts& counts) {
  auto update_use = db_.cached(
      "UPDATE sessions SET step_count = step_count + ?, completed_count = completed_count + ?, "
      "field_count = field_count + ?, pair_count = pair_count + ? WHERE id = ?");
  Statement& update = *update_use;
  update.bind(1, counts.steps)
      .bind(2, counts.completed)
      .bind(3, counts.fields)
      .bind(4, counts.pairs)
      .bind(5, session_id);
  update.run();
}

int64_t Store::insert_step(int64_t session_id, const Step& step, std::span<const Sample> samples,
                           StepCounts* counts) {
  if (const auto problem = label_problem(step.label))
    throw std::invalid_argument("step " + std::to_string(step.index) + " of phase " + step.phase +
                                ": label " + *problem);
  count_step(session_id, step, counts);  // before the insert: a step is not its own partner
  auto insert_use = db_.cached(
      "INSERT INTO steps (session_id, phase, idx, label, reading_set, cmd_phi_deg, "
      "cmd_gamma_deg, cmd_theta_deg, meas_phi_deg, meas_gamma_deg, meas_theta_deg, "
      "mean_x_nt, mean_y_nt, mean_z_nt, std_x_nt, std_y_nt, std_z_nt, total_nt, "
      "started, finished, status, unstable) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
  Statement& insert = *insert_use;
  insert.bind(1, session_id)
      .bind(2, step.phase)
      .bind(3, step.index)
      .bind(4, step.label)
      .bind(5, to_string(step.set))
      .bind(6, step.commanded.phi_deg)
      .bind(7, step.commanded.gamma_deg)
      .bind(8, step.commanded.theta_deg);
  if (step.measured) {
    insert.bind(9, step.measured->phi_deg)
        .bind(10, step.measured->gamma_deg)
        .bind(11, step.measured->theta_deg);
  } else {
    insert.bind_null(9).bind_null(10).bind_null(11);
  }
  bind_vec(insert, 12, step.mean_nT);
  bind_vec(insert, 15, step.stddev_nT);
  insert.bind(18, step.total_nT)
      .bind(19, step.started)
      .bind(20, step.finished)
      .bind(21, to_string(step.status))
      .bind(22, static_cast<int64_t>(step.unstable ? 1 : 0));
  insert.step();
  const int64_t step_id = insert.get_int(0);
  insert.reset();
  if (step.chamber_C) {
    auto chamber_use = db_.cached("INSERT INTO step_chamber (step_id, air_c) VALUES (?, ?)");
    Statement& chamber = *chamber_use;
    chamber.bind(1, step_id).bind(2, *step.chamber_C).run();
  }

  if (!samples.empty()) {  // an imported step has none
    auto sample_use = db_.cached(
        "INSERT INTO samples (step_id, t_s, x_nt, y_nt, z_nt, temperature_c) "
        "VALUES (?, ?, ?, ?, ?, ?)");
    Statement& sample = *sample_use;
    for (const auto& s : samples) {
      sample.bind(1, step_id).bind(2, s.t_s);
      bind_vec(sample, 3, s.field_nT);
      sample.bind(6, s.temperature_C);
      sample.run();
    }
  }
  return step_id;
}

std::vector<StepRecord> Store::steps(int64_t session_id) const {
  std::vector<StepRecord> records;
  visit_steps(session_id, 0, std::nullopt,
              [&records](const StepRecord& step) { records.push_back(step); });
  return records;
}

void Store::visit_steps(int64_t session_id, int64_t offset, std::optional<int64_t> limit,
                        const std::function<void(const StepRecord&)>& visit) const {
  if (offset < 0 || (limit && *limit < 0))
    throw std::invalid_argument("a step offset and limit cannot be negative");
  require_session(session_id);
  if (has_reading_blocks(session_id)) {
    visit_imported_steps(session_id, offset, limit, visit);
    return;
  }
  auto query_use = db_.cached(std::string("SELECT ") + kStepColumns +
                              "FROM steps WHERE session_id = ? ORDER BY idx, id LIMIT ? OFFSET ?");
  Statement& query = *query_use;
  query.bind(1, session_id)
      .bind(2, limit.value_or(std::numeric_limits<int64_t>::max()))  // both stores' "no limit"
      .bind(3, offset);
  while (query.step()) visit(read_step(query));
}

std::vector<Sample> Store::samples(int64_t step_id) const {
  auto query_use = db_.cached(
      "SELECT t_s, x_nt, y_nt, z_nt, temperature_c FROM samples "
      "WHERE step_id = ? ORDER BY id");
  Statement& query = *query_use;
  query.bind(1, step_id);
  std::vector<Sample> records;
  while (query.step()) {
    records.push_back({query.get_double(0), *get_vec(query, 1), query.get_optional_double(4)});
  }
  return records;
}

std::vector<std::string> Store::unstable_steps(int64_t session_id) const {
  require_session(session_id);
  auto query_use = db_.cached(
      "SELECT phase, label FROM steps WHERE session_id = ? AND unstable = 1 ORDER BY idx, id");
  Statement& query = *query_use;
  query.bind(1, session_id);
  std::vector<std::string> names;
  while (query.step()) names.push_back(query.get_text(0) + " " + query.get_text(1));
  return names;
}

std::vector<solver::ReadingPair> Store::reading_pairs(int64_t session_id, bool include_unstable,
                                                      PairSource* source) const {
  return pairs_up_to(session_id, include_unstable, std::numeric_limits<int64_t>::max(), source);
}

std::vector<solver::ReadingPair> Store::pairs_up_to(int64_t session_id, bool include_unstable,
                                                    int64_t last_carrier_step,
                                                    PairSource* source) const {
  require_session(session_id);
  std::vector<solver::ReadingPair> pairs;
  pairs.reserve(static_cast<std::size_t>(session(session_id).readings));  // the kept count
  solver::advise_huge_pages(pairs.data(), pairs.capacity() * sizeof(solver::ReadingPair));
  const int64_t last = visit_pairs_up_to(session_id, include_unstable, last_carrier_step,
                                         std::numeric_limits<std::size_t>::max(), &pairs,
                                         [](std::size_t) { return true; });
  if (source) *source = {include_unstable, last, pairs.size()};
  return pairs;
}

int64_t Store::visit_pairs_up_to(int64_t session_id, bool include_unstable,
                                 int64_t last_carrier_step, std::size_t block,
                                 std::vector<solver::ReadingPair>* pairs,
                                 const std::function<bool(std::size_t first)>& visit) const {
  if (has_reading_blocks(session_id)) {  // imported: no unstable steps, no steps added later
    visit_reading_blocks(session_id, 0, std::nullopt, pairs,
                         [&](int64_t first) { return visit(static_cast<std::size_t>(first)); });
    return 0;
  }
  // The pairing rule is the reading_pairs view of the schema (migrations.cpp).
  auto query_use = db_.cached(
      "SELECT label, reading_set, cmd_phi_deg, cmd_gamma_deg, cmd_theta_deg, "
      "ref_x_nt, ref_y_nt, ref_z_nt, ref_total_nt, meas_x_nt, meas_y_nt, meas_z_nt, "
      "carrier_step_id FROM reading_pairs WHERE session_id = ? AND (? OR unstable = 0) "
      "AND carrier_step_id <= ? ORDER BY idx, carrier_step_id");
  Statement& query = *query_use;
  query.bind(1, session_id)
      .bind(2, static_cast<int64_t>(include_unstable ? 1 : 0))
      .bind(3, last_carrier_step);
  int64_t last = 0;
  std::size_t count = 0;  // pairs read: the last of them is pairs->back()
  while (query.step()) {
    const solver::Attitude attitude{query.get_double(2), query.get_double(3), query.get_double(4)};
    const Vec3 measured = *get_vec(query, 9);
    // A reference vector wins over a stored total: the total is derived from it.
    if (const auto reference = get_vec(query, 5)) {
      pairs->push_back(solver::make_vector_pair(query.get_text(0), set_from_column(query, 1),
                                                attitude, *reference, measured));
    } else {
      pairs->push_back(solver::make_scalar_pair(query.get_text(0), set_from_column(query, 1),
                                                attitude, query.get_double(8), measured));
    }
    last = std::max(last, query.get_int(12));
    ++count;
    if (pairs->size() == block && !visit(count - block)) return last;
  }
  if (!pairs->empty()) visit(count - pairs->size());
  return last;
}

}  // namespace rig::db

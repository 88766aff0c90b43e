// Imported readings in the compact layout of schema v6 (reading_blocks.h): written a block a
// row, and read back as the pairs and the steps they stand for.
#include <sqlite3.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "labels.h"
#include "reading_blocks.h"
#include "rig/db/label_rule.h"
#include "rig/db/store.h"
#include "write_scope.h"

namespace rig::db {
namespace {

void check_labels(std::span<const solver::ReadingPair> readings) {
  std::vector<std::string_view> labels;
  labels.reserve(readings.size());
  for (const auto& reading : readings) {
    if (const auto problem = label_problem(reading.label))
      throw std::invalid_argument("reading " + std::to_string(labels.size() + 1) + ": label " +
                                  *problem);
    labels.push_back(reading.label);
  }
  if (const auto repeat = first_repeated_label(labels))
    throw std::invalid_argument("duplicate reading label '" + readings[repeat->at].label + "'");
}

// The two steps an imported reading stood for before schema v6, as the importer stored them.
void visit_as_steps(const solver::ReadingPair& reading, int64_t session_id, int index, int64_t skip,
                    int64_t* left, const std::function<void(const StepRecord&)>& visit) {
  StepRecord step;
  step.session_id = session_id;
  step.index = index;
  step.label = reading.label;
  step.set = reading.set;
  step.commanded = reading.attitude;
  step.status = StepStatus::kCompleted;
  for (int half = 0; half < 2 && *left != 0; ++half) {
    if (half == 0) {
      step.phase = kReferencePhase;
      if (reading.has_reference_vector()) {
        step.mean_nT = reading.reference_nT;
      } else {
        step.total_nT = reading.reference_total_nT;
      }
    } else {
      step.phase = kCarrierPhase;
      step.mean_nT = reading.measured_nT;
      step.total_nT.reset();
    }
    if (half < skip) continue;
    visit(step);
    if (*left > 0) --*left;
  }
}

}  // namespace

void Store::begin_readings(int64_t session_id) const {
  require_session(session_id);
  auto used = db_.cached(
      "SELECT (SELECT step_count FROM sessions WHERE id = ?1) > 0 "
      "OR EXISTS (SELECT 1 FROM steps WHERE session_id = ?1)");
  used->bind(1, session_id);
  if (used->step() && used->get_int(0) != 0)
    throw std::logic_error("session " + std::to_string(session_id) +
                           " has steps or readings already; imported readings are stored "
                           "in one call, into a session of their own");
  used->reset();
}

void Store::add_reading_block(int64_t session_id, int64_t first,
                              const blocks::EncodedBlock& block) {
  auto insert = db_.cached(
      "INSERT INTO reading_blocks (session_id, first_idx, count, reference, labels, sets, "
      "fields) VALUES (?, ?, ?, ?, ?, ?, ?)");
  insert->bind(1, session_id)
      .bind(2, first)
      .bind(3, static_cast<int64_t>(block.count))
      .bind(4, blocks::to_string(block.reference))
      .bind(5, block.labels)
      .bind(6, block.sets)
      .bind_blob(7, block.fields);
  insert->run();
}

void Store::finish_readings(int64_t session_id, int64_t count) {
  add_counts(session_id, {2 * count, 2 * count, 2 * count, count});  // two steps a reading
}

void Store::add_readings(int64_t session_id, std::span<const solver::ReadingPair> readings) {
  const auto insert_all = [&] {
    begin_readings(session_id);
    check_labels(readings);
    const blocks::Reference reference = blocks::reference_of(readings);
    for (std::size_t first = 0; first < readings.size(); first += blocks::kReadingsPerBlock) {
      const std::size_t count = std::min(blocks::kReadingsPerBlock, readings.size() - first);
      add_reading_block(session_id, static_cast<int64_t>(first),
                        blocks::encode(readings.subspan(first, count), reference));
    }
    finish_readings(session_id, static_cast<int64_t>(readings.size()));
  };
  if (in_transaction()) {  // the importer's: it rolls back the whole file
    insert_all();
    return;
  }
  Transaction transaction(db_);
  insert_all();
  transaction.commit();
}

bool Store::has_reading_blocks(int64_t session_id) const {
  auto query = db_.cached("SELECT 1 FROM reading_blocks WHERE session_id = ? LIMIT 1");
  query->bind(1, session_id);
  return query->step();
}

void Store::refuse_steps_for_imported(int64_t session_id) const {
  if (has_reading_blocks(session_id))
    throw std::logic_error("session " + std::to_string(session_id) +
                           " holds imported readings; steps cannot be added to it");
}

void Store::visit_reading_blocks(int64_t session_id, int64_t first, std::optional<int64_t> limit,
                                 std::vector<solver::ReadingPair>* readings,
                                 const std::function<bool(int64_t)>& visit) const {
  // The blocks that hold readings first .. first + limit - 1.
  auto query_use = db_.cached(
      "SELECT first_idx, count, reference, labels, sets, fields, encoding FROM reading_blocks "
      "WHERE session_id = ? AND first_idx + count > ? "
      "AND (CAST(? AS BIGINT) < 0 OR first_idx < CAST(? AS BIGINT) + CAST(? AS BIGINT)) "
      "ORDER BY first_idx");
  Statement& query = *query_use;
  const int64_t wanted = limit.value_or(-1);
  query.bind(1, session_id).bind(2, first).bind(3, wanted).bind(4, first).bind(5, wanted);
  while (query.step()) {
    // labels and sets are TEXT: read as text, never as a blob, which PostgreSQL would take
    // for bytea's escape format and unescape (`oct\101b` as `octAb`; issue 24).
    const std::string reference = query.get_text(2), encoding = query.get_text(6);
    const std::string labels = query.get_text(3), sets = query.get_text(4);
    const blocks::BlockView block{encoding, reference, static_cast<std::size_t>(query.get_int(1)),
                                  labels,   sets,      query.get_blob(5)};
    blocks::decode(block, readings);
    if (!visit(query.get_int(0))) return;
  }
}

void Store::visit_imported_steps(int64_t session_id, int64_t offset, std::optional<int64_t> limit,
                                 const std::function<void(const StepRecord&)>& visit) const {
  if (limit && *limit == 0) return;
  int64_t left = limit.value_or(-1);
  const int64_t first_reading = offset / 2;   // two steps a reading
  std::vector<solver::ReadingPair> readings;  // one block at a time
  visit_reading_blocks(session_id, first_reading,
                       limit ? std::optional<int64_t>((offset % 2 + *limit + 1) / 2) : std::nullopt,
                       &readings, [&](int64_t first_index) {
                         for (std::size_t i = 0; i < readings.size() && left != 0; ++i) {
                           const int64_t index = first_index + static_cast<int64_t>(i);
                           if (index < first_reading) continue;
                           const int64_t skip = index == first_reading ? offset % 2 : 0;
                           visit_as_steps(readings[i], session_id, static_cast<int>(index), skip,
                                          &left, visit);
                         }
                         readings.clear();
                         return true;
                       });
}

}  // namespace rig::db

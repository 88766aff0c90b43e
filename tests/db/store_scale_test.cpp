// The store at scale (issue 13): statements prepared once, counts kept with each session, fits
// kept without a copy of every reading's result, and a database of schema v4 carried forward.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "rig/db/fit_json.h"
#include "rig/db/store.h"
#include "rig/solver/fit.h"
#include "temp_db.h"

namespace rig::db {
namespace {

using solver::ReadingSet;
using solver::Vec3;
using testing::TempDir;

const std::filesystem::path kFixture = std::filesystem::path(RIG_TEST_DATA_DIR) / "schema-v4";

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// ---- Statements prepared once ----

TEST(CachedStatement, IsReusedAndStartsEachUseWithoutBindings) {
  TempDir dir;
  Database db(dir.db());
  db.execute("CREATE TABLE t (x INTEGER)");
  for (int i = 0; i < 3; ++i) {
    auto insert = db.cached("INSERT INTO t (x) VALUES (?)");
    if (i != 1) insert->bind(1, i);  // the second use binds nothing: NULL, not the last value
    insert->run();
  }
  auto count = db.cached("SELECT count(*), count(x), sum(x) FROM t");
  ASSERT_TRUE(count->step());
  EXPECT_EQ(count->get_int(0), 3);
  EXPECT_EQ(count->get_int(1), 2);
  EXPECT_EQ(count->get_int(2), 2);
}

TEST(CachedStatement, ANestedUseOfTheSameSqlGetsItsOwnStatement) {
  TempDir dir;
  Database db(dir.db());
  db.execute("CREATE TABLE t (x INTEGER)");
  db.execute("INSERT INTO t VALUES (1), (2), (3)");
  const char* sql = "SELECT x FROM t ORDER BY x";
  auto outer = db.cached(sql);
  std::vector<int64_t> pairs;
  while (outer->step()) {
    auto inner = db.cached(sql);  // the outer is mid-way: the inner must not reset it
    ASSERT_TRUE(inner->step());
    pairs.push_back(10 * outer->get_int(0) + inner->get_int(0));
  }
  EXPECT_EQ(pairs, (std::vector<int64_t>{11, 21, 31}));
}

TEST(CachedStatement, IsUsableAgainAfterAFailedStepAndAfterTheDatabaseMoved) {
  TempDir dir;
  Database first(dir.db());
  first.execute("CREATE TABLE t (x INTEGER NOT NULL)");
  {
    auto insert = first.cached("INSERT INTO t (x) VALUES (?)");
    EXPECT_THROW(insert->run(), Error);  // NULL into NOT NULL
  }
  Database db = std::move(first);
  auto insert = db.cached("INSERT INTO t (x) VALUES (?)");
  insert->bind(1, 7);
  EXPECT_NO_THROW(insert->run());
  auto read = db.cached("SELECT x FROM t");
  ASSERT_TRUE(read->step());
  EXPECT_EQ(read->get_int(0), 7);
}

TEST(CachedStatement, AFailedPrepareLeavesNothingBehind) {
  TempDir dir;
  Database db(dir.db());
  EXPECT_THROW(db.cached("SELECT * FROM no_such_table"), Error);
  db.execute("CREATE TABLE no_such_table (x)");
  EXPECT_NO_THROW(db.cached("SELECT * FROM no_such_table")->step());
}

// ---- Counts kept with each session ----

struct Counts {
  int steps = 0, completed = 0, fields = 0, pairs = 0;
  bool operator==(const Counts&) const = default;
};

std::ostream& operator<<(std::ostream& out, const Counts& c) {
  return out << c.steps << "/" << c.completed << "/" << c.fields << "/" << c.pairs;
}

Counts kept(const Store& store, int64_t id) {
  const SessionRecord s = store.session(id);
  return {s.steps, s.steps_completed, s.field_readings, s.readings};
}

// Counted again from the steps themselves, the way `rig show` counted before v5, and the
// pairs the store gives a fit (unstable ones included).
Counts recounted(const Store& store, int64_t id) {
  Counts c;
  for (const auto& step : store.steps(id)) {
    ++c.steps;
    if (step.status != StepStatus::kCompleted) continue;
    ++c.completed;
    if (step.mean_nT || step.total_nT) ++c.fields;
  }
  c.pairs = static_cast<int>(store.reading_pairs(id, true).size());
  return c;
}

Step random_step(std::mt19937& rng, int index) {
  std::uniform_int_distribution<int> pick(0, 99);
  Step step;
  step.index = index;
  const int phase = pick(rng) % 3;
  step.phase = phase == 0 ? "reference" : phase == 1 ? "carrier" : "plane-x";
  step.label = "L" + std::to_string(pick(rng) % 12);
  const int status = pick(rng) % 4;
  step.status = status == 0   ? StepStatus::kPending
                : status == 1 ? StepStatus::kFailed
                              : StepStatus::kCompleted;
  const int field = pick(rng) % 4;
  if (field == 0) step.mean_nT = Vec3(1, 2, 3);
  if (field == 1 && step.phase == "reference") step.total_nT = 48000;
  if (field == 2) step.mean_nT = Vec3(-4, 5, 6);
  step.unstable = pick(rng) % 5 == 0;
  return step;
}

TEST(SessionCounts, AreKeptAsStepsAreStoredInAnyOrderOfPhasesAndStatuses) {
  TempDir dir;
  Store store(dir.db());
  std::mt19937 rng(13);
  for (int session = 0; session < 6; ++session) {
    const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
    std::vector<std::string> used;  // (phase, label) is unique within a session
    for (int i = 0; i < 40; ++i) {
      const Step step = random_step(rng, i);
      const std::string key = step.phase + " " + step.label;
      if (std::find(used.begin(), used.end(), key) != used.end()) continue;
      used.push_back(key);
      store.add_step(id, step);
      ASSERT_EQ(kept(store, id), recounted(store, id)) << "session " << id << " step " << i;
    }
  }
}

TEST(SessionCounts, AreRecountedWhenAStepIsChangedOrRemovedBehindTheStoresBack) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  Step reference{.phase = "reference", .index = 0, .label = "a"};
  reference.status = StepStatus::kCompleted;
  reference.mean_nT = Vec3(1, 2, 3);
  Step carrier = reference;
  carrier.phase = "carrier";
  store.add_step(id, reference);
  store.add_step(id, carrier);
  ASSERT_EQ(kept(store, id), (Counts{2, 2, 2, 1}));
  store.database().execute("UPDATE steps SET status = 'failed' WHERE phase = 'reference'");
  EXPECT_EQ(kept(store, id), recounted(store, id));
  EXPECT_EQ(kept(store, id), (Counts{2, 1, 1, 0}));
  store.database().execute("DELETE FROM steps WHERE phase = 'reference'");
  EXPECT_EQ(kept(store, id), (Counts{1, 1, 1, 0}));
}

// ---- A database made by schema v4 (tests/data/schema-v4, written by rig at 7a8054d) ----

TEST(SchemaV4Database, IsMigratedWithTheCountsV4MadeByJoiningAndItsFitsReadAsBefore) {
  TempDir dir;
  std::filesystem::copy_file(kFixture / "v4.db", dir.db());
  Store store(dir.db());
  EXPECT_EQ(store.database().schema_version(), 15);
  const nlohmann::json sessions = read_json(kFixture / "sessions.json").at("sessions");
  ASSERT_EQ(sessions.size(), 3u);
  for (const auto& s : sessions) {
    const SessionRecord record = store.session(s.at("id").get<int64_t>());
    EXPECT_EQ(record.steps, s.at("steps").get<int>());
    EXPECT_EQ(record.steps_completed, s.at("steps_completed").get<int>());
    EXPECT_EQ(record.field_readings, s.at("readings").get<int>());
    EXPECT_EQ(record.readings, s.at("pairs").get<int>());
    EXPECT_EQ(record.latest_fit.has_value(), !s.at("latest_fit").is_null());
  }
  for (const int session : {1, 2}) {
    const nlohmann::json report =
        read_json(kFixture / ("report-" + std::to_string(session) + ".json"));
    const FitRecord fit = store.fit(session, report.at("fit").get<int64_t>());
    EXPECT_EQ(to_json(fit.result), report.at("result")) << "session " << session;
    EXPECT_FALSE(fit.result.readings.empty());
  }
}

// ---- Fits kept without their readings' results ----

// A session of n imported pairs from a seeded simulation: A = 1.02 I + cross terms, b of
// hundreds of nT, 5 nT noise; one reading in ten in the test set, one corrupted by 900 nT.
int64_t simulated_session(Store& store, int n, bool vectors) {
  const int64_t id = store.create_session({.source = "import", .tool_version = "t"});
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 5);
  std::uniform_real_distribution<double> unit(-1, 1);
  solver::Mat3 A;
  A << 1.02, 0.01, -0.005, 0.012, 0.985, 0.01, -0.004, 0.015, 1.03;
  const Vec3 b(350, -220, 480);
  for (int i = 0; i < n; ++i) {
    const Vec3 F = Vec3(unit(rng), unit(rng), unit(rng)).normalized() * 48700;
    Vec3 Fm = A * F + b + Vec3(noise(rng), noise(rng), noise(rng));
    if (i == 17) Fm.x() += 900;
    Step step{.phase = "reference", .index = i, .label = "r" + std::to_string(i)};
    step.set = i % 10 == 3 ? ReadingSet::kTest : ReadingSet::kFit;
    step.commanded = {static_cast<double>(i), 0, 0};  // one attitude each (the fit counts them)
    step.status = StepStatus::kCompleted;
    if (vectors) {
      step.mean_nT = F;
    } else {
      step.total_nT = F.norm();
    }
    store.add_step(id, step);
    step.phase = "carrier";
    step.total_nT.reset();
    step.mean_nT = Fm;
    store.add_step(id, step);
  }
  return id;
}

struct StoredFit {
  solver::FitResult made;
  FitRecord stored;
};

StoredFit fit_and_store(Store& store, int64_t id, const solver::FitOptions& options) {
  PairSource source;
  const auto pairs = store.reading_pairs(id, false, &source);
  StoredFit out{solver::fit(pairs, options), {}};
  out.stored = store.fit(id, store.add_fit(id, options, out.made, {}, source));
  return out;
}

TEST(CompactFit, ReadsBackTheSameNumbersForEveryPairedModelLossAndCrossValidation) {
  TempDir dir;
  Store store(dir.db());
  const int64_t vectors = simulated_session(store, 60, true);
  const int64_t totals = simulated_session(store, 60, false);
  struct Case {
    int64_t session;
    solver::Model model;
    solver::Loss loss;
    int leave_one_out_max;
  };
  for (const Case& c : {Case{vectors, solver::Model::kAffine, solver::Loss::kL2, 200},
                        Case{vectors, solver::Model::kAffine, solver::Loss::kHuber, 10},
                        Case{totals, solver::Model::kScalar, solver::Loss::kL2, 200},
                        Case{totals, solver::Model::kScalar, solver::Loss::kCauchy, 10}}) {
    solver::FitOptions options;
    options.model = c.model;
    options.loss = c.loss;
    options.leave_one_out_max = c.leave_one_out_max;  // 10: k-fold
    const StoredFit fit = fit_and_store(store, c.session, options);
    const std::string what =
        std::string(solver::to_string(c.model)) + " " + std::string(solver::to_string(c.loss));
    ASSERT_EQ(fit.stored.result.readings.size(), 60u) << what;
    // Bit for bit: the JSON of the whole result, readings included, is the same text.
    EXPECT_EQ(to_json(fit.stored.result).dump(), to_json(fit.made).dump()) << what;
    EXPECT_TRUE(std::any_of(fit.made.readings.begin(), fit.made.readings.end(),
                            [](const auto& r) { return r.outlier; }))
        << what << ": the corrupted reading should be flagged, so that flags are checked";
    EXPECT_TRUE(fit.made.readings[0].cv_after_nT.has_value()) << what;
  }
}

TEST(CompactFit, WithoutReadingsAsksForNoneAndAStoredFitDoesNotGrowWithTheReadings) {
  TempDir dir;
  Store store(dir.db());
  const int64_t small = simulated_session(store, 40, true);
  const int64_t large = simulated_session(store, 400, true);
  solver::FitOptions options;
  options.cross_validate = false;
  const auto small_fit = fit_and_store(store, small, options);
  const auto large_fit = fit_and_store(store, large, options);
  auto size = store.database().cached(
      "SELECT length(result) + length(parameters) + length(statistics) + length(summary) + "
      "length(options) + ifnull(length(cv_after), 0) FROM fits WHERE id = ?");
  auto bytes_of = [&](int64_t fit) {
    size->bind(1, fit);
    size->step();
    const int64_t bytes = size->get_int(0);
    size->reset();
    return bytes;
  };
  // Ten times the readings, and the fit's text differs by a few digits only.
  EXPECT_LT(bytes_of(large_fit.stored.id), bytes_of(small_fit.stored.id) + 200);
  EXPECT_TRUE(store.fit(large, large_fit.stored.id, FitReadings::kWithout).result.readings.empty());
  EXPECT_EQ(store.fits(large).at(0).result.readings.size(), 400u);
}

TEST(CompactFit, SaysSoWhenTheSessionsReadingsChangedAfterTheFit) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = simulated_session(store, 30, true);
  solver::FitOptions options;
  options.cross_validate = false;
  const auto fit = fit_and_store(store, id, options);
  store.database().execute("DELETE FROM steps WHERE label = 'r4'");
  try {
    store.fit(id, fit.stored.id);
    FAIL() << "a fit whose readings are gone read back";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("its readings changed after the fit"), std::string::npos)
        << e.what();
  }
  // Steps added later (a resumed session) are not the fit's: it still reads back.
  Step extra{.phase = "reference", .index = 99, .label = "late"};
  extra.status = StepStatus::kCompleted;
  extra.mean_nT = Vec3(1, 2, 3);
  const int64_t other = simulated_session(store, 20, true);
  const auto kept = fit_and_store(store, other, options);
  store.add_step(other, extra);
  extra.phase = "carrier";
  store.add_step(other, extra);
  EXPECT_EQ(store.fit(other, kept.stored.id).result.readings.size(), 20u);
}

TEST(CompactFit, AFitWithoutASourceOrOfAnotherModelKeepsItsReadingsAsBefore) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = simulated_session(store, 30, true);
  solver::FitOptions options;
  options.cross_validate = false;
  const auto pairs = store.reading_pairs(id);
  const solver::FitResult made = solver::fit(pairs, options);
  const int64_t fit_id = store.add_fit(id, options, made);  // no source: the whole result
  const FitRecord stored = store.fit(id, fit_id, FitReadings::kWithout);
  EXPECT_EQ(stored.result.readings.size(), 30u);  // they are in its JSON
}

}  // namespace
}  // namespace rig::db

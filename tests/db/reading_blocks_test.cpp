// Imported readings in the compact layout of schema v6 (issue 13): a block of up to 1024
// readings a row, read back bit for bit, as pairs and as the two steps each stood for before.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "rig/db/store.h"
#include "rig/solver/fit.h"
#include "temp_db.h"

namespace rig::db {
namespace {

using solver::ReadingPair;
using solver::ReadingSet;
using solver::Vec3;
using testing::TempDir;

// Seeded readings with full-precision doubles (no decimal rounding to hide a lossy layout),
// one in seven in the test set.
std::vector<ReadingPair> readings(int n, bool vectors, unsigned seed = 5) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-180, 180), field(-60000, 60000);
  std::vector<ReadingPair> out;
  for (int i = 0; i < n; ++i) {
    const solver::Attitude attitude{angle(rng), angle(rng), angle(rng)};
    const ReadingSet set = i % 7 == 3 ? ReadingSet::kTest : ReadingSet::kFit;
    const Vec3 reference(field(rng), field(rng), field(rng));
    const Vec3 measured(field(rng), field(rng), field(rng));
    const std::string label = "r" + std::to_string(i);
    out.push_back(vectors
                      ? solver::make_vector_pair(label, set, attitude, reference, measured)
                      : solver::make_scalar_pair(label, set, attitude, reference.norm(), measured));
  }
  return out;
}

int64_t imported(Store& store, const std::vector<ReadingPair>& pairs) {
  const int64_t id = store.create_session({.source = "import", .tool_version = "t"});
  store.add_readings(id, pairs);
  return id;
}

int64_t count_of(Store& store, const std::string& sql) {
  Statement query(store.database(), sql);
  EXPECT_TRUE(query.step());
  return query.get_int(0);
}

void expect_same(const ReadingPair& got, const ReadingPair& want) {
  EXPECT_EQ(got.label, want.label);
  EXPECT_EQ(got.set, want.set);
  EXPECT_EQ(got.attitude, want.attitude) << want.label;
  EXPECT_EQ(got.has_reference_vector(), want.has_reference_vector());
  if (want.reference_nT) {
    EXPECT_EQ(*got.reference_nT, *want.reference_nT) << want.label;
  }
  EXPECT_EQ(got.reference_total_nT, want.reference_total_nT) << want.label;
  EXPECT_EQ(got.measured_nT, want.measured_nT) << want.label;
}

TEST(ImportedReadings, ReadBackBitForBitAcrossBlocks) {
  for (const bool vectors : {true, false}) {
    TempDir dir;
    Store store(dir.db());
    const auto given = readings(2500, vectors);
    const int64_t id = imported(store, given);
    EXPECT_EQ(count_of(store, "SELECT count(*) FROM reading_blocks"), 3);  // 1024 + 1024 + 452
    EXPECT_EQ(count_of(store, "SELECT count(*) FROM steps"), 0);
    const auto pairs = store.reading_pairs(id);
    ASSERT_EQ(pairs.size(), given.size());
    for (std::size_t i = 0; i < given.size(); ++i) expect_same(pairs[i], given[i]);
    // The columns a fit reads (issue 25), decoded a block at a time: the same readings.
    PairSource source;
    const solver::ReadingColumns columns = store.reading_columns(id, false, &source);
    ASSERT_EQ(columns.size(), given.size());
    EXPECT_EQ(source.count, given.size());
    for (std::size_t i = 0; i < given.size(); ++i) expect_same(columns.pair(i), given[i]);
  }
}

// The fields as DESIGN.md and reading_blocks.h give them, read from the raw row.
TEST(ImportedReadings, TheLayoutIsTheDocumentedOne) {
  TempDir dir;
  Store store(dir.db());
  const auto given = readings(3, true);
  imported(store, given);
  Statement row(store.database(),
                "SELECT first_idx, count, reference, labels, sets, fields FROM reading_blocks");
  ASSERT_TRUE(row.step());
  EXPECT_EQ(row.get_int(0), 0);
  EXPECT_EQ(row.get_int(1), 3);
  EXPECT_EQ(row.get_text(2), "vector");
  EXPECT_EQ(row.get_text(3), "r0\nr1\nr2");
  EXPECT_EQ(row.get_text(4), "fff");
  const auto fields = row.get_blob(5);
  ASSERT_EQ(fields.size(), 3u * 9 * 8);
  const auto value = [&fields](std::size_t reading, std::size_t k) {
    uint64_t bits = 0;
    for (int byte = 7; byte >= 0; --byte)  // little-endian, whatever this machine is
      bits = (bits << 8) | std::to_integer<uint64_t>(fields[8 * (9 * reading + k) + byte]);
    return std::bit_cast<double>(bits);
  };
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(value(i, 0), given[i].attitude.phi_deg);
    EXPECT_EQ(value(i, 2), given[i].attitude.theta_deg);
    EXPECT_EQ(value(i, 3), given[i].reference_nT->x());
    EXPECT_EQ(value(i, 5), given[i].reference_nT->z());
    EXPECT_EQ(value(i, 6), given[i].measured_nT.x());
    EXPECT_EQ(value(i, 8), given[i].measured_nT.z());
  }
}

// What the importer stored before schema v6: per reading a completed reference step (its
// vector, or its total only) and a completed carrier step (the measured vector), both at the
// reading's index.
std::vector<Step> steps_of(const std::vector<ReadingPair>& pairs) {
  std::vector<Step> steps;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    Step step{.phase = "reference", .index = static_cast<int>(i), .label = pairs[i].label};
    step.set = pairs[i].set;
    step.commanded = pairs[i].attitude;
    step.status = StepStatus::kCompleted;
    if (pairs[i].reference_nT) {
      step.mean_nT = pairs[i].reference_nT;
    } else {
      step.total_nT = pairs[i].reference_total_nT;
    }
    steps.push_back(step);
    step.phase = "carrier";
    step.mean_nT = pairs[i].measured_nT;
    step.total_nT.reset();
    steps.push_back(step);
  }
  return steps;
}

TEST(ImportedReadings, ArePagedAsAReferenceAndACarrierStepEach) {
  TempDir dir;
  Store store(dir.db());
  const auto given = readings(2100, false);
  const int64_t id = imported(store, given);
  const std::vector<Step> all = steps_of(given);
  // Offsets and limits on either side of the block boundaries (steps 2048 and 4096).
  for (const int64_t offset : {0, 1, 2, 2045, 2047, 2048, 2049, 4095, 4199, 4200, 5000}) {
    for (const std::optional<int64_t> limit :
         {std::optional<int64_t>(0), std::optional<int64_t>(1), std::optional<int64_t>(2),
          std::optional<int64_t>(3), std::optional<int64_t>(2049), std::optional<int64_t>()}) {
      std::vector<StepRecord> got;
      store.visit_steps(id, offset, limit, [&got](const StepRecord& s) { got.push_back(s); });
      const auto first = std::min<std::size_t>(static_cast<std::size_t>(offset), all.size());
      const auto last =
          limit ? std::min(all.size(), first + static_cast<std::size_t>(*limit)) : all.size();
      ASSERT_EQ(got.size(), last - first) << "offset " << offset << " limit " << limit.value_or(-1);
      for (std::size_t k = 0; k < got.size(); ++k) {
        const Step& want = all[first + k];
        const StepRecord& s = got[k];
        ASSERT_EQ(s.phase, want.phase) << "step " << first + k;
        EXPECT_EQ(s.index, want.index);
        EXPECT_EQ(s.label, want.label);
        EXPECT_EQ(s.set, want.set);
        EXPECT_EQ(s.commanded, want.commanded);
        EXPECT_EQ(s.mean_nT, want.mean_nT);
        EXPECT_EQ(s.total_nT, want.total_nT);
        EXPECT_EQ(s.status, StepStatus::kCompleted);
        EXPECT_FALSE(s.measured || s.stddev_nT || s.started || s.unstable);
        EXPECT_EQ(s.id, 0);  // no row of its own
        EXPECT_EQ(s.session_id, id);
        EXPECT_EQ(s.sample_count, 0);
      }
    }
  }
  EXPECT_EQ(store.steps(id).size(), all.size());
}

TEST(ImportedReadings, AreCountedAsTheirStepsWereAndADeletedBlockIsRecounted) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = imported(store, readings(2500, true));
  SessionRecord s = store.session(id);
  EXPECT_EQ(s.steps, 5000);
  EXPECT_EQ(s.steps_completed, 5000);
  EXPECT_EQ(s.field_readings, 5000);
  EXPECT_EQ(s.readings, 2500);
  EXPECT_EQ(count_of(store, "SELECT pair_count FROM session_counts WHERE session_id = 1"), 2500);
  EXPECT_EQ(count_of(store, "SELECT step_count FROM session_counts WHERE session_id = 1"), 5000);
  // A hand edit: the counts follow the blocks.
  store.database().execute("DELETE FROM reading_blocks WHERE first_idx = 1024");
  s = store.session(id);
  EXPECT_EQ(s.readings, 2500 - 1024);
  EXPECT_EQ(s.steps, 2 * (2500 - 1024));
  EXPECT_EQ(store.reading_pairs(id).size(), 2500u - 1024);
}

TEST(ImportedReadings, AreRefusedWhereTheyWouldBeAmbiguous) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = imported(store, readings(10, true));
  // One call per session, and no steps beside them.
  EXPECT_THROW(store.add_readings(id, readings(3, true, 9)), std::logic_error);
  EXPECT_THROW(store.add_step(id, {.phase = "carrier", .label = "x"}), std::logic_error);
  const int64_t ran = store.create_session({.source = "run", .tool_version = "t"});
  store.add_step(ran, {.phase = "carrier", .label = "x"});
  EXPECT_THROW(store.add_readings(ran, readings(3, true)), std::logic_error);

  // Bad readings write nothing.
  auto twice = readings(3, true);
  twice[2].label = "r0";
  auto newline = readings(3, true);
  newline[1].label = "a\nb";
  auto mixed = readings(3, true);
  mixed[1] = readings(3, false)[1];
  for (const auto& bad : {twice, newline, mixed}) {
    const int64_t fresh = store.create_session({.source = "import", .tool_version = "t"});
    EXPECT_THROW(store.add_readings(fresh, bad), std::invalid_argument);
    EXPECT_EQ(store.session(fresh).readings, 0);
    EXPECT_EQ(count_of(store, "SELECT count(*) FROM reading_blocks WHERE session_id = " +
                                  std::to_string(fresh)),
              0);
  }
  EXPECT_THROW(store.add_readings(999, readings(1, true)), NotFound);
}

TEST(ImportedReadings, ABlockThatDisagreesWithItselfIsRefusedByTheSchema) {
  TempDir dir;
  Store store(dir.db());
  imported(store, readings(5, true));
  for (const char* edit :
       {"UPDATE reading_blocks SET sets = 'ffxff'", "UPDATE reading_blocks SET sets = 'ffff'",
        "UPDATE reading_blocks SET labels = 'r0\nr1'",
        "UPDATE reading_blocks SET fields = zeroblob(8)",
        "UPDATE reading_blocks SET reference = 'total'", "UPDATE reading_blocks SET count = 4"}) {
    EXPECT_THROW(store.database().execute(edit), Error) << edit;
  }
}

TEST(ImportedReadings, AreDeletedWithTheirSessionAndNoOtherSessionsReadings) {
  TempDir dir;
  Store store(dir.db());
  const int64_t gone = imported(store, readings(2500, true));
  const int64_t kept = imported(store, readings(30, false, 8));
  store.delete_session(gone);
  EXPECT_THROW(store.session(gone), NotFound);
  EXPECT_EQ(count_of(store, "SELECT count(*) FROM reading_blocks WHERE session_id = " +
                                std::to_string(gone)),
            0);
  EXPECT_EQ(store.session(kept).readings, 30);
  EXPECT_EQ(store.reading_pairs(kept).size(), 30u);
}

// A compact fit of imported readings reads back the numbers it was made with.
TEST(ImportedReadings, AStoredFitOfThemReadsBackItsReadings) {
  TempDir dir;
  Store store(dir.db());
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 5);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<ReadingPair> pairs;
  for (int i = 0; i < 1500; ++i) {
    const Vec3 F = Vec3(unit(rng), unit(rng), unit(rng)).normalized() * 48000;
    const Vec3 Fm = 1.01 * F + Vec3(200, -150, 90) + Vec3(noise(rng), noise(rng), noise(rng));
    pairs.push_back(solver::make_vector_pair("p" + std::to_string(i), ReadingSet::kFit,
                                             {static_cast<double>(i % 360), 0, 0}, F, Fm));
  }
  const int64_t id = imported(store, pairs);
  PairSource source;
  const auto read = store.reading_pairs(id, false, &source);
  const solver::FitResult made = solver::fit(read, {});
  const FitRecord stored = store.fit(id, store.add_fit(id, {}, made, {}, source));
  ASSERT_EQ(stored.result.readings.size(), made.readings.size());
  for (std::size_t i = 0; i < made.readings.size(); ++i) {
    EXPECT_EQ(stored.result.readings[i].label, made.readings[i].label);
    EXPECT_DOUBLE_EQ(stored.result.readings[i].after_nT, made.readings[i].after_nT);
    EXPECT_EQ(stored.result.readings[i].cv_after_nT.has_value(),
              made.readings[i].cv_after_nT.has_value());
  }
}

}  // namespace
}  // namespace rig::db

// The chamber's temperature per step (schema v15, issue 31): stored with the step it was read
// at, read back with the steps and beside the sensor's temperature, deleted with its step; a
// version-14 database that rig wrote migrates and takes it.
#include <gtest/gtest.h>

#include <filesystem>

#include "rig/db/store.h"
#include "temp_db.h"

namespace rig::db {
namespace {

using testing::TempDir;

Step chamber_step(int index, std::optional<double> air_c) {
  Step step;
  step.phase = "reference";
  step.index = index;
  step.label = "a" + std::to_string(index) + "@-20C";
  step.mean_nT = solver::Vec3(1, 2, 3);
  step.status = StepStatus::kCompleted;
  step.chamber_C = air_c;
  return step;
}

TEST(StepChamber, IsReadBackWithTheStepAndBesideTheSensorsTemperature) {
  TempDir dir;
  Store store(dir.db());
  NewSession info;
  info.source = "run";
  info.tool_version = "t";
  const int64_t id = store.create_session(info);
  EXPECT_FALSE(store.has_chamber_temperatures(id));
  const std::vector<Sample> samples{{0.0, solver::Vec3(1, 2, 3), -19.9},
                                    {0.1, solver::Vec3(1, 2, 3), -19.7}};
  store.add_step(id, chamber_step(0, -20.05), samples);
  store.add_step(id, chamber_step(1, std::nullopt), samples);
  EXPECT_TRUE(store.has_chamber_temperatures(id));
  const auto steps = store.steps(id);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].chamber_C, -20.05);
  EXPECT_FALSE(steps[1].chamber_C);
  const auto temperatures = store.step_temperatures(id);
  ASSERT_EQ(temperatures.size(), 2u);
  EXPECT_NEAR(temperatures[0].mean_C, -19.8, 1e-12);
  EXPECT_EQ(temperatures[0].chamber_C, -20.05);
  EXPECT_FALSE(temperatures[1].chamber_C);
  store.delete_session(id);
  Statement left(store.database(), "SELECT count(*) FROM step_chamber");
  left.step();
  EXPECT_EQ(left.get_int(0), 0);
}

TEST(SchemaV14Database, MigratesToHoldTheChambersTemperaturePerStep) {
  TempDir dir;
  std::filesystem::copy_file(std::filesystem::path(RIG_TEST_DATA_DIR) / "schema-v14" / "v14.db",
                             dir.db());
  Store store(dir.db());
  EXPECT_EQ(store.database().schema_version(), 15);
  const auto before = store.steps(1);
  ASSERT_FALSE(before.empty());
  for (const auto& step : before) EXPECT_FALSE(step.chamber_C) << step.label;
  EXPECT_FALSE(store.has_chamber_temperatures(1));
  Step step = chamber_step(static_cast<int>(before.size()), 59.9);
  step.phase = before.front().phase;
  store.add_step(1, step, std::vector<Sample>{{0.0, solver::Vec3(1, 2, 3), 60.1}});
  EXPECT_EQ(store.steps(1).back().chamber_C, 59.9);
  EXPECT_TRUE(store.has_chamber_temperatures(1));
}

}  // namespace
}  // namespace rig::db

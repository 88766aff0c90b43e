// Several magnetometers on one rig (issue 29): `[[magnetometer]]` profiles, and the simulator
// serving each on a unit id of its own, each with its own truth, noise and faults.
#include <gtest/gtest.h>

#include <cmath>

#include "batch_profile.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/magnetometer_slots.h"
#include "rig/drivers/modbus_devices.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

using rig::testing::batch_magnetometers_toml;
using rig::testing::batch_profile_text;
using std::chrono::seconds;

RigProfile batch_profile(int n) {
  return parse_profile(batch_profile_text(load_default_profile().text, n), "batch.toml");
}

std::string profile_error(const std::string& text) {
  try {
    parse_profile(text, "batch.toml");
  } catch (const ProfileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "parsed without error";
  return "";
}

TEST(BatchProfile, EveryMagnetometerIsASlotWithItsNameUnitIdAndRegisters) {
  const RigProfile p = batch_profile(3);
  ASSERT_EQ(p.magnetometers.size(), 3u);
  EXPECT_EQ(p.magnetometers[1].name, "slot2");
  EXPECT_EQ(slot_unit_id(p, 2), 4);
  EXPECT_EQ(find_slot(p, "slot3"), 2u);
  EXPECT_FALSE(find_slot(p, "slot4"));
  // One-sensor code sees the first slot.
  EXPECT_EQ(std::get<ModbusMagnetometerProfile>(p.magnetometer.kind).unit_id, 2);
  EXPECT_EQ(std::get<ModbusMagnetometerProfile>(slot_profile(p, 2).magnetometer.kind).unit_id, 4);
  EXPECT_TRUE(p.magnetometers[0].mounting.isApprox(Eigen::Matrix3d::Identity()));
}

TEST(BatchProfile, OneMagnetometerTableStaysValidAndIsOneSlot) {
  for (const char* name : {"default.toml", "command-word.toml", "plc-coils.toml"}) {
    const RigProfile p = load_profile(std::string(RIG_PROFILES_DIR) + "/" + name);
    ASSERT_EQ(p.magnetometers.size(), 1u) << name;
    EXPECT_EQ(p.magnetometers[0].name, kSingleSlotName) << name;
  }
}

TEST(BatchProfile, MountingIsARotationOfTheSensorOnTheTable) {
  std::string text = batch_profile_text(load_default_profile().text, 2);
  text.replace(text.find("name = \"slot2\""), 14, "name = \"slot2\"\nmounting_deg = [90, 0, 0]");
  const RigProfile p = parse_profile(text, "batch.toml");
  // Yaw 90: the sensor's x lies along the table's y.
  EXPECT_TRUE((p.magnetometers[1].mounting * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(BatchProfile, DuplicateNamesBadNamesAndOverlapsOnOneUnitIdAreRefusedWithTheLine) {
  std::string text = batch_profile_text(load_default_profile().text, 2);
  std::string dup = text;
  dup.replace(dup.find("name = \"slot2\""), 14, "name = \"slot1\"");
  EXPECT_NE(profile_error(dup).find("'slot1' names two magnetometers"), std::string::npos);

  std::string bad = text;
  bad.replace(bad.find("name = \"slot2\""), 14, "name = \"a/b\"");
  EXPECT_NE(profile_error(bad).find("magnetometer[a/b].name: may hold only letters"),
            std::string::npos);

  // Both on unit id 2, at the same addresses: ambiguous.
  std::string shared = text;
  shared.replace(shared.find("unit_id = 3"), 11, "unit_id = 2");
  const std::string e = profile_error(shared);
  EXPECT_NE(e.find("magnetometer[slot2].registers.sample_counter overlaps"), std::string::npos)
      << e;
  EXPECT_NE(e.find("batch.toml:"), std::string::npos) << e;
}

class BatchSim : public testing::SimTest {
 protected:
  void SetUp() override { start(batch_profile(4)); }
  void ready() {
    auto table = make_turntable(client_);
    table->connect();
    table->enable();
    table->home();
    wait_homed(*table, seconds(5));
  }
};

TEST_F(BatchSim, EachSlotAnswersOnItsUnitIdWithItsOwnTruth) {
  ready();
  for (std::size_t slot = 0; slot < 4; ++slot) {
    // 1.5 nT a sample: 20 samples average within 2 nT at 6 sigma.
    EXPECT_LT(slot_mean_error(slot, 20).cwiseAbs().maxCoeff(), 2.1) << "slot " << slot;
  }
  // Their truths differ by far more than the noise: each its own sensor.
  const Attitude at = sim_->true_attitude();
  for (std::size_t slot = 1; slot < 4; ++slot) {
    EXPECT_GT((sim_->expected_field(slot, at, false) - sim_->expected_field(0, at, false)).norm(),
              10.0);
  }
}

TEST_F(BatchSim, NoiseAndSilenceHitOnlyTheirSlot) {
  ready();
  sim_->inject(parse_fault("noise=500/slot2"));
  sim_->inject(parse_fault("silence/slot3"));
  auto noisy = make_magnetometer(slot_profile(client_, 1));
  noisy->connect();
  double spread = 0;
  const auto first = noisy->read();
  for (int i = 0; i < 5; ++i) {
    const auto r = noisy->read();
    spread = std::max(spread, std::abs(r.field_nt[0] - first.field_nt[0]));
  }
  EXPECT_GT(spread, 50.0);
  EXPECT_LT(slot_mean_error(0, 10).cwiseAbs().maxCoeff(), 3.0);
  EXPECT_LT(slot_mean_error(3, 10).cwiseAbs().maxCoeff(), 3.0);
  auto silent = make_magnetometer(slot_profile(client_, 2));
  EXPECT_THROW(
      {
        silent->connect();
        silent->read();
      },
      DeviceError);
  // A fault aimed at a magnetometer the profile does not have is refused.
  EXPECT_THROW(sim_->inject(parse_fault("silence/slot9")), ProfileError);
}

TEST(BatchFaults, SlotIsParsedOnlyForNoiseAndSilence) {
  const FaultSpec f = parse_fault("noise=2000@40/slot3");
  EXPECT_EQ(f.kind, FaultSpec::Kind::kNoise);
  EXPECT_EQ(f.slot, "slot3");
  EXPECT_EQ(f.after_requests, 40u);
  EXPECT_EQ(parse_fault("silence@3s/box1").slot, "box1");
  EXPECT_THROW(parse_fault("drop@3/slot1"), ProfileError);
  EXPECT_THROW(parse_fault("noise=3/"), ProfileError);
}

}  // namespace
}  // namespace rig::drivers

// Sensors that share a bus (issue 29, item 4): slots behind one multiplexer board (one unit id,
// adjacent register maps) read in one Modbus request; slots apart read in turn; the same
// readings either way.
#include "rig/drivers/magnetometer_bus.h"

#include <gtest/gtest.h>

#include <memory>

#include "batch_profile.h"
#include "rig/drivers/magnetometer_slots.h"
#include "rig/drivers/modbus_devices.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

RigProfile multiplexer_profile(int n, int stride) {
  return parse_profile(
      rig::testing::with_magnetometers(load_default_profile().text,
                                       rig::testing::multiplexer_magnetometers_toml(n, stride)),
      "mux.toml");
}

// A sensor that takes a new sample every 1000 simulated s (40 s at kSpeed): every read of a
// test sees the same sample, so readings taken one way and the other can be compared exactly.
MagneticTruth slow_truth() {
  MagneticTruth t = default_truth();
  t.sample_rate_hz = 0.001;
  return t;
}

class SharedBus : public testing::SimTest {
 protected:
  void SetUp() override {}
  std::vector<std::size_t> all_slots() const {
    std::vector<std::size_t> slots(client_.magnetometers.size());
    for (std::size_t i = 0; i < slots.size(); ++i) slots[i] = i;
    return slots;
  }
  // The simulator serving `n` multiplexed slots `stride` registers apart (slow_truth), and a
  // bus over every slot, connected.
  std::unique_ptr<MagnetometerBus> serve_multiplexer(int n, int stride) {
    start(multiplexer_profile(n, stride), {}, std::chrono::milliseconds(0), slow_truth());
    const auto slots = all_slots();
    auto bus = std::make_unique<MagnetometerBus>(client_, slots);
    for (std::size_t i = 0; i < slots.size(); ++i) bus->connect(i);
    return bus;
  }
  // The requests one read of every slot through the bus makes, and the readings.
  std::pair<std::uint64_t, std::vector<MagnetometerBus::Result>> read_all(MagnetometerBus& bus) {
    const auto slots = all_slots();
    const std::uint64_t before = sim_->requests_served();
    auto results = bus.read(slots);
    return {sim_->requests_served() - before, std::move(results)};
  }
};

TEST_F(SharedBus, AdjacentRegisterMapsOnOneUnitIdAreAllowedAndOverlapsRefused) {
  EXPECT_NO_THROW(multiplexer_profile(3, 9));
  EXPECT_THROW(multiplexer_profile(3, 8), ProfileError);
}

TEST_F(SharedBus, SlotsWithContiguousRegistersAreReadInOneRequest) {
  const auto bus = serve_multiplexer(3, 9);
  const auto slots = all_slots();
  const auto [requests, results] = read_all(*bus);
  EXPECT_EQ(requests, 1u);
  const BusRequests timed = bus_requests(client_, slots);
  EXPECT_EQ(timed.modbus, 1u);
  EXPECT_DOUBLE_EQ(timed.seconds, kTcpRequestS);
  for (const auto& r : results) ASSERT_TRUE(r.reading) << r.error->what();
}

TEST_F(SharedBus, SlotsApartAreReadInTurn) {
  // 100 registers apart: too far to read across. In turn, each slot's registers, then each
  // one's sample counter again (not read with the others, a counter is checked to be still
  // that of the field read).
  const auto bus = serve_multiplexer(3, 100);
  const auto slots = all_slots();
  const auto [requests, results] = read_all(*bus);
  EXPECT_EQ(requests, 6u);
  EXPECT_EQ(bus_requests(client_, slots).modbus, 6u);
  for (const auto& r : results) ASSERT_TRUE(r.reading) << r.error->what();
}

TEST(BusTiming, AnRtuRequestTakesItsFramesAtTheLinesBaud) {
  RigProfile p = multiplexer_profile(3, 9);
  p.connection.transport = RtuLine{"/dev/ttyUSB0", 9600, 'E', 8, 1};
  const std::size_t slots[] = {0, 1, 2};
  const BusRequests r = bus_requests(p, slots);
  EXPECT_EQ(r.modbus, 1u);
  // 27 registers: 8 + 5 + 54 bytes and two 3.5-character silences, 11 bits each, at 9600 Bd.
  EXPECT_NEAR(r.seconds, (8 + 5 + 54 + 7) * 11.0 / 9600, 1e-12);
}

TEST_F(SharedBus, TheGroupedReadGivesWhatReadsInTurnGive) {
  const auto bus = serve_multiplexer(3, 9);
  const auto slots = all_slots();
  const auto [requests, grouped] = read_all(*bus);
  for (std::size_t i = 0; i < slots.size(); ++i) {
    auto alone = make_magnetometer(slot_profile(client_, i));
    alone->connect();
    const MagnetometerReading r = alone->read();
    ASSERT_TRUE(grouped[i].reading);
    const MagnetometerReading& g = *grouped[i].reading;
    ASSERT_EQ(g.sample, r.sample) << "slot " << i << ": a new sample came between the reads";
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(g.field_nt[k], r.field_nt[k]) << i << k;
    EXPECT_EQ(g.temperature_c, r.temperature_c);
  }
  // Each slot its own sensor: the three readings differ.
  EXPECT_NE(grouped[0].reading->field_nt[0], grouped[1].reading->field_nt[0]);
  EXPECT_NE(grouped[1].reading->field_nt[0], grouped[2].reading->field_nt[0]);
}

TEST_F(SharedBus, ASlotWhoseSampleDoesNotMoveGetsItsErrorAndOnlyItsOwn) {
  start(multiplexer_profile(2, 9), {}, std::chrono::milliseconds(0), slow_truth());
  RigProfile p = client_;
  // The first slot's counter read as seen; the second is new to the bus.
  std::get<ModbusMagnetometerProfile>(p.magnetometers[0].magnetometer.kind).sample_timeout =
      std::chrono::milliseconds(30);
  MagnetometerBus bus(p, all_slots());
  bus.connect(0);
  bus.connect(1);
  ASSERT_TRUE(bus.member(0).read().sample);
  const auto [requests, results] = read_all(bus);
  ASSERT_TRUE(results[0].error);
  EXPECT_NE(std::string(results[0].error->what()).find("no new sample within 30 ms"),
            std::string::npos)
      << results[0].error->what();
  EXPECT_TRUE(results[1].reading);
}

}  // namespace
}  // namespace rig::drivers

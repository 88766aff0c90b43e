// A magnetometer on a port of its own (issue 29, "on one server or on one port each"): a slot's
// own [magnetometer.connection], served by the simulator on a port of its own.
#include <gtest/gtest.h>

#include "batch_profile.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/magnetometer_bus.h"
#include "rig/drivers/magnetometer_slots.h"
#include "rig/drivers/modbus_devices.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

// slot1 on the profile's connection (unit id 2); slot2 on a connection of its own, unit id 1,
// at the registers the turntable's unit id 1 also has in use elsewhere: a device of its own.
std::string own_port_toml(const std::string& connection) {
  return rig::testing::slot_toml(1, 2, 100) + rig::testing::slot_toml(2, 1, 100) +
         "[magnetometer.connection]\n" + connection + "\n\n";
}

RigProfile own_port_profile(const std::string& connection = "transport = \"tcp\"\nport = 0") {
  return parse_profile(
      rig::testing::with_magnetometers(load_default_profile().text, own_port_toml(connection)),
      "ports.toml");
}

class SlotPorts : public testing::SimTest {
 protected:
  void SetUp() override {
    start(own_port_profile());
    // The client reaches slot2 where the simulator serves it, with the same tight timeouts.
    Connection own = client_.connection;
    own.transport = TcpEndpoint{"127.0.0.1", *sim_->slot_port(1)};
    client_.magnetometers[1].connection = own;
  }
};

TEST(SlotConnection, ASlotMayNameItsOwnConnection) {
  const RigProfile p = own_port_profile("transport = \"tcp\"\nhost = \"10.0.0.7\"\nport = 1503");
  EXPECT_FALSE(slot_has_own_connection(p, 0));
  ASSERT_TRUE(slot_has_own_connection(p, 1));
  const auto tcp = std::get<TcpEndpoint>(slot_connection(p, 1).transport);  // a copy: by value
  EXPECT_EQ(tcp.host, "10.0.0.7");
  EXPECT_EQ(tcp.port, 1503);
  EXPECT_EQ(slot_unit_id(p, 1), 1);
  // One sensor's drivers reach it there.
  EXPECT_EQ(std::get<TcpEndpoint>(slot_profile(p, 1).connection.transport).port, 1503);
  EXPECT_EQ(std::get<TcpEndpoint>(slot_profile(p, 0).connection.transport).port, 1502);
  // Its keys are [connection]'s, checked as those are.
  EXPECT_THROW(own_port_profile("transport = \"tcp\"\nbaud = 9600"), ProfileError);
}

TEST_F(SlotPorts, TheSimulatorServesASlotOnAPortOfItsOwn) {
  ASSERT_TRUE(sim_->slot_port(1));
  EXPECT_NE(*sim_->slot_port(1), sim_->port());
  EXPECT_FALSE(sim_->slot_port(0));
  // 1.5 nT a sample: 20 samples average within 2 nT at 6 sigma.
  EXPECT_LT(slot_mean_error(0, 20).cwiseAbs().maxCoeff(), 2.1);
  EXPECT_LT(slot_mean_error(1, 20).cwiseAbs().maxCoeff(), 2.1);
}

TEST_F(SlotPorts, ABusReadsBothAndSilenceOnTheOwnPortHitsOnlyThatSlot) {
  const std::size_t slots[] = {0, 1};
  MagnetometerBus bus(client_, slots);
  bus.connect(0);
  bus.connect(1);
  auto results = bus.read(slots);
  ASSERT_TRUE(results[0].reading);
  ASSERT_TRUE(results[1].reading);
  sim_->inject(parse_fault("silence/slot2"));
  results = bus.read(slots);
  EXPECT_TRUE(results[0].reading);
  EXPECT_TRUE(results[1].error);
}

}  // namespace
}  // namespace rig::drivers

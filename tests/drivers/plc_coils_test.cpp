// A PLC-driven table (issue 32) through the real driver and the simulator serving
// drivers/profiles/plc-coils.toml over loopback: commands are coils (a level enable, pulses the
// PLC clears on its scan), every flag a discrete input.
#include <gtest/gtest.h>
#include <modbus/modbus.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/simulator.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

const std::string kPlcCoilsFile = std::string(RIG_PROFILES_DIR) + "/plc-coils.toml";

class PlcCoils : public testing::SimTest {
 protected:
  void SetUp() override { start(load_profile(kPlcCoilsFile), {}, milliseconds(10)); }

  // The coil as the simulator holds it, read by a plain libmodbus client.
  int coil(int address) {
    modbus_t* ctx = modbus_new_tcp("127.0.0.1", sim_->port());
    EXPECT_EQ(modbus_connect(ctx), 0);
    std::uint8_t bit = 2;
    EXPECT_EQ(modbus_read_bits(ctx, address, 1, &bit), 1);
    modbus_close(ctx);
    modbus_free(ctx);
    return bit;
  }
};

TEST_F(PlcCoils, EnableHomeMoveAndDisableThroughCoilsTheDeviceClears) {
  ModbusTurntable table(client_);
  table.connect();
  table.enable();
  EXPECT_EQ(sim_->last_command()->name, "enable");
  EXPECT_EQ(coil(0), 1);  // the level enable stays set
  table.home();
  EXPECT_EQ(coil(1), 0);  // taken: the PLC cleared it before home() returned
  wait_homed(table, seconds(10));
  table.move_to({12.5, -4.0, 3.0});
  EXPECT_EQ(sim_->last_command()->name, "move");
  const TurntableStatus s = wait_in_position(table, {12.5, -4.0, 3.0}, seconds(10));
  EXPECT_NEAR(s.axes[1].position_deg, -4.0, 0.01);
  EXPECT_TRUE(s.axes[2].in_position);
  table.disable();
  EXPECT_EQ(sim_->last_command()->name, "disable");
  EXPECT_EQ(coil(0), 0);
  EXPECT_FALSE(table.status().enabled);
}

TEST_F(PlcCoils, APulseTheDeviceNeverClearsFailsNamingTheCoil) {
  ModbusTurntable table(client_);
  table.connect();
  table.enable();
  sim_->inject(parse_fault("ignore"));  // the PLC stops taking commands
  try {
    table.home();
    FAIL() << "home() returned";
  } catch (const DeviceFault& e) {
    FAIL() << "not a fault of the table: " << e.what();
  } catch (const DeviceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pulse coil 1 not cleared by the device within 1000 ms"), std::string::npos)
        << what;
    EXPECT_NE(what.find("turntable.commands.home"), std::string::npos) << what;
  }
  EXPECT_EQ(coil(1), 1);
}

TEST_F(PlcCoils, APulseRigClearsAfterPulseMsResetsAFault) {
  RigProfile profile = load_profile(kPlcCoilsFile);
  std::string text = profile.text;
  const std::string from = "reset  = { table = \"coil\", address = 4 }";
  text.replace(text.find(from), from.size(),
               "reset  = { table = \"coil\", address = 4, pulse_ms = 30 }");
  // A status fresh at every request: the fault shows at the next read.
  start(parse_profile(text, "plc-pulse-ms.toml"));
  ModbusTurntable table(client_);
  table.connect();
  table.enable();
  sim_->inject(parse_fault("fault"));
  table.status();  // a request: the fault fires
  ASSERT_TRUE(table.status().fault);
  table.reset_fault();
  EXPECT_FALSE(table.status().fault);
  EXPECT_EQ(sim_->last_command()->name, "reset");
  EXPECT_EQ(coil(4), 0);  // rig wrote the 0 itself
}

// A PLC with only table-wide inputs ("some axis moving", "every axis in position"): one input
// shared by the three axes is the table's, composed so by the simulator and read so by rig.
TEST_F(PlcCoils, TableWideMovingAndInPositionInputsServeEveryAxis) {
  std::string text = load_profile(kPlcCoilsFile).text;
  for (const char* axis_bits :
       {"status_bits = { moving = { table = \"discrete\", address = 10 }, in_position = { "
        "table = \"discrete\", address = 11 } }\n",
        "status_bits = { moving = { table = \"discrete\", address = 12 }, in_position = { "
        "table = \"discrete\", address = 13 } }\n",
        "status_bits = { moving = { table = \"discrete\", address = 14 }, in_position = { "
        "table = \"discrete\", address = 15 } }\n"}) {
    const auto at = text.find(axis_bits);
    ASSERT_NE(at, std::string::npos) << axis_bits;
    text.erase(at, std::string(axis_bits).size());
  }
  const std::string homed = "homed = { table = \"discrete\", address = 1 }";
  text.replace(text.find(homed), homed.size(),
               homed + "\nmoving = { table = \"discrete\", address = 2 }" +
                   "\nin_position = { table = \"discrete\", address = 3 }");
  start(parse_profile(text, "plc-table-wide.toml"), {}, milliseconds(10));
  ASSERT_EQ(client_.turntable.status_words.size(), 6u);  // enabled, homed, moving, in pos., ...
  ModbusTurntable table(client_);
  table.connect();
  table.enable();
  table.home();
  wait_homed(table, seconds(10));
  table.move_to({0.0, 0.0, 20.0});  // theta alone moves: every axis reads "moving"
  // Until the move shows (a scan or two) or has ended without ever showing on every axis.
  bool all_moving = false;
  bool arrived = false;
  const auto deadline = std::chrono::steady_clock::now() + seconds(5);
  while (!all_moving && !arrived && std::chrono::steady_clock::now() < deadline) {
    const TurntableStatus st = table.status();
    all_moving = st.axes[0].moving && st.axes[1].moving && st.axes[2].moving;
    arrived = st.all_in_position() && std::abs(st.axes[2].position_deg - 20.0) < 0.01;
  }
  EXPECT_TRUE(all_moving);
  const TurntableStatus s = wait_in_position(table, {0.0, 0.0, 20.0}, seconds(10));
  EXPECT_NEAR(s.axes[2].position_deg, 20.0, 0.01);
  EXPECT_TRUE(s.axes[0].in_position && s.axes[1].in_position);
}

// The uint32 sample counter (DCBA) wraps at 2^32 as the instrument's does, and a wrapped value
// is still a new sample: a magnetometer sampling at 100 MHz of simulated time passes 2^32 after
// 43 simulated seconds, under 2 real seconds at the fixture's speed.
TEST_F(PlcCoils, AUint32SampleCounterThatWrapsStillGivesNewSamples) {
  MagneticTruth fast = default_truth();
  fast.sample_rate_hz = 1e8;
  start(load_profile(kPlcCoilsFile), {}, milliseconds(0), fast);
  ModbusMagnetometer magnetometer(client_);
  magnetometer.connect();
  std::uint64_t previous = *magnetometer.read().sample;
  bool wrapped = false;
  const auto deadline = std::chrono::steady_clock::now() + seconds(10);
  while (!wrapped && std::chrono::steady_clock::now() < deadline) {
    const MagnetometerReading r = magnetometer.read();
    ASSERT_TRUE(r.sample);
    EXPECT_LE(*r.sample, 0xFFFFFFFFu);
    EXPECT_NE(*r.sample, previous);
    EXPECT_NEAR(std::hypot(r.field_nt[0], r.field_nt[1], r.field_nt[2]), 46700.0, 600.0);
    wrapped = *r.sample < previous;
    previous = *r.sample;
  }
  EXPECT_TRUE(wrapped) << "the counter never wrapped; last " << previous;
}

}  // namespace
}  // namespace rig::drivers

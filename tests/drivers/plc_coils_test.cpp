// A PLC-driven table (issue 32) through the real driver and the simulator serving
// drivers/profiles/plc-coils.toml over loopback: commands are coils (a level enable, pulses the
// PLC clears on its scan), every flag a discrete input.
#include <gtest/gtest.h>
#include <modbus/modbus.h>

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

}  // namespace
}  // namespace rig::drivers

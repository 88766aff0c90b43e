// Issue 10: the simulator remembers what the turntable was last told, and with a command log
// writes one line per command, so that a test can assert "the last command was stop".
#include <gtest/gtest.h>
#include <modbus/modbus.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/simulator.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

using std::chrono::seconds;

std::vector<std::string> lines_of(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class CommandLogTest : public testing::SimTest {};

TEST_F(CommandLogTest, LastCommandIsWhatTheTableWasLastTold) {
  EXPECT_FALSE(sim_->last_command());
  ModbusTurntable turntable(client_);
  turntable.enable();
  EXPECT_EQ(sim_->last_command()->name, "enable");
  turntable.home();
  EXPECT_EQ(sim_->last_command()->name, "home");
  wait_homed(turntable, seconds(5));
  turntable.move_to({10.0, 0.0, 0.0});
  EXPECT_EQ(sim_->last_command()->name, "move");
  EXPECT_EQ(sim_->last_command()->code, client_.turntable.command_of(TableCommand::kMove).code);
  turntable.stop();
  EXPECT_EQ(sim_->last_command()->name, "stop");
  EXPECT_GT(sim_->last_command()->seconds, 0.0);
}

TEST_F(CommandLogTest, ACodeThatIsNoCommandIsLoggedAsItsNumber) {
  modbus_t* ctx = modbus_new_tcp("127.0.0.1", sim_->port());
  ASSERT_NE(ctx, nullptr);
  modbus_set_slave(ctx, 1);
  ASSERT_EQ(modbus_connect(ctx), 0);
  EXPECT_EQ(modbus_write_register(ctx, client_.turntable.command->address, 77), 1);
  modbus_close(ctx);
  modbus_free(ctx);
  ASSERT_TRUE(sim_->last_command());
  EXPECT_EQ(sim_->last_command()->name, "77");
}

TEST(CommandLogFile, HasOneFlushedLinePerCommandAppended) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("rig-command-log-" + std::to_string(getpid()) + ".txt");
  std::filesystem::remove(path);
  {
    std::ofstream(path) << "earlier run\n";  // appended to, never truncated
  }
  SimOptions options;
  options.profile = load_default_profile();
  options.port = 0;
  options.speed = testing::kSpeed;
  options.command_log = path;
  Simulator sim(options);
  sim.start();
  RigProfile client = load_default_profile();
  apply_endpoint(client, "127.0.0.1:" + std::to_string(sim.port()));
  ModbusTurntable turntable(client);
  turntable.enable();
  turntable.home();
  wait_homed(turntable, seconds(5));
  EXPECT_TRUE(turntable.stop());
  // Read while the simulator still runs: each line is flushed as it is written.
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "earlier run");
  const std::regex line(R"(\d+\.\d{3} (\w+))");
  std::smatch m;
  std::vector<std::string> names;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    ASSERT_TRUE(std::regex_match(lines[i], m, line)) << lines[i];
    names.push_back(m[1]);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"enable", "home", "stop"}));
  sim.stop();
  std::filesystem::remove(path);
}

TEST(CommandLogFile, AnUnwritableLogIsRefusedAtStart) {
  SimOptions options;
  options.profile = load_default_profile();
  options.port = 0;
  options.command_log = "/nonexistent-dir/rig-command.log";
  EXPECT_THROW(Simulator{options}, DeviceError);
}

}  // namespace
}  // namespace rig::drivers

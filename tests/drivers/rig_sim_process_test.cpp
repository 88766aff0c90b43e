// `rig sim` as a process, as a lab would run it: started on a free port, ready when it prints
// its line, driven through the drivers and the `rig probe` / `rig move` commands, stopped with
// SIGTERM by pid (never by name).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <modbus/modbus.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"

extern char** environ;

namespace rig::drivers {
namespace {

using std::chrono::seconds;

// A child process with its stdout on a pipe; killed and reaped if still running at the end.
class Child {
 public:
  explicit Child(std::vector<std::string> args, bool merge_stderr = false) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    if (merge_stderr) posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    out_ = fds[0];
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // One line of stdout, or "" after the timeout.
  std::string line(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string l = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return l;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return "";
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[512];
      const ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return "";
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  std::string rest() {
    std::string all = buffer_;
    char chunk[512];
    ssize_t n;
    while ((n = read(out_, chunk, sizeof chunk)) > 0)
      all.append(chunk, static_cast<std::size_t>(n));
    return all;
  }
  // Exit status (128 + signal when killed).
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  void terminate() const { kill(pid_, SIGTERM); }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string buffer_;
};

struct CommandResult {
  int status;
  std::string out;
};

CommandResult rig(std::vector<std::string> args) {
  args.insert(args.begin(), RIG_BINARY);
  Child child(std::move(args), /*merge_stderr=*/true);
  std::string out = child.rest();
  return {child.wait(), out};
}

class RigSimProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(RIG_BINARY)) GTEST_SKIP() << RIG_BINARY << " is not built";
  }
  // Starts `rig sim` with extra arguments; returns the port from its ready line.
  int start(std::vector<std::string> extra = {}, bool merge_stderr = false,
            const std::string& speed = "25") {
    std::vector<std::string> args{RIG_BINARY, "sim", "--port", "0",
                                  "--speed",  speed, "--seed", "3"};
    args.insert(args.end(), extra.begin(), extra.end());
    sim_ = std::make_unique<Child>(args, merge_stderr);
    EXPECT_TRUE(sim_->started());
    const std::string ready = sim_->line(std::chrono::seconds(20));
    std::smatch m;
    const std::regex pattern(R"(listening 127\.0\.0\.1:(\d+))");
    if (!std::regex_match(ready, m, pattern)) {
      ADD_FAILURE() << "no ready line, got '" << ready << "'";
      return 0;
    }
    return std::stoi(m[1]);
  }
  std::string endpoint(int port) const { return "127.0.0.1:" + std::to_string(port); }

  std::unique_ptr<Child> sim_;
};

// The second shipped profile, with the device behaviours of a real controller: its status on a
// 5 ms cycle, the heading reported in [0, 360).
TEST_F(RigSimProcess, ServesTheCommandWordProfileAsAVendorTableWould) {
  const std::string file = std::string(RIG_PROFILES_DIR) + "/command-word.toml";
  const int port = start({"--rig", file, "--status-refresh-ms", "5", "--wrap-continuous"});
  ASSERT_GT(port, 0);
  EXPECT_NE(sim_->line(seconds(5)).find("serving rig profile 'command-word-table'"),
            std::string::npos);

  RigProfile profile = load_profile(file);
  apply_endpoint(profile, endpoint(port));
  ModbusTurntable turntable(profile);
  turntable.enable();
  turntable.home();
  wait_homed(turntable, seconds(20));
  // 685.78 deg is the same heading as 325.78: the device reports the latter, and the move is
  // done all the same.
  turntable.move_to({685.78, -4.0, 8.0});
  const TurntableStatus s = wait_in_position(turntable, {685.78, -4.0, 8.0}, seconds(60));
  EXPECT_NEAR(s.axes[0].position_deg, 325.78, 0.01);
  EXPECT_NEAR(s.axes[2].position_deg, 8.0, 0.01);
  ModbusMagnetometer magnetometer(profile);
  const MagnetometerReading first = magnetometer.read();
  const MagnetometerReading second = magnetometer.read();
  EXPECT_NE(*first.sample, *second.sample);  // the uint16 counter moves on
  EXPECT_NEAR(std::hypot(first.field_nt[0], first.field_nt[1], first.field_nt[2]), 46700.0, 600.0);
  turntable.stop();

  sim_->terminate();
  EXPECT_EQ(sim_->wait(), 0);
}

// Issue 32: a PLC's map (coils, discrete inputs) served by `rig sim`, jogged and probed by rig
// from the profile alone; probe says which input each flag came from.
TEST_F(RigSimProcess, ServesThePlcCoilsProfileAndProbeShowsWhereEachFlagIsRead) {
  const std::string file = std::string(RIG_PROFILES_DIR) + "/plc-coils.toml";
  const int port = start({"--rig", file, "--status-refresh-ms", "10"});
  ASSERT_GT(port, 0);
  EXPECT_NE(sim_->line(seconds(5)).find("serving rig profile 'plc-coils-table'"),
            std::string::npos);
  const CommandResult move =
      rig({"--rig", file, "--endpoint", endpoint(port), "move", "30", "-10", "5"});
  EXPECT_EQ(move.status, 0) << move.out;
  const auto at = move.out.find("in position: phi ");
  ASSERT_NE(at, std::string::npos) << move.out;
  EXPECT_NEAR(std::stod(move.out.substr(at + 17)), 30.0, 0.01) << move.out;
  const CommandResult probe =
      rig({"--rig", file, "--endpoint", endpoint(port), "probe", "--samples", "3"});
  EXPECT_EQ(probe.status, 0) << probe.out;
  for (const char* line : {"  enabled: discrete input 0\n", "  estop: discrete input 5\n",
                           "  phi homed: discrete input 1\n", "  gamma moving: discrete input 12\n",
                           "  theta in_position: discrete input 15\n"}) {
    EXPECT_NE(probe.out.find(line), std::string::npos) << line << probe.out;
  }
  const CommandResult json =
      rig({"--json", "--rig", file, "--endpoint", endpoint(port), "probe", "--samples", "3"});
  EXPECT_TRUE(std::regex_search(json.out, std::regex(R"("fault":\s*"discrete input 4")")))
      << json.out;
  sim_->terminate();
  EXPECT_EQ(sim_->wait(), 0);
}

TEST_F(RigSimProcess, ServesTheDefaultProfileAndStopsOnSigterm) {
  const int port = start();
  ASSERT_GT(port, 0);
  EXPECT_NE(sim_->line(seconds(5)).find("serving rig profile 'rig-sim'"), std::string::npos);

  RigProfile profile = load_default_profile();
  apply_endpoint(profile, endpoint(port));
  ModbusTurntable turntable(profile);
  turntable.enable();
  turntable.home();
  wait_homed(turntable, seconds(10));
  turntable.move_to({90.0, 4.0, -8.0});
  const TurntableStatus s = wait_in_position(turntable, {90.0, 4.0, -8.0}, seconds(10));
  EXPECT_NEAR(s.axes[0].position_deg, 90.0, 0.01);
  ModbusMagnetometer magnetometer(profile);
  const MagnetometerReading r = magnetometer.read();
  EXPECT_NEAR(std::hypot(r.field_nt[0], r.field_nt[1], r.field_nt[2]), 46700.0, 600.0);
  turntable.stop();

  sim_->terminate();
  EXPECT_EQ(sim_->wait(), 0);
}

// Issue 31: rig probe shows the sensor's temperature and the chamber's, with its setpoint
// (the default profile has a chamber; the simulator's starts at the truth's temperature).
TEST_F(RigSimProcess, ProbeShowsTheSensorAndChamberTemperatures) {
  const std::filesystem::path truth = std::filesystem::temp_directory_path() /
                                      ("probe-chamber-" + std::to_string(getpid()) + ".toml");
  std::ofstream(truth) << "[sensor]\ntemperature = 31.5\n";
  const int port = start({"--truth", truth.string()});
  ASSERT_GT(port, 0);
  const CommandResult text = rig({"--endpoint", endpoint(port), "probe", "--samples", "2"});
  const CommandResult json =
      rig({"--json", "--endpoint", endpoint(port), "probe", "--samples", "2"});
  std::filesystem::remove(truth);
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("chamber 31.50 C (setpoint 31.50 C)\n"), std::string::npos) << text.out;
  EXPECT_TRUE(std::regex_search(text.out, std::regex(R"(  temperature 31\.[45]\d C\n)")))
      << text.out;
  EXPECT_TRUE(std::regex_search(json.out, std::regex(R"("measured_C":\s*31\.5)"))) << json.out;
  sim_->terminate();
  EXPECT_EQ(sim_->wait(), 0);
}

// Issue 27: rig probe --noise measures the noise model a profile states, here the truth's
// 2 nT a sample, sampled fast so that a few hundred samples take a moment.
TEST_F(RigSimProcess, ProbeNoiseMeasuresTheSensorsWhiteNoise) {
  const std::filesystem::path truth = std::filesystem::temp_directory_path() /
                                      ("probe-noise-" + std::to_string(getpid()) + ".toml");
  std::ofstream(truth) << "[sensor]\nnoise = 2.0\nsample_rate = 2000\n";
  const int port = start({"--truth", truth.string()});
  ASSERT_GT(port, 0);
  const CommandResult probe =
      rig({"--json", "--endpoint", endpoint(port), "probe", "--noise", "--samples", "600"});
  std::filesystem::remove(truth);
  ASSERT_EQ(probe.status, 0) << probe.out;
  std::smatch m;
  std::string rest = probe.out;
  int axes = 0;
  while (std::regex_search(rest, m, std::regex(R"("white_nT":\s*([0-9.eE+-]+))"))) {
    EXPECT_NEAR(std::stod(m[1]) / 2.0, 1.0, 0.15) << probe.out;
    ++axes;
    rest = m.suffix();
  }
  EXPECT_EQ(axes, 3) << probe.out;
  const CommandResult text =
      rig({"--endpoint", endpoint(port), "probe", "--noise", "--samples", "60"});
  EXPECT_NE(text.out.find("noise_nT = ["), std::string::npos) << text.out;
  sim_->terminate();
  EXPECT_EQ(sim_->wait(), 0);
}

TEST_F(RigSimProcess, ProbeAndMoveCommandsTalkToIt) {
  const int port = start();
  ASSERT_GT(port, 0);
  const CommandResult move = rig({"--endpoint", endpoint(port), "move", "45", "12", "16"});
  EXPECT_EQ(move.status, 0) << move.out;
  EXPECT_NE(move.out.find("in position: phi "), std::string::npos) << move.out;
  const CommandResult probe =
      rig({"--json", "--endpoint", endpoint(port), "probe", "--samples", "5"});
  EXPECT_EQ(probe.status, 0) << probe.out;
  EXPECT_TRUE(std::regex_search(probe.out, std::regex(R"("homed":\s*true)"))) << probe.out;
  EXPECT_NE(probe.out.find("\"stddev_nT\""), std::string::npos) << probe.out;
  const CommandResult outside = rig({"move", "0", "95", "0", "--endpoint", endpoint(port)});
  EXPECT_EQ(outside.status, 2);
}

TEST_F(RigSimProcess, EmergencyStopExitsThree) {
  // Request 13 comes before the move can end however slowly rig polls (connect, enable and its
  // confirmation, homing, the move's writes take more); @30 raced the move's polling under load.
  const int port = start({"--fault", "estop@12"});
  ASSERT_GT(port, 0);
  const CommandResult move = rig({"--endpoint", endpoint(port), "move", "300", "0", "0"});
  EXPECT_EQ(move.status, 3) << move.out;
}

// Issue 26: homing says where the axes are once a second, so that a long homing never looks
// hung; a continuous axis at 170 degrees homes the short way (back through 0).
TEST_F(RigSimProcess, HomingReportsTheAxesAsItGoes) {
  const std::filesystem::path truth =
      std::filesystem::temp_directory_path() / ("homing-" + std::to_string(getpid()) + ".toml");
  std::ofstream(truth) << "[turntable]\nstart = [170.0, 40.0, 0.0]\n";
  // Speed 1: 170 degrees at the default profile's 30 deg/s take about 6 s.
  const int port = start({"--truth", truth.string()}, false, "1");
  std::filesystem::remove(truth);
  ASSERT_GT(port, 0);
  const CommandResult home = rig({"--endpoint", endpoint(port), "home"});
  EXPECT_EQ(home.status, 0) << home.out;
  EXPECT_NE(home.out.find("rig home: homing: at ("), std::string::npos) << home.out;
  sim_->terminate();
  EXPECT_EQ(sim_->wait(), 0);
}

// Issue 10: the shipped profile's watchdog (1000 ms) trips in `rig sim` with one stderr line,
// and --command-log records what the table was told.
TEST_F(RigSimProcess, WatchdogTripsWithOneLineAndCommandsAreLogged) {
  const auto log = std::filesystem::temp_directory_path() /
                   ("rig-sim-commands-" + std::to_string(getpid()) + ".txt");
  std::filesystem::remove(log);
  const int port = start({"--command-log", log.string()}, /*merge_stderr=*/true);
  ASSERT_GT(port, 0);
  RigProfile profile = load_default_profile();
  apply_endpoint(profile, endpoint(port));
  ModbusTurntable turntable(profile);
  turntable.enable();
  turntable.home();
  wait_homed(turntable, seconds(10));
  turntable.move_to({3000.0, 0.0, 0.0});  // 4 real seconds at --speed 25
  // One beat, then silence, as from a rig process that hung mid-move.
  modbus_t* hung = modbus_new_tcp("127.0.0.1", port);
  ASSERT_NE(hung, nullptr);
  modbus_set_slave(hung, profile.connection.unit_id);
  ASSERT_EQ(modbus_connect(hung), 0);
  EXPECT_EQ(modbus_write_register(hung, profile.turntable.watchdog->counter.address, 1), 1);
  modbus_close(hung);
  modbus_free(hung);
  std::string line;
  const auto deadline = std::chrono::steady_clock::now() + seconds(5);
  while (line.find("rig sim: watchdog") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline)
    line = sim_->line(seconds(5));
  EXPECT_EQ(line, "rig sim: watchdog: no heartbeat within 1000 ms; every axis stopped, fault 0x57");
  const TurntableStatus s = turntable.status();
  EXPECT_TRUE(s.fault);
  EXPECT_EQ(s.fault_code, 0x57);
  EXPECT_FALSE(s.any_moving());
  EXPECT_TRUE(turntable.stop());  // at rest already: confirmed at once

  std::ifstream in(log);
  std::vector<std::string> names;
  for (std::string entry; std::getline(in, entry);)
    names.push_back(entry.substr(entry.find(' ') + 1));
  EXPECT_EQ(names, (std::vector<std::string>{"enable", "home", "move", "stop"}));
  sim_->terminate();
  EXPECT_EQ(sim_->wait(), 0);
  std::filesystem::remove(log);
}

TEST_F(RigSimProcess, BadProfileExitsTwoWithFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("rig-bad-profile-" + std::to_string(getpid()) + ".toml");
  {
    std::ofstream f(path);
    f << "name = \"x\"\n[connection]\ntransport = \"tcp\"\nspeed = 3\n";
  }
  const CommandResult run = rig({"--rig", path.string(), "probe"});
  std::filesystem::remove(path);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.out.find(path.string() + ":4: unknown key 'connection.speed'"), std::string::npos)
      << run.out;
}

}  // namespace
}  // namespace rig::drivers

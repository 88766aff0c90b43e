// A client nobody here wrote: mbpoll (Debian package) reads the simulator's status registers
// and, with its own float decoding, the measured angles.
#include <gtest/gtest.h>
#include <stdio.h>

#include <array>
#include <cstdlib>
#include <map>
#include <regex>
#include <string>

#include "rig/drivers/modbus_devices.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

using testing::SimTest;

bool have_mbpoll() { return std::system("command -v mbpoll >/dev/null 2>&1") == 0; }

// Runs mbpoll once and returns "[address]: value" lines as a map.
std::map<int, std::string> mbpoll(const std::string& args) {
  const std::string command = "mbpoll -m tcp -a 1 -0 -1 -o 2 " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::map<int, std::string> values;
  if (!pipe) return values;
  std::array<char, 512> line{};
  const std::regex value(R"(^\[(\d+)\]:\s+(\S+))");
  std::string all;
  while (fgets(line.data(), static_cast<int>(line.size()), pipe.get())) {
    all += line.data();
    std::cmatch m;
    if (std::regex_search(line.data(), m, value)) values[std::stoi(m[1])] = m[2];
  }
  if (values.empty()) ADD_FAILURE() << command << "\n" << all;
  return values;
}

class Mbpoll : public SimTest {};

TEST_F(Mbpoll, ReadsTheStatusAndPositionRegisters) {
  if (!have_mbpoll()) GTEST_SKIP() << "mbpoll is not on PATH (scripts/setup installs it)";
  ModbusTurntable turntable(client_);
  turntable.enable();
  turntable.home();
  wait_homed(turntable, std::chrono::seconds(5));
  const TurntableStatus s = turntable.status();
  ASSERT_TRUE(s.enabled);

  const std::string port = " -p " + std::to_string(sim_->port()) + " 127.0.0.1";
  // Status word, fault code and the three axis words: input registers 0..4.
  const auto words = mbpoll("-t 3 -r 0 -c 5" + port);
  ASSERT_EQ(words.size(), 5u);
  EXPECT_EQ(words.at(0), "1");  // enabled (bit 0), no fault, no e-stop
  EXPECT_EQ(words.at(1), "0");  // fault code
  // homed (bit 2) and in-position (bit 1): 6 on every axis.
  for (int a = 2; a <= 4; ++a) EXPECT_EQ(words.at(a), "6") << "axis word " << a;

  // Positions are float32 with the low word first: mbpoll's default word order.
  const auto angles = mbpoll("-t 3:float -r 10 -c 3" + port);
  ASSERT_EQ(angles.size(), 3u);
  int k = 0;
  for (const auto& [address, text] : angles) {
    EXPECT_NEAR(std::stod(text), 0.0, 0.01) << "register " << address;
    EXPECT_NEAR(std::stod(text), s.axes[static_cast<std::size_t>(k++)].position_deg, 0.01);
  }
}

}  // namespace
}  // namespace rig::drivers

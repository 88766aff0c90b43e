// The serial-line magnetometer over a pseudo-terminal pair: we hold the master, the driver
// opens the slave as if it were the instrument's RS-232 port.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <string>

#include "rig/drivers/errors.h"
#include "rig/drivers/serial_line_magnetometer.h"

namespace rig::drivers {
namespace {

class Pty {
 public:
  Pty() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) return;
    slave_ = ptsname(master_);
  }
  ~Pty() {
    if (master_ >= 0) close(master_);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  const std::string& slave() const { return slave_; }
  void send(const std::string& text) const {
    ASSERT_EQ(write(master_, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  }

 private:
  int master_ = -1;
  std::string slave_;
};

SerialLineMagnetometerProfile profile_for(const std::string& device) {
  SerialLineMagnetometerProfile p;
  p.line.device = device;
  p.line.baud = 9600;
  p.pattern = R"(X=(?<x>[-+0-9.]+) Y=(?<y>[-+0-9.]+) Z=(?<z>[-+0-9.]+)( T=(?<t>[-+0-9.]+))?)";
  p.scale = 10.0;  // the instrument counts in units of 10 nT
  p.read_timeout = std::chrono::milliseconds(200);
  return p;
}

TEST(SerialLineMagnetometer, ReadsMatchingLinesOverAPseudoTerminal) {
  Pty pty;
  ASSERT_FALSE(pty.slave().empty());
  SerialLineMagnetometer m(profile_for(pty.slave()));
  m.connect();
  pty.send("FVM-400 ready\r\nX=-1781.1 Y=+2448.5 Z=3550.4 T=22.5\r\nX=1 Y=2 Z=3\n");
  const MagnetometerReading r = m.read();  // the banner line is skipped
  EXPECT_DOUBLE_EQ(r.field_nt[0], -17811.0);
  EXPECT_DOUBLE_EQ(r.field_nt[1], 24485.0);
  EXPECT_DOUBLE_EQ(r.field_nt[2], 35504.0);
  ASSERT_TRUE(r.temperature_c);
  EXPECT_DOUBLE_EQ(*r.temperature_c, 22.5);
  const MagnetometerReading second = m.read();
  EXPECT_DOUBLE_EQ(second.field_nt[2], 30.0);
  EXPECT_FALSE(second.temperature_c);
}

TEST(SerialLineMagnetometer, LinesSplitAcrossWritesAreJoined) {
  Pty pty;
  SerialLineMagnetometer m(profile_for(pty.slave()));
  m.connect();
  pty.send("X=1 Y=");
  pty.send("2 Z=3\n");
  EXPECT_DOUBLE_EQ(m.read().field_nt[1], 20.0);
}

TEST(SerialLineMagnetometer, NoMatchingLineTimesOutWithTheLastLine) {
  Pty pty;
  SerialLineMagnetometer m(profile_for(pty.slave()));
  m.connect();
  pty.send("ERR 7\n");
  try {
    m.read();
    FAIL() << "no timeout";
  } catch (const DeviceError& e) {
    EXPECT_EQ(e.device(), "magnetometer");
    EXPECT_NE(std::string(e.what()).find("last line: 'ERR 7'"), std::string::npos) << e.what();
  }
}

TEST(LinePattern, NamedGroupsAreCountedAroundOtherGroups) {
  const LinePattern p(R"((?:hdr)?(\d+):(?<z>[0-9]+),(?<y>[0-9]+),\((?<x>[0-9]+)\))");
  const auto f = p.match("7:3,2,(1)");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->xyz[0], 1.0);
  EXPECT_EQ(f->xyz[1], 2.0);
  EXPECT_EQ(f->xyz[2], 3.0);
  EXPECT_FALSE(p.match("7:3,2,(1) trailing"));
  EXPECT_THROW(LinePattern("(?<x>1)(?<y>2)"), std::invalid_argument);
  EXPECT_THROW(LinePattern("(?<x>1)(?<y>2)(?<z>3)(?<w>4)"), std::invalid_argument);
}

}  // namespace
}  // namespace rig::drivers

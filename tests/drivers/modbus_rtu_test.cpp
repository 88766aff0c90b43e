// Modbus RTU through the same drivers: two pseudo-terminal pairs bridged by a thread stand in
// for a serial cable; a small libmodbus RTU server holds one status image.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <modbus/modbus.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <string>
#include <thread>

#include "rig/drivers/modbus_devices.h"

namespace rig::drivers {
namespace {

struct Pty {
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0) slave = ptsname(master);
  }
  ~Pty() {
    if (master >= 0) close(master);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  int master = -1;
  std::string slave;
};

// Copies bytes between the two masters until stopped: a null-modem cable.
class Cable {
 public:
  Cable(int a, int b) : thread_([this, a, b] { run(a, b); }) {}
  ~Cable() {
    stop_ = true;
    thread_.join();
  }
  Cable(const Cable&) = delete;
  Cable& operator=(const Cable&) = delete;

 private:
  void run(int a, int b) {
    while (!stop_) {
      pollfd p[2] = {{a, POLLIN, 0}, {b, POLLIN, 0}};
      if (poll(p, 2, 10) <= 0) continue;
      char buf[512];
      for (int i = 0; i < 2; ++i) {
        if (!(p[i].revents & POLLIN)) continue;
        const ssize_t n = read(p[i].fd, buf, sizeof buf);
        if (n > 0) {
          [[maybe_unused]] const auto w = write(i == 0 ? b : a, buf, static_cast<std::size_t>(n));
        }
      }
    }
  }
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(ModbusRtu, TurntableStatusAndCommandOverASerialLine) {
  Pty client_side, server_side;
  ASSERT_FALSE(client_side.slave.empty());
  ASSERT_FALSE(server_side.slave.empty());
  Cable cable(client_side.master, server_side.master);

  modbus_t* server = modbus_new_rtu(server_side.slave.c_str(), 19200, 'N', 8, 1);
  ASSERT_NE(server, nullptr);
  modbus_set_slave(server, 7);
  ASSERT_EQ(modbus_connect(server), 0);
  modbus_set_indication_timeout(server, 2, 0);
  modbus_mapping_t* map = modbus_mapping_new(0, 0, 30, 20);
  map->tab_input_registers[0] = 1;       // enabled
  map->tab_input_registers[2] = 0b0110;  // phi: homed, in position
  // phi measured = 1.0f as cdab: [0x0000][0x3F80]
  map->tab_input_registers[10] = 0x0000;
  map->tab_input_registers[11] = 0x3F80;
  std::thread serve([&] {
    std::uint8_t query[MODBUS_RTU_MAX_ADU_LENGTH];
    // status, the enable write, and the status read that confirms it
    for (int served = 0; served < 3;) {
      const int n = modbus_receive(server, query);
      if (n < 0) break;  // indication timeout: the test is over
      if (n > 0) {
        modbus_reply(server, query, n, map);
        ++served;
      }
    }
  });

  RigProfile profile = load_default_profile();
  profile.connection.transport = RtuLine{client_side.slave, 19200, 'N', 8, 1};
  profile.connection.unit_id = 7;
  profile.connection.response_timeout = std::chrono::milliseconds(1000);
  ModbusTurntable turntable(profile);
  const TurntableStatus s = turntable.status();
  turntable.enable();
  serve.join();

  EXPECT_TRUE(s.enabled);
  EXPECT_FALSE(s.fault);
  EXPECT_TRUE(s.axes[0].homed);
  EXPECT_TRUE(s.axes[0].in_position);
  EXPECT_FLOAT_EQ(static_cast<float>(s.axes[0].position_deg), 1.0f);
  EXPECT_EQ(map->tab_registers[0], 1);  // the enable command arrived
  modbus_mapping_free(map);
  modbus_close(server);
  modbus_free(server);
}

}  // namespace
}  // namespace rig::drivers

#include "slot_ports.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cerrno>

#include "rig/drivers/errors.h"

namespace rig::drivers::sim {

std::vector<SlotPort> listen_slot_ports(const RigProfile& profile, const std::string& host,
                                        int max_clients, const std::function<Mapping()>& mapping) {
  std::vector<SlotPort> out;
  for (std::size_t i = 0; i < profile.magnetometers.size(); ++i) {
    const MagnetometerSlot& slot = profile.magnetometers[i];
    if (!slot.connection) continue;
    const auto* tcp = std::get_if<TcpEndpoint>(&slot.connection->transport);
    if (!tcp) {
      throw ProfileError(profile.source.string(), slot.line,
                         "magnetometer[" + slot.name +
                             "].connection: the simulator serves Modbus TCP only, not a serial "
                             "line");
    }
    // A context only to listen with: modbus_tcp_listen() returns the socket without keeping it.
    std::unique_ptr<modbus_t, decltype(&modbus_free)> ctx(modbus_new_tcp(host.c_str(), tcp->port),
                                                          &modbus_free);
    if (!ctx) throw DeviceError("sim", "listen", std::nullopt, modbus_strerror(errno));
    const int fd = modbus_tcp_listen(ctx.get(), max_clients);
    if (fd < 0) {
      throw DeviceError("sim", "listen", std::nullopt,
                        "magnetometer " + slot.name + ": " + host + ":" +
                            std::to_string(tcp->port) + ": " + modbus_strerror(errno));
    }
    SlotPort port;
    port.slot = i;
    port.listen.reset(fd);
    fcntl(fd, F_SETFD, FD_CLOEXEC);
    sockaddr_in addr{};
    socklen_t len = sizeof addr;
    getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
    port.port = ntohs(addr.sin_port);
    port.mapping = mapping();
    out.push_back(std::move(port));
  }
  return out;
}

SlotPort* find_slot_port(std::vector<SlotPort>& ports, std::size_t slot) {
  for (SlotPort& p : ports) {
    if (p.slot == slot) return &p;
  }
  return nullptr;
}

}  // namespace rig::drivers::sim

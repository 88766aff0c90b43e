// The simulator's magnetometers on a port of their own (issue 29: "on one server or on one port
// each"): every slot whose profile entry has a `[magnetometer.connection]` of its own is a
// device of its own, listening on the simulator's host at that connection's port (0: a free
// one), with a register map holding that slot's registers alone.
#pragma once

#include <modbus/modbus.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rig/drivers/profile.h"
#include "rig/drivers/unique_fd.h"

namespace rig::drivers::sim {

struct MappingFree {
  void operator()(modbus_mapping_t* m) const noexcept { modbus_mapping_free(m); }
};
using Mapping = std::unique_ptr<modbus_mapping_t, MappingFree>;

struct SlotPort {
  std::size_t slot = 0;
  detail::UniqueFd listen;
  int port = 0;
  Mapping mapping;
  bool silent = false;  // FaultSpec::kSilence aimed at it
};

// Throws DeviceError when a port cannot be bound, ProfileError for a slot whose own connection
// is a serial line (the simulator speaks Modbus TCP only).
std::vector<SlotPort> listen_slot_ports(const RigProfile& profile, const std::string& host,
                                        int max_clients, const std::function<Mapping()>& mapping);

// The port of `slot`'s own listener; none when it is served on the simulator's port.
SlotPort* find_slot_port(std::vector<SlotPort>& ports, std::size_t slot);

}  // namespace rig::drivers::sim

// Reading Modbus magnetometers over one link: one sensor (ModbusMagnetometer) or several on one
// connection and unit id (MagnetometerBus), by the same code.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "modbus_connection.h"
#include "rig/drivers/devices.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/profile.h"

namespace rig::drivers::detail {

// Its field, temperature and sample counter, those it has, in that order.
std::vector<const Register*> magnetometer_registers(const ModbusMagnetometerProfile& m);

// The requests read_on_link() makes for these sensors when every sample is new (the registers
// each reads): their registers, then, when those take more than one request, their counters
// again.
std::vector<int> link_request_sizes(std::span<const ModbusMagnetometerProfile* const> sensors);

struct SensorOnLink {
  const ModbusMagnetometerProfile* profile = nullptr;
  std::optional<std::uint64_t>* last_sample = nullptr;  // updated with each new sample
  const char* device = "magnetometer";
};

// One new reading of each sensor, every sensor's registers in one read_many() (so sensors with
// contiguous registers are read in one request, and atomically). A sensor with a sample counter
// is read again until its counter moves, within its own sample_timeout; one past it gets its
// error. Throws DeviceError when the link itself fails.
struct LinkReading {
  std::optional<MagnetometerReading> reading;
  std::optional<DeviceError> error;
};
std::vector<LinkReading> read_on_link(ModbusConnection& link,
                                      std::span<const SensorOnLink> sensors);

}  // namespace rig::drivers::detail

// The reference magnetometer's driver: whichever a magnetometer of that kind uses, on the rig's
// connection (its own unit id when the profile gives one) or its own serial line.
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/serial_line_magnetometer.h"

namespace rig::drivers {

std::unique_ptr<Magnetometer> make_reference_magnetometer(const RigProfile& profile) {
  if (!profile.reference) return nullptr;
  const auto& kind = profile.reference->sensor.kind;
  if (const auto* serial = std::get_if<SerialLineMagnetometerProfile>(&kind)) {
    return std::make_unique<SerialLineMagnetometer>(*serial);
  }
  return std::make_unique<ModbusMagnetometer>(
      profile.connection, std::get<ModbusMagnetometerProfile>(kind), "reference magnetometer");
}

}  // namespace rig::drivers

#include "magnetometer_read.h"
#include "modbus_connection.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/serial_line_magnetometer.h"

namespace rig::drivers {

namespace {

constexpr const char* kDevice = "magnetometer";

}  // namespace

ModbusMagnetometer::ModbusMagnetometer(const RigProfile& profile)
    : ModbusMagnetometer(profile.connection,
                         std::get<ModbusMagnetometerProfile>(profile.magnetometer.kind), kDevice) {}

ModbusMagnetometer::ModbusMagnetometer(const Connection& connection,
                                       const ModbusMagnetometerProfile& sensor, const char* device)
    : profile_(sensor),
      device_(device),
      link_(std::make_unique<detail::ModbusConnection>(device, connection, profile_.unit_id)) {}

ModbusMagnetometer::~ModbusMagnetometer() = default;

void ModbusMagnetometer::connect() { link_->connect(); }

MagnetometerReading ModbusMagnetometer::read() {
  const detail::SensorOnLink self{&profile_, &last_sample_, device_};
  auto result = detail::read_on_link(*link_, std::span(&self, 1)).front();
  if (result.error) throw *result.error;
  return *result.reading;
}

std::unique_ptr<Magnetometer> make_magnetometer(const RigProfile& profile) {
  if (const auto* serial = std::get_if<SerialLineMagnetometerProfile>(&profile.magnetometer.kind)) {
    return std::make_unique<SerialLineMagnetometer>(*serial);
  }
  return std::make_unique<ModbusMagnetometer>(profile);
}

}  // namespace rig::drivers

#include <cmath>
#include <thread>

#include "modbus_connection.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/serial_line_magnetometer.h"

namespace rig::drivers {

namespace {

constexpr const char* kDevice = "magnetometer";
constexpr auto kPollInterval = std::chrono::milliseconds(1);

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
  std::vector<const Register*> regs{&profile_.field[0], &profile_.field[1], &profile_.field[2]};
  if (profile_.temperature) regs.push_back(&*profile_.temperature);
  const bool counted = profile_.sample_counter.has_value();
  if (counted) regs.push_back(&*profile_.sample_counter);
  // With every register in one request the counter and the field belong to the same sample.
  // Otherwise the counter is read again afterwards and the reading retried if it moved.
  const bool atomic = detail::ModbusConnection::single_request(regs);
  const auto deadline = Clock::now() + profile_.sample_timeout;
  for (;;) {
    const auto words = link_->read_many(regs);
    MagnetometerReading r;
    r.time = Clock::now();
    for (std::size_t i = 0; i < 3; ++i) r.field_nt[i] = decode(words[i], profile_.field[i].format);
    if (profile_.temperature) r.temperature_c = decode(words[3], profile_.temperature->format);
    if (!counted) return r;
    const auto sample = static_cast<std::uint64_t>(
        std::llround(decode(words.back(), profile_.sample_counter->format)));
    bool consistent = true;
    if (!atomic) {
      const auto again =
          static_cast<std::uint64_t>(std::llround(link_->read_value(*profile_.sample_counter)));
      consistent = again == sample;
    }
    if (consistent && sample != last_sample_) {
      last_sample_ = sample;
      r.sample = sample;
      return r;
    }
    if (Clock::now() >= deadline) {
      throw DeviceError(
          device_, "read", profile_.sample_counter->address,
          "no new sample within " + std::to_string(profile_.sample_timeout.count()) + " ms");
    }
    std::this_thread::sleep_for(kPollInterval);
  }
}

std::unique_ptr<Magnetometer> make_magnetometer(const RigProfile& profile) {
  if (const auto* serial = std::get_if<SerialLineMagnetometerProfile>(&profile.magnetometer.kind)) {
    return std::make_unique<SerialLineMagnetometer>(*serial);
  }
  return std::make_unique<ModbusMagnetometer>(profile);
}

}  // namespace rig::drivers

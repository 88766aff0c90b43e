#include <cmath>

#include "modbus_connection.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"

namespace rig::drivers {

namespace {

constexpr const char* kDevice = "turntable";

bool bit(std::uint16_t word, int n) { return (word >> n) & 1u; }

std::uint16_t as_word(const std::vector<std::uint16_t>& words, const Register& reg) {
  return static_cast<std::uint16_t>(std::lround(decode(words, reg.format)));
}

}  // namespace

ModbusTurntable::ModbusTurntable(const RigProfile& profile)
    : profile_(profile.turntable),
      link_(std::make_unique<detail::ModbusConnection>(kDevice, profile.connection)) {}

ModbusTurntable::~ModbusTurntable() {
  if (motion_commanded_) stop();
}

void ModbusTurntable::connect() { link_->connect(); }

void ModbusTurntable::command(int code, const char* function) {
  const std::uint16_t word = static_cast<std::uint16_t>(code);
  try {
    link_->write_registers(profile_.command.address, std::span(&word, 1));
  } catch (const DeviceError& e) {
    // Name the command, not only the raw write.
    throw DeviceError(kDevice, function, profile_.command.address, e.what());
  }
}

void ModbusTurntable::enable() { command(profile_.commands.enable, "enable"); }
void ModbusTurntable::disable() { command(profile_.commands.disable, "disable"); }
void ModbusTurntable::reset_fault() { command(profile_.commands.reset, "reset_fault"); }

void ModbusTurntable::home() {
  const TurntableStatus s = status();
  throw_if_faulted(s, "home");
  if (!s.enabled) throw DeviceError(kDevice, "home", std::nullopt, "not enabled");
  motion_commanded_ = true;
  command(profile_.commands.home, "home");
}

void ModbusTurntable::throw_if_faulted(const TurntableStatus& s, const char* function) const {
  if (s.estop || s.fault) {
    throw DeviceFault(kDevice, function,
                      s.estop ? DeviceFault::Kind::kEmergencyStop : DeviceFault::Kind::kFault,
                      s.fault_code);
  }
}

void ModbusTurntable::move_to(const Attitude& target, const Rates& rates) {
  // Safety first, whatever the caller asks: nothing is written for a forbidden move.
  check_move(profile_.limits, target, rates);
  const TurntableStatus s = status();
  throw_if_faulted(s, "move_to");
  if (!s.enabled) throw DeviceError(kDevice, "move_to", std::nullopt, "not enabled");
  if (!s.all_homed()) throw DeviceError(kDevice, "move_to", std::nullopt, "not homed");
  for (std::size_t i = 0; i < 3; ++i) {
    link_->write_value(profile_.axes[i].target, target[i]);
    link_->write_value(profile_.axes[i].rate, rates[i].value_or(profile_.limits[i].max_rate_deg_s));
  }
  motion_commanded_ = true;
  command(profile_.commands.move, "move_to");
}

void ModbusTurntable::stop() noexcept {
  const auto code = static_cast<std::uint16_t>(profile_.commands.stop);
  // A second attempt on a fresh link when the first fails (a dropped or closed connection).
  if (link_->try_write_register(profile_.command.address, code) ||
      link_->try_write_register(profile_.command.address, code)) {
    motion_commanded_ = false;
  }
}

TurntableStatus ModbusTurntable::status() {
  std::vector<const Register*> regs{&profile_.status};
  if (profile_.fault_code) regs.push_back(&*profile_.fault_code);
  for (const auto& axis : profile_.axes) {
    regs.push_back(&axis.status);
    regs.push_back(&axis.position);
  }
  const auto words = link_->read_many(regs);
  TurntableStatus s;
  std::size_t k = 0;
  const std::uint16_t word = as_word(words[k++], profile_.status);
  s.enabled = bit(word, profile_.status_bits.enabled);
  s.fault = bit(word, profile_.status_bits.fault);
  s.estop = bit(word, profile_.status_bits.estop);
  if (profile_.fault_code) s.fault_code = as_word(words[k++], *profile_.fault_code);
  const AxisStatusBits& b = profile_.axis_status_bits;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::uint16_t axis_word = as_word(words[k++], profile_.axes[i].status);
    s.axes[i].moving = bit(axis_word, b.moving);
    s.axes[i].in_position = bit(axis_word, b.in_position);
    s.axes[i].homed = bit(axis_word, b.homed);
    s.axes[i].limit = bit(axis_word, b.limit);
    s.axes[i].position_deg = decode(words[k++], profile_.axes[i].position.format);
  }
  return s;
}

std::unique_ptr<Turntable> make_turntable(const RigProfile& profile) {
  return std::make_unique<ModbusTurntable>(profile);
}

}  // namespace rig::drivers

#include <algorithm>
#include <cmath>
#include <thread>

#include "modbus_connection.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"

namespace rig::drivers {

namespace {

constexpr const char* kDevice = "turntable";
constexpr auto kConfirmPoll = std::chrono::milliseconds(2);
// Between stop attempts: short, since the table may be moving, doubled up to a cap so that a
// controller rebooting is not flooded.
constexpr auto kStopBackoff = std::chrono::milliseconds(10);
constexpr auto kMaxStopBackoff = std::chrono::milliseconds(200);

bool bit(std::uint16_t word, int n) { return (word >> n) & 1u; }

// A discrete input or coil reads as one word, 0 or 1, whatever format the entry carries.
std::uint16_t as_word(const std::vector<std::uint16_t>& words, const Register& reg) {
  if (reg.table == Table::kCoil || reg.table == Table::kDiscrete) return words.at(0) != 0;
  return static_cast<std::uint16_t>(std::lround(decode(words, reg.format)));
}

DeviceFault fault_of(const TurntableStatus& s, const char* function) {
  return DeviceFault(kDevice, function,
                     s.estop ? DeviceFault::Kind::kEmergencyStop : DeviceFault::Kind::kFault,
                     s.fault_code);
}

}  // namespace

ModbusTurntable::ModbusTurntable(const RigProfile& profile)
    : profile_(profile.turntable),
      link_(std::make_unique<detail::ModbusConnection>(kDevice, profile.connection)) {}

ModbusTurntable::~ModbusTurntable() {
  if (motion_commanded_) stop();
}

void ModbusTurntable::connect() { link_->connect(); }

// Writes a command the way the profile says the device takes it (CommandWrite). A pulse the
// device clears itself is waited for: until it is cleared the command was not taken.
void ModbusTurntable::command(TableCommand c, const char* function) {
  const CommandWrite& w = profile_.command_of(c);
  const int address =
      w.kind == CommandWrite::Kind::kCode ? profile_.command->address : w.output.address;
  try {
    switch (w.kind) {
      case CommandWrite::Kind::kCode: {
        const auto word = static_cast<std::uint16_t>(w.code);
        link_->write_registers(address, std::span(&word, 1));
        return;
      }
      case CommandWrite::Kind::kLevel:
        link_->write_value(w.output, w.on ? 1.0 : 0.0);
        return;
      case CommandWrite::Kind::kPulse:
        link_->write_value(w.output, 1.0);
        if (w.pulse) {
          std::this_thread::sleep_for(*w.pulse);
          link_->write_value(w.output, 0.0);
          return;
        }
        break;
    }
  } catch (const DeviceError& e) {
    // Name the command, not only the raw write.
    throw DeviceError(kDevice, function, address, e.what());
  }
  const auto deadline = Clock::now() + profile_.timing.confirm_timeout;
  while (link_->read_value(w.output) != 0.0) {
    if (Clock::now() >= deadline) {
      throw DeviceError(kDevice, function, address,
                        "pulse " + describe_output(w.output) +
                            " not cleared by the device within " +
                            std::to_string(profile_.timing.confirm_timeout.count()) +
                            " ms: the command was not taken (turntable.commands." +
                            std::string(kCommandNames[static_cast<std::size_t>(c)]) + ")");
    }
    std::this_thread::sleep_for(kConfirmPoll);
  }
}

// stop()'s write: one attempt, never throws. A device-cleared pulse is not waited for: the
// status says whether the table stopped.
bool ModbusTurntable::try_command(TableCommand c) noexcept {
  const CommandWrite& w = profile_.command_of(c);
  if (w.kind == CommandWrite::Kind::kCode) {
    return link_->try_write(*profile_.command, static_cast<std::uint16_t>(w.code));
  }
  if (!link_->try_write(w.output, w.kind == CommandWrite::Kind::kLevel && !w.on ? 0 : 1)) {
    return false;
  }
  if (w.kind != CommandWrite::Kind::kPulse || !w.pulse) return true;
  std::this_thread::sleep_for(*w.pulse);
  return link_->try_write(w.output, 0);
}

// The device shows a command on its own status cycle: poll until `shown`, or, for a state that
// looks the same before and after the command (`settled`), until it holds after the latency.
TurntableStatus ModbusTurntable::confirm(const char* function, const Predicate& shown,
                                         const Predicate& settled, bool fault_expected) {
  const auto sent = Clock::now();
  const auto believed = sent + profile_.timing.latency;
  const auto deadline = sent + profile_.timing.confirm_timeout;
  for (;;) {
    const TurntableStatus s = status();
    if (!fault_expected && (s.fault || s.estop)) throw fault_of(s, function);
    const auto now = Clock::now();
    if ((shown && shown(s)) || (now >= believed && settled(s))) return s;
    if (now >= deadline) {
      throw DeviceError(kDevice, function, std::nullopt,
                        "not confirmed by the status within " +
                            std::to_string(profile_.timing.confirm_timeout.count()) +
                            " ms (the profile's turntable.confirm_timeout_ms)");
    }
    std::this_thread::sleep_for(kConfirmPoll);
  }
}

void ModbusTurntable::enable() {
  command(TableCommand::kEnable, "enable");
  const auto enabled = [](const TurntableStatus& s) { return s.enabled; };
  confirm("enable", enabled, enabled, false);
}

void ModbusTurntable::disable() {
  command(TableCommand::kDisable, "disable");
  const auto disabled = [](const TurntableStatus& s) { return !s.enabled; };
  confirm("disable", disabled, disabled, true);
}

void ModbusTurntable::reset_fault() {
  command(TableCommand::kReset, "reset_fault");
  const auto cleared = [](const TurntableStatus& s) { return !s.fault && !s.estop; };
  confirm("reset_fault", cleared, cleared, true);
}

void ModbusTurntable::home() {
  const TurntableStatus s = status();
  throw_if_faulted(s, "home");
  if (!s.enabled) throw DeviceError(kDevice, "home", std::nullopt, "not enabled");
  motion_commanded_ = true;
  command(TableCommand::kHome, "home");
  // Homing shows as motion or a cleared homed bit; a table already at home may finish before
  // the next status refresh, which only the latency tells from "not started yet".
  confirm(
      "home", [](const TurntableStatus& st) { return st.any_moving() || !st.all_homed(); },
      [](const TurntableStatus& st) { return st.all_homed(); }, false);
}

void ModbusTurntable::throw_if_faulted(const TurntableStatus& s, const char* function) const {
  if (s.estop || s.fault) throw fault_of(s, function);
}

void ModbusTurntable::move_to(const Attitude& target, const Rates& rates) {
  // Safety first, whatever the caller asks: nothing is written for a forbidden move.
  check_move(profile_.limits, target, rates);
  for (std::size_t i = 0; i < 3; ++i) {
    if (rates[i] && !profile_.axes[i].rate) {
      throw LimitError(std::string(kAxisNames[i]) +
                       ": the profile has no rate register; this table moves at its own speed");
    }
  }
  const TurntableStatus s = status();
  throw_if_faulted(s, "move_to");
  if (!s.enabled) throw DeviceError(kDevice, "move_to", std::nullopt, "not enabled");
  if (!s.all_homed()) throw DeviceError(kDevice, "move_to", std::nullopt, "not homed");
  for (std::size_t i = 0; i < 3; ++i) {
    link_->write_value(profile_.axes[i].target, target[i]);
    if (profile_.axes[i].rate) {
      link_->write_value(*profile_.axes[i].rate,
                         rates[i].value_or(profile_.limits[i].max_rate_deg_s));
    }
  }
  motion_commanded_ = true;
  command(TableCommand::kMove, "move_to");
}

// A stop that matters most when the link is at its worst (the reason a run is ending may be a
// dropped connection): every attempt is one write and single-attempt reads, so that the whole
// stays within turntable.stop_timeout_ms plus about one response timeout.
bool ModbusTurntable::stop() noexcept {
  const auto deadline = Clock::now() + profile_.stop_timeout;
  auto backoff = kStopBackoff;
  for (;;) {
    if (stop_once(deadline)) {
      motion_commanded_ = false;
      return true;
    }
    if (Clock::now() + backoff >= deadline) return false;
    // The next attempt on a fresh connection: a half-open one would swallow it too.
    link_->close();
    std::this_thread::sleep_for(backoff);
    backoff = std::min(backoff * 2, kMaxStopBackoff);
  }
}

bool ModbusTurntable::stop_once(Clock::time_point deadline) noexcept {
  if (!try_command(TableCommand::kStop)) return false;
  const auto sent = Clock::now();
  // A status read sooner than the latency may predate the stop: "at rest" then means nothing.
  const auto believed = sent + profile_.timing.latency;
  const Clock::time_point give_up = std::min(deadline, sent + profile_.timing.confirm_timeout);
  for (;;) {
    const auto s = try_status();
    if (!s) return false;
    const auto now = Clock::now();
    if (now >= believed && !s->any_moving()) return true;
    if (now >= give_up) return false;
    std::this_thread::sleep_for(kConfirmPoll);
  }
}

std::vector<const Register*> ModbusTurntable::status_registers() const {
  std::vector<const Register*> regs;
  for (const auto& w : profile_.status_words) regs.push_back(&w);
  if (profile_.fault_code) regs.push_back(&*profile_.fault_code);
  for (const auto& axis : profile_.axes) regs.push_back(&axis.position);
  return regs;
}

TurntableStatus ModbusTurntable::status() {
  return decode_status(link_->read_many(status_registers()));
}

std::optional<TurntableStatus> ModbusTurntable::try_status() noexcept {
  try {
    if (const auto words = link_->try_read_many(status_registers())) return decode_status(*words);
  } catch (...) {
    // A reply of the wrong size: no status, as for a failed read.
  }
  return std::nullopt;
}

// `words` holds the words of status_registers(), in order.
TurntableStatus ModbusTurntable::decode_status(
    const std::vector<std::vector<std::uint16_t>>& words) const {
  const auto& words_of = profile_.status_words;
  std::vector<std::uint16_t> status_words;
  std::size_t k = 0;
  for (const auto& w : words_of) status_words.push_back(as_word(words[k++], w));
  const auto flag = [&](const StatusBit& b) { return bit(status_words.at(b.word), b.bit); };
  TurntableStatus s;
  s.enabled = flag(profile_.table_status.enabled);
  s.fault = flag(profile_.table_status.fault);
  s.estop = flag(profile_.table_status.estop);
  if (profile_.fault_code) s.fault_code = as_word(words[k++], *profile_.fault_code);
  for (std::size_t i = 0; i < 3; ++i) {
    const AxisStatusSource& src = profile_.axis_status[i];
    s.axes[i].moving = flag(src.moving);
    s.axes[i].in_position = flag(src.in_position);
    s.axes[i].homed = flag(src.homed);
    s.axes[i].limit = src.limit && flag(*src.limit);
    s.axes[i].position_deg = decode(words[k++], profile_.axes[i].position.format);
  }
  return s;
}

std::unique_ptr<Turntable> make_turntable(const RigProfile& profile) {
  return std::make_unique<ModbusTurntable>(profile);
}

}  // namespace rig::drivers

// One Modbus client connection, TCP or RTU behind the same class (STYLE.md rule 7: the drivers
// never ask which transport they have). Owns its libmodbus context (RAII, one per thread).
//
// Lifecycle, changed only in set_state():
//   kClosed --connect()--> kConnected --I/O error--> kBroken --reconnect--> kConnected
//   any --close()--> kClosed
// Every transaction makes at most 1 + retries attempts. After a failed attempt the link is
// flushed, closed and reopened after a backoff that doubles each time; libmodbus' own link
// recovery (which can retry forever) stays off. An exception response is not retried (except
// "server busy"): it becomes a DeviceError naming the device, function and register.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rig/drivers/profile.h"

struct _modbus;

namespace rig::drivers::detail {

class ModbusConnection {
 public:
  enum class State { kClosed, kConnected, kBroken };

  ModbusConnection(std::string device, Connection config, std::optional<int> unit_id = {});
  ~ModbusConnection();
  ModbusConnection(const ModbusConnection&) = delete;
  ModbusConnection& operator=(const ModbusConnection&) = delete;

  void connect();  // with the same bounded retries; throws DeviceError
  void close() noexcept;
  State state() const noexcept { return state_; }
  const std::string& device() const noexcept { return device_; }
  // "host:port" or the serial device, and the unit id: what tells two links apart.
  std::string endpoint() const;
  int unit_id() const noexcept { return unit_id_; }

  // Raw transactions. `table` selects holding/input registers or coil/discrete bits.
  std::vector<std::uint16_t> read_registers(Table table, int address, int count);
  void write_registers(int address, std::span<const std::uint16_t> words);
  std::vector<std::uint8_t> read_bits(Table table, int address, int count);
  void write_bit(int address, bool on);

  // Typed access through a profile register (codec applied).
  double read_value(const Register& reg);
  void write_value(const Register& reg, double value);
  bool read_bit(const Register& reg);

  // Reads several registers with as few requests as possible: registers of one table closer
  // than a few addresses apart share a request (and so are read atomically). Returns the words
  // of each register, in order.
  std::vector<std::vector<std::uint16_t>> read_many(std::span<const Register* const> regs);
  // True when read_many() needs a single request for these registers.
  static bool single_request(std::span<const Register* const> regs);
  // The requests read_many() makes for these registers: the registers (or bits) each reads.
  static std::vector<int> request_sizes(std::span<const Register* const> regs);

  // Best effort, never throws: one attempt, reconnecting first when the link is broken. For
  // callers with a deadline of their own (Turntable::stop()), which do their own retrying.
  // A coil is written on (value != 0) or off, a register as the raw value.
  bool try_write(const Register& reg, std::uint16_t value) noexcept;
  // read_many() with one attempt per request; nullopt on any failure.
  std::optional<std::vector<std::vector<std::uint16_t>>> try_read_many(
      std::span<const Register* const> regs) noexcept;

 private:
  struct ContextDeleter {
    void operator()(_modbus* ctx) const noexcept;
  };
  template <typename Op>
  auto transact(const char* function, int address, Op op);
  void open();  // one attempt; throws DeviceError
  void set_state(State next) noexcept { state_ = next; }

  std::string device_;
  Connection config_;
  int unit_id_;
  std::unique_ptr<_modbus, ContextDeleter> ctx_;
  State state_ = State::kClosed;
};

}  // namespace rig::drivers::detail

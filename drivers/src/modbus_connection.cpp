#include "modbus_connection.h"

#include <modbus/modbus.h>

#include <algorithm>
#include <cerrno>
#include <thread>
#include <utility>

#include "rig/drivers/errors.h"

namespace rig::drivers::detail {

namespace {

constexpr int kMaxRegistersPerRequest = 125;  // Modbus limit for function 3/4
constexpr int kMaxGap = 8;                    // read across small gaps rather than split

bool is_exception_response(int error) { return error >= EMBXILFUN && error <= EMBXGTAR; }

std::string describe(int error) { return modbus_strerror(error); }

std::string endpoint_of(const Connection& c) {
  if (const auto* tcp = std::get_if<TcpEndpoint>(&c.transport)) {
    return tcp->host + ":" + std::to_string(tcp->port);
  }
  return std::get<RtuLine>(c.transport).device;
}

}  // namespace

void ModbusConnection::ContextDeleter::operator()(_modbus* ctx) const noexcept {
  modbus_close(ctx);
  modbus_free(ctx);
}

ModbusConnection::ModbusConnection(std::string device, Connection config,
                                   std::optional<int> unit_id)
    : device_(std::move(device)),
      config_(std::move(config)),
      unit_id_(unit_id.value_or(config_.unit_id)) {}

ModbusConnection::~ModbusConnection() = default;

std::string ModbusConnection::endpoint() const { return endpoint_of(config_); }

void ModbusConnection::open() {
  modbus_t* raw = nullptr;
  if (const auto* tcp = std::get_if<TcpEndpoint>(&config_.transport)) {
    raw = modbus_new_tcp(tcp->host.c_str(), tcp->port);
  } else {
    const auto& line = std::get<RtuLine>(config_.transport);
    raw =
        modbus_new_rtu(line.device.c_str(), line.baud, line.parity, line.data_bits, line.stop_bits);
  }
  if (!raw) throw ConnectionError(device_, endpoint_of(config_), describe(errno));
  std::unique_ptr<_modbus, ContextDeleter> ctx(raw);
  const auto timeout = config_.response_timeout;
  modbus_set_response_timeout(raw, static_cast<std::uint32_t>(timeout.count() / 1000),
                              static_cast<std::uint32_t>(timeout.count() % 1000) * 1000);
  modbus_set_error_recovery(raw, MODBUS_ERROR_RECOVERY_NONE);
  if (modbus_set_slave(raw, unit_id_) != 0) {
    throw DeviceError(device_, "connect", std::nullopt,
                      "unit id " + std::to_string(unit_id_) + ": " + describe(errno));
  }
  if (modbus_connect(raw) != 0) {
    const int error = errno;
    throw ConnectionError(device_, endpoint_of(config_), describe(error));
  }
  ctx_ = std::move(ctx);
  set_state(State::kConnected);
}

void ModbusConnection::connect() {
  auto backoff = config_.retry_backoff;
  for (int attempt = 0;; ++attempt) {
    try {
      open();
      return;
    } catch (const DeviceError&) {
      if (attempt >= config_.retries) throw;
    }
    std::this_thread::sleep_for(backoff);
    backoff *= 2;
  }
}

void ModbusConnection::close() noexcept {
  ctx_.reset();
  set_state(State::kClosed);
}

template <typename Op>
auto ModbusConnection::transact(const char* function, int address, Op op) {
  auto backoff = config_.retry_backoff;
  std::string last_error = "not connected";
  for (int attempt = 0; attempt <= config_.retries; ++attempt) {
    if (attempt > 0) {
      std::this_thread::sleep_for(backoff);
      backoff *= 2;
    }
    if (state_ != State::kConnected) {
      try {
        ctx_.reset();
        open();
      } catch (const DeviceError& e) {
        last_error = e.what();
        continue;
      }
    }
    errno = 0;
    auto result = op(ctx_.get());
    if (result.ok) return result;
    const int error = errno;
    last_error = describe(error);
    modbus_flush(ctx_.get());  // drop any late bytes of the failed exchange
    if (is_exception_response(error) && error != EMBXSBUSY) {
      throw DeviceError(device_, function, address, "exception response: " + last_error);
    }
    // Anything else (timeout, reset, garbled reply): reopen the link before the next try.
    ctx_.reset();
    set_state(State::kBroken);
  }
  throw DeviceError(device_, function, address,
                    last_error + " (after " + std::to_string(config_.retries + 1) + " attempts)");
}

std::vector<std::uint16_t> ModbusConnection::read_registers(Table table, int address, int count) {
  struct Result {
    bool ok;
    std::vector<std::uint16_t> words;
  };
  const bool input = table == Table::kInput;
  return transact(input ? "read input registers" : "read holding registers", address,
                  [&](modbus_t* ctx) {
                    Result r{false, std::vector<std::uint16_t>(static_cast<std::size_t>(count))};
                    const int n =
                        input ? modbus_read_input_registers(ctx, address, count, r.words.data())
                              : modbus_read_registers(ctx, address, count, r.words.data());
                    r.ok = n == count;
                    if (n >= 0 && n != count) errno = EMBMDATA;
                    return r;
                  })
      .words;
}

void ModbusConnection::write_registers(int address, std::span<const std::uint16_t> words) {
  struct Result {
    bool ok;
  };
  transact("write registers", address, [&](modbus_t* ctx) {
    const int count = static_cast<int>(words.size());
    const int n = count == 1 ? modbus_write_register(ctx, address, words[0])
                             : modbus_write_registers(ctx, address, count, words.data());
    return Result{n == count};
  });
}

std::vector<std::uint8_t> ModbusConnection::read_bits(Table table, int address, int count) {
  struct Result {
    bool ok;
    std::vector<std::uint8_t> bits;
  };
  const bool coils = table == Table::kCoil;
  return transact(coils ? "read coils" : "read discrete inputs", address,
                  [&](modbus_t* ctx) {
                    Result r{false, std::vector<std::uint8_t>(static_cast<std::size_t>(count))};
                    const int n = coils
                                      ? modbus_read_bits(ctx, address, count, r.bits.data())
                                      : modbus_read_input_bits(ctx, address, count, r.bits.data());
                    r.ok = n == count;
                    return r;
                  })
      .bits;
}

void ModbusConnection::write_bit(int address, bool on) {
  struct Result {
    bool ok;
  };
  transact("write coil", address,
           [&](modbus_t* ctx) { return Result{modbus_write_bit(ctx, address, on ? 1 : 0) == 1}; });
}

double ModbusConnection::read_value(const Register& reg) {
  if (reg.table == Table::kCoil || reg.table == Table::kDiscrete) return read_bit(reg) ? 1 : 0;
  return decode(read_registers(reg.table, reg.address, reg.count()), reg.format);
}

void ModbusConnection::write_value(const Register& reg, double value) {
  if (reg.table == Table::kCoil) {
    write_bit(reg.address, value != 0.0);
    return;
  }
  std::vector<std::uint16_t> words;
  try {
    words = encode(value, reg.format);
  } catch (const std::out_of_range& e) {
    throw LimitError(reg.name + ": " + e.what());
  }
  write_registers(reg.address, words);
}

bool ModbusConnection::read_bit(const Register& reg) {
  if (reg.table == Table::kHolding || reg.table == Table::kInput) return read_value(reg) != 0.0;
  return read_bits(reg.table, reg.address, 1).front() != 0;
}

namespace {

struct Span {
  Table table;
  int first;
  int last;  // one past
  std::vector<std::size_t> members;
};

std::vector<Span> plan(std::span<const Register* const> regs) {
  std::vector<std::size_t> order(regs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::pair(regs[a]->table, regs[a]->address) <
           std::pair(regs[b]->table, regs[b]->address);
  });
  std::vector<Span> spans;
  for (std::size_t i : order) {
    const Register& r = *regs[i];
    const int end = r.address + r.count();
    if (!spans.empty() && spans.back().table == r.table &&
        r.address <= spans.back().last + kMaxGap &&
        std::max(end, spans.back().last) - spans.back().first <= kMaxRegistersPerRequest) {
      spans.back().last = std::max(end, spans.back().last);
      spans.back().members.push_back(i);
    } else {
      spans.push_back({r.table, r.address, end, {i}});
    }
  }
  return spans;
}

}  // namespace

bool ModbusConnection::single_request(std::span<const Register* const> regs) {
  return plan(regs).size() <= 1;
}

std::vector<int> ModbusConnection::request_sizes(std::span<const Register* const> regs) {
  std::vector<int> out;
  for (const Span& span : plan(regs)) out.push_back(span.last - span.first);
  return out;
}

std::vector<std::vector<std::uint16_t>> ModbusConnection::read_many(
    std::span<const Register* const> regs) {
  std::vector<std::vector<std::uint16_t>> out(regs.size());
  for (const Span& span : plan(regs)) {
    const int count = span.last - span.first;
    if (span.table == Table::kCoil || span.table == Table::kDiscrete) {
      const auto bits = read_bits(span.table, span.first, count);
      for (std::size_t i : span.members) {
        out[i] = {bits[static_cast<std::size_t>(regs[i]->address - span.first)]};
      }
      continue;
    }
    const auto words = read_registers(span.table, span.first, count);
    for (std::size_t i : span.members) {
      const auto begin = words.begin() + (regs[i]->address - span.first);
      out[i].assign(begin, begin + regs[i]->count());
    }
  }
  return out;
}

bool ModbusConnection::try_write(const Register& reg, std::uint16_t value) noexcept {
  try {
    if (state_ != State::kConnected) {
      ctx_.reset();
      open();
    }
    const int n = reg.table == Table::kCoil
                      ? modbus_write_bit(ctx_.get(), reg.address, value != 0 ? 1 : 0)
                      : modbus_write_register(ctx_.get(), reg.address, value);
    if (n == 1) return true;
    modbus_flush(ctx_.get());
    ctx_.reset();
    set_state(State::kBroken);
  } catch (...) {
  }
  return false;
}

std::optional<std::vector<std::vector<std::uint16_t>>> ModbusConnection::try_read_many(
    std::span<const Register* const> regs) noexcept {
  // One attempt each: transact() makes 1 + retries of them.
  const int retries = std::exchange(config_.retries, 0);
  std::optional<std::vector<std::vector<std::uint16_t>>> words;
  try {
    words = read_many(regs);
  } catch (...) {
  }
  config_.retries = retries;
  return words;
}

}  // namespace rig::drivers::detail

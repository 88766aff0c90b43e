#include "rig/drivers/simulator.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <modbus/modbus.h>
#include <netinet/in.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "command_log.h"
#include "fault_plan.h"
#include "lab_reference.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/magnetometer_slots.h"
#include "rig/drivers/unique_fd.h"
#include "sim_rig.h"
#include "slot_ports.h"
#include "watchdog.h"

namespace rig::drivers {

namespace {

using detail::UniqueFd;
using SteadyClock = std::chrono::steady_clock;

// The server context never owns a client socket (we close those ourselves), so the deleter
// only frees it; modbus_close would close whichever socket was set last.
struct ServerContextDeleter {
  void operator()(modbus_t* ctx) const noexcept {
    modbus_set_socket(ctx, -1);
    modbus_free(ctx);
  }
};
struct MappingDeleter {
  void operator()(modbus_mapping_t* m) const noexcept { modbus_mapping_free(m); }
};

int table_size(const RigProfile& p, Table table) {
  int size = 0;
  for (const Register* r : p.all_registers()) {
    if (r->table == table) size = std::max(size, r->address + r->count());
  }
  if (table == Table::kCoil) {
    for (const auto& [name, coil] : p.fixture.outputs) size = std::max(size, coil + 1);
  }
  for (const auto& slot : p.magnetometers) {
    const auto* m = std::get_if<ModbusMagnetometerProfile>(&slot.magnetometer.kind);
    if (!m) continue;
    for (const auto& r : m->field)
      size = std::max(size, r.table == table ? r.address + r.count() : 0);
    for (const auto& r : {m->temperature, m->sample_counter}) {
      if (r && r->table == table) size = std::max(size, r->address + r->count());
    }
  }
  return size;
}

std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

}  // namespace

class Simulator::Impl {
 public:
  explicit Impl(SimOptions options)
      : options_(std::move(options)),
        rig_(options_.profile, options_.truth, options_.seed),
        reference_(options_.reference, options_.truth.lab_field_nt, options_.seed),
        commands_(options_.command_log),
        start_(SteadyClock::now()) {
    if (const auto& w = options_.profile.turntable.watchdog) watchdog_.emplace(w->period);
    rig_.set_drift(LabDrift(options_.drift, options_.seed));
    const auto& outputs = options_.profile.fixture.outputs;
    if (!outputs.empty()) {
      const auto it = outputs.find(options_.truth.carrier_output);
      if (it == outputs.end()) {
        throw ProfileError("truth", 0,
                           "carrier output '" + options_.truth.carrier_output +
                               "' is not a fixture output of the rig profile");
      }
      carrier_coil_ = it->second;
    }
    ctx_.reset(modbus_new_tcp(options_.host.c_str(), options_.port));
    if (!ctx_) throw DeviceError("sim", "listen", std::nullopt, modbus_strerror(errno));
    const int listen_fd = modbus_tcp_listen(ctx_.get(), options_.max_clients);
    if (listen_fd < 0) {
      throw DeviceError(
          "sim", "listen", std::nullopt,
          options_.host + ":" + std::to_string(options_.port) + ": " + modbus_strerror(errno));
    }
    listen_.reset(listen_fd);
    fcntl(listen_fd, F_SETFD, FD_CLOEXEC);
    sockaddr_in addr{};
    socklen_t len = sizeof addr;
    getsockname(listen_fd, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    int pipe_fds[2];
    if (pipe2(pipe_fds, O_CLOEXEC | O_NONBLOCK) != 0) {
      throw DeviceError("sim", "listen", std::nullopt, std::strerror(errno));
    }
    wake_read_.reset(pipe_fds[0]);
    wake_write_.reset(pipe_fds[1]);
    const RigProfile& p = options_.profile;
    const auto new_mapping = [&p] {
      std::unique_ptr<modbus_mapping_t, MappingDeleter> m(
          modbus_mapping_new(table_size(p, Table::kCoil), table_size(p, Table::kDiscrete),
                             table_size(p, Table::kHolding), table_size(p, Table::kInput)));
      if (!m) throw DeviceError("sim", "listen", std::nullopt, "out of memory");
      return m;
    };
    mapping_ = new_mapping();
    // A magnetometer on a unit id of its own is a device of its own on the bus (issue 29), and
    // one on a connection of its own a device on a port of its own.
    for (std::size_t i = 0; i < p.magnetometers.size(); ++i) {
      const int unit = slot_unit_id(p, i);
      if (slot_has_own_connection(p, i)) continue;
      if (unit >= 0 && unit != p.connection.unit_id && !unit_maps_.count(unit))
        unit_maps_.emplace(unit, new_mapping());
    }
    slot_ports_ = sim::listen_slot_ports(p, options_.host, options_.max_clients, [&] {
      auto m = new_mapping();
      return sim::Mapping(m.release());
    });
    for (const auto& fault : options_.faults) check_fault(fault);
    // The chamber holds the temperature it started at until told otherwise.
    if (p.chamber) put(p.chamber->setpoint, options_.truth.temperature_c);
    for (const auto& fault : options_.faults) faults_.add(fault, 0, 0.0);
  }

  ~Impl() { stop(); }

  void start() {
    if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
  }

  void stop() noexcept {
    request_stop();
    if (thread_.joinable()) thread_.join();
  }

  void request_stop() noexcept {
    const char byte = 1;
    [[maybe_unused]] const auto n = ::write(wake_write_.get(), &byte, 1);
  }

  void run() {
    // A client of the simulator's port, or of a slot's own (slot_ports.h).
    struct Client {
      UniqueFd fd;
      sim::SlotPort* port = nullptr;
    };
    std::vector<Client> clients;
    std::uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];
    for (;;) {
      fd_set set;
      FD_ZERO(&set);
      FD_SET(listen_.get(), &set);
      FD_SET(wake_read_.get(), &set);
      int max_fd = std::max(listen_.get(), wake_read_.get());
      for (const auto& port : slot_ports_) {
        FD_SET(port.listen.get(), &set);
        max_fd = std::max(max_fd, port.listen.get());
      }
      for (const auto& c : clients) {
        FD_SET(c.fd.get(), &set);
        max_fd = std::max(max_fd, c.fd.get());
      }
      timeval wait{};
      const bool timed = watchdog_wait(wait);
      if (select(max_fd + 1, &set, nullptr, nullptr, timed ? &wait : nullptr) < 0) {
        if (errno == EINTR) continue;
        return;
      }
      if (FD_ISSET(wake_read_.get(), &set)) return;
      // Before any request is served: one that arrives after the deadline is too late.
      check_watchdog();
      const auto accept = [&](int listen_fd, sim::SlotPort* port) {
        if (!FD_ISSET(listen_fd, &set)) return;
        UniqueFd client(::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC));
        if (client && static_cast<int>(clients.size()) < options_.max_clients) {
          clients.push_back({std::move(client), port});
        }
      };
      accept(listen_.get(), nullptr);
      for (auto& port : slot_ports_) accept(port.listen.get(), &port);
      for (auto it = clients.begin(); it != clients.end();) {
        if (FD_ISSET(it->fd.get(), &set) && !serve(it->fd.get(), query, it->port)) {
          it = clients.erase(it);
        } else {
          ++it;
        }
      }
    }
  }

  // A fault aimed at a magnetometer must name one of the profile's; silence, one on a unit id
  // of its own (silencing a shared unit id would silence the turntable too).
  void check_fault(const FaultSpec& fault) const {
    if (fault.slot.empty() && fault.kind != FaultSpec::Kind::kSilence) return;
    const RigProfile& p = options_.profile;
    const auto slot = fault.slot.empty() ? std::optional<std::size_t>(0) : find_slot(p, fault.slot);
    if (!slot) throw ProfileError("--fault", 0, "no magnetometer named '" + fault.slot + "'");
    if (fault.kind == FaultSpec::Kind::kSilence && !unit_maps_.count(slot_unit_id(p, *slot)) &&
        !slot_has_own_connection(p, *slot))
      throw ProfileError("--fault", 0,
                         "silence: magnetometer '" + p.magnetometers[*slot].name +
                             "' shares its unit id with the turntable; only one on a unit id "
                             "of its own can be silenced");
  }

  void inject(const FaultSpec& fault) {
    check_fault(fault);
    std::lock_guard lock(mutex_);
    faults_.add(fault, requests_, sim_time());
  }

  double sim_time() const {
    return options_.speed * std::chrono::duration<double>(SteadyClock::now() - start_).count();
  }

  double real_time() const {
    return std::chrono::duration<double>(SteadyClock::now() - start_).count();
  }

  mutable std::mutex mutex_;  // guards rig_, faults_, requests_, commands_ (tests read them)
  SimOptions options_;
  sim::SimRig rig_;
  sim::LabReference reference_;
  sim::FaultPlan faults_;
  sim::CommandLog commands_;
  std::uint64_t requests_ = 0;
  int port_ = 0;
  std::vector<sim::SlotPort> slot_ports_;  // magnetometers on a port of their own

 private:
  // How long select() may sleep before the armed watchdog's deadline; false when not armed.
  bool watchdog_wait(timeval& wait) {
    std::lock_guard lock(mutex_);
    if (!watchdog_ || !watchdog_->deadline()) return false;
    const auto left =
        std::max(SteadyClock::duration::zero(), *watchdog_->deadline() - SteadyClock::now());
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(left).count() + 1;
    wait.tv_sec = static_cast<time_t>(us / 1'000'000);
    wait.tv_usec = static_cast<suseconds_t>(us % 1'000'000);
    return true;
  }

  // The watchdog trips as a real controller's does: every axis stops at once, and the fault
  // stays until reset.
  void check_watchdog() {
    std::string event;
    {
      std::lock_guard lock(mutex_);
      if (!watchdog_ || !watchdog_->trips(SteadyClock::now())) return;
      rig_.raise_fault(sim::kFaultWatchdog, sim_time());
      char code[8];
      std::snprintf(code, sizeof code, "0x%02X", sim::kFaultWatchdog);
      event = "watchdog: no heartbeat within " + std::to_string(watchdog_->period().count()) +
              " ms; every axis stopped, fault " + code;
    }
    if (options_.on_event) options_.on_event(event);
  }

  // One request from one client (of `port`: a slot's own); false when that client's connection
  // is finished.
  bool serve(int fd, std::uint8_t* query, const sim::SlotPort* port) {
    modbus_set_socket(ctx_.get(), fd);
    const int length = modbus_receive(ctx_.get(), query);
    if (length < 0) return false;
    if (length == 0) return true;
    const int unit = query[modbus_get_header_length(ctx_.get()) - 1];
    sim::FaultPlan::Action act;
    {
      std::lock_guard lock(mutex_);
      const double now = sim_time();
      act = faults_.on_request(++requests_, now);
      if (act.raise_fault) rig_.raise_fault(sim::kFaultInjected, now);
      if (act.raise_estop) rig_.raise_estop(now);
      if (act.stuck_axis) rig_.arm_stuck(*act.stuck_axis);
      if (act.short_axis) rig_.arm_short(*act.short_axis);
      for (const auto& [slot, noise] : act.slot_noise) rig_.set_noise(slot_of(slot), noise);
      for (const auto& slot : act.silenced) silence(slot);
      if (act.ignore_pulses) ignore_pulses_ = true;
      refresh(now);
    }
    if (act.delay.count() > 0) std::this_thread::sleep_for(act.delay);
    if (act.close) return false;
    if (act.drop || (port ? port->silent : silent_units_.count(unit) > 0)) return true;
    if (act.exception) {
      modbus_reply_exception(ctx_.get(), query, MODBUS_EXCEPTION_SLAVE_OR_SERVER_FAILURE);
      return true;
    }
    // The lock spans the reply and its effect, so that whoever saw the reply (a test asking
    // for the truth) also sees the effect.
    std::lock_guard lock(mutex_);
    const auto own = unit_maps_.find(unit);
    modbus_mapping_t* mapping = own == unit_maps_.end() ? mapping_.get() : own->second.get();
    if (port) mapping = port->mapping.get();
    if (modbus_reply(ctx_.get(), query, length, mapping) < 0) return false;
    if (!port) apply_writes(query);
    return true;
  }

  std::uint16_t* words_of(Table table) {
    return table == Table::kInput ? mapping_->tab_input_registers : mapping_->tab_registers;
  }

  void put(const Register& reg, double value) { put(*mapping_, reg, value); }
  void put(modbus_mapping_t& mapping, const Register& reg, double value) {
    if (reg.table == Table::kCoil || reg.table == Table::kDiscrete) {
      auto* bits = reg.table == Table::kCoil ? mapping.tab_bits : mapping.tab_input_bits;
      bits[reg.address] = value != 0.0 ? 1 : 0;
      return;
    }
    try {
      const auto words = encode(value, reg.format);
      std::uint16_t* base =
          reg.table == Table::kInput ? mapping.tab_input_registers : mapping.tab_registers;
      std::copy(words.begin(), words.end(), base + reg.address);
    } catch (const std::out_of_range&) {
      // A value the register cannot hold: leave the previous one, as a saturating device would.
    }
  }

  double get(const Register& reg) {
    if (reg.table == Table::kCoil) return mapping_->tab_bits[reg.address];
    const std::uint16_t* w = words_of(reg.table) + reg.address;
    return decode(std::span(w, static_cast<std::size_t>(reg.count())), reg.format);
  }

  // Writes the current state into the input registers before each reply: the magnetometer's
  // always, the turntable's on its own cycle (SimOptions::status_refresh).
  void refresh(double now) {
    const auto real_now = SteadyClock::now();
    if (!refreshed_ || real_now - last_refresh_ >= options_.status_refresh) {
      // The controller's scan: pulses taken since the last one are cleared.
      if (!ignore_pulses_) {
        for (const Register* r : taken_) put(*r, 0.0);
        taken_.clear();
      }
      refresh_turntable(now);
      refreshed_ = true;
      // On a fixed cycle from the first refresh, as a controller's scan is.
      last_refresh_ = options_.status_refresh.count() > 0
                          ? last_refresh_ + options_.status_refresh * ((real_now - last_refresh_) /
                                                                       options_.status_refresh)
                          : real_now;
    }
    refresh_magnetometer(now);
    if (const auto& c = options_.profile.chamber) put(c->measured, rig_.chamber()->air(now));
  }

  // Every status word of the profile, composed from the flags it holds (TurntableProfile::
  // status_words, axis_status): the layout follows the profile.
  void refresh_turntable(double now) {
    const TurntableProfile& t = options_.profile.turntable;
    const sim::SimRig::State s = rig_.state(now);
    using Mode = sim::SimRig::Mode;
    std::vector<unsigned> words(t.status_words.size(), 0u);
    const auto set = [&](const StatusBit& b, bool on) {
      if (on) words.at(b.word) |= 1u << b.bit;
    };
    set(t.table_status.enabled, s.mode == Mode::kEnabled || s.mode == Mode::kFaulted);
    set(t.table_status.fault, s.mode == Mode::kFaulted);
    set(t.table_status.estop, s.mode == Mode::kEstopped);
    if (t.fault_code) put(*t.fault_code, s.fault_code);
    // A flag in a word shared by every axis holds when it holds for every axis (in position,
    // homed), or for any (moving, limit).
    std::vector<unsigned> all_of(t.status_words.size(), ~0u);
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& a = s.axes[i];
      const AxisStatusSource& src = t.axis_status[i];
      set(src.moving, a.moving);
      if (src.limit) set(*src.limit, a.limit);
      if (!a.in_position) all_of.at(src.in_position.word) &= ~(1u << src.in_position.bit);
      if (!a.homed) all_of.at(src.homed.word) &= ~(1u << src.homed.bit);
      double reported = a.measured_deg;
      if (options_.wrap_continuous && t.limits[i].continuous) {
        reported -= 360.0 * std::floor(reported / 360.0);
      }
      put(t.axes[i].position, reported);
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const AxisStatusSource& src = t.axis_status[i];
      for (const StatusBit& b : {src.in_position, src.homed}) {
        set(b, (all_of.at(b.word) >> b.bit) & 1u);
      }
    }
    for (std::size_t w = 0; w < words.size(); ++w) put(t.status_words[w], words[w]);
  }

  // Every magnetometer of the profile, each into the registers of its unit id (the first one
  // into the turntable's as well, where a one-sensor profile has always had it).
  void refresh_magnetometer(double now) {
    const RigProfile& p = options_.profile;
    for (std::size_t i = 0; i < p.magnetometers.size(); ++i) {
      const auto* m = std::get_if<ModbusMagnetometerProfile>(&p.magnetometers[i].magnetometer.kind);
      if (!m) continue;
      const auto& sample = rig_.sample(i, now);
      if (sim::SlotPort* port = sim::find_slot_port(slot_ports_, i)) {
        put_sample(*port->mapping, *m, sample);
        continue;
      }
      const auto own = unit_maps_.find(slot_unit_id(p, i));
      if (i == 0 || own == unit_maps_.end()) put_sample(*mapping_, *m, sample);
      if (own != unit_maps_.end()) put_sample(*own->second, *m, sample);
    }
    // The reference magnetometer beside the rig (issue 28), in the turntable's registers.
    if (!p.reference) return;
    if (const auto* m = std::get_if<ModbusMagnetometerProfile>(&p.reference->sensor.kind)) {
      const auto& sample = reference_.sample(now, rig_.drift());
      put_sample(*mapping_, *m, {sample.counter, sample.field_nt, options_.truth.temperature_c});
    }
  }

  void put_sample(modbus_mapping_t& mapping, const ModbusMagnetometerProfile& m,
                  const sim::SimRig::Sample& sample) {
    for (std::size_t k = 0; k < 3; ++k) {
      put(mapping, m.field[k], sample.field_nt(static_cast<Eigen::Index>(k)));
    }
    if (m.temperature) put(mapping, *m.temperature, sample.temperature_c);
    if (m.sample_counter) {
      const double modulus =
          m.sample_counter->format.type == ValueType::kUInt16 ? 65536.0 : 4294967296.0;
      put(mapping, *m.sample_counter,
          static_cast<double>(sample.counter % static_cast<std::uint64_t>(modulus)));
    }
  }

  // A fault's magnetometer by name (empty: the first). Checked when the fault is added.
  std::size_t slot_of(const std::string& name) const {
    if (name.empty()) return 0;
    return *find_slot(options_.profile, name);
  }

  void silence(const std::string& name) {
    const std::size_t slot = slot_of(name);
    if (sim::SlotPort* port = sim::find_slot_port(slot_ports_, slot)) {
      port->silent = true;
      return;
    }
    silent_units_.insert(slot_unit_id(options_.profile, slot));
  }

  // Acts on what a client wrote: a command (a code, a level, a pulse), the watchdog, or a
  // fixture output.
  void apply_writes(const std::uint8_t* query) {
    const int h = modbus_get_header_length(ctx_.get());
    const int function = query[h];
    const int address = get_u16(query + h + 1);
    int count = 1;
    if (function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS ||
        function == MODBUS_FC_WRITE_MULTIPLE_COILS) {
      count = get_u16(query + h + 3);
    }
    const bool registers = function == MODBUS_FC_WRITE_SINGLE_REGISTER ||
                           function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS;
    const bool coils =
        function == MODBUS_FC_WRITE_SINGLE_COIL || function == MODBUS_FC_WRITE_MULTIPLE_COILS;
    // Whether this write reached `reg` (a coil, or a holding register).
    const auto hits = [&](const Register& reg) {
      const bool table =
          reg.table == Table::kCoil ? coils : registers && reg.table == Table::kHolding;
      return table && reg.address >= address && reg.address < address + count;
    };
    const TurntableProfile& t = options_.profile.turntable;
    if (t.command && hits(*t.command)) {
      const int code = static_cast<int>(std::lround(get(*t.command)));
      std::optional<TableCommand> c;
      for (std::size_t i = 0; i < t.commands.size(); ++i) {
        const CommandWrite& w = t.commands[i];
        if (w.kind == CommandWrite::Kind::kCode && w.code == code) c = static_cast<TableCommand>(i);
      }
      take(c, code);
    }
    for (std::size_t i = 0; i < t.commands.size(); ++i) {
      const CommandWrite& w = t.commands[i];
      if (w.kind == CommandWrite::Kind::kCode || !hits(w.output)) continue;
      const bool on = get(w.output) != 0.0;
      if (w.kind == CommandWrite::Kind::kLevel && on == w.on)
        take(static_cast<TableCommand>(i), on);
      if (w.kind != CommandWrite::Kind::kPulse || !on || ignore_pulses_) continue;
      take(static_cast<TableCommand>(i), 1);
      // A pulse rig clears itself (pulse_ms) is left to rig; the others at the next scan.
      if (!w.pulse) taken_.push_back(&w.output);
    }
    if (registers && watchdog_ && hits(t.watchdog->counter)) {
      watchdog_->written(get(t.watchdog->counter), SteadyClock::now());
    }
    if (const auto& c = options_.profile.chamber; c && hits(c->setpoint)) {
      rig_.chamber()->set_setpoint(get(c->setpoint), sim_time());
    }
    if (coils && carrier_coil_ && *carrier_coil_ >= address && *carrier_coil_ < address + count) {
      rig_.set_carrier(mapping_->tab_bits[*carrier_coil_] != 0, sim_time());
    }
  }

  // A command taken: recorded, and given to the table with the targets and rates it has now.
  void take(std::optional<TableCommand> c, int code) {
    const TurntableProfile& t = options_.profile.turntable;
    Attitude target;
    std::array<double, 3> rates{};
    for (std::size_t i = 0; i < 3; ++i) {
      target[i] = get(t.axes[i].target);
      // No rate register: the table moves at its own (the profile's maximum) speed.
      rates[i] = t.axes[i].rate ? get(*t.axes[i].rate) : 0.0;
    }
    commands_.record(c, code, real_time());
    rig_.command(c, target, rates, sim_time());
  }

  SteadyClock::time_point start_;
  SteadyClock::time_point last_refresh_{};
  bool refreshed_ = false;
  std::vector<const Register*> taken_;  // pulse outputs to clear at the next scan
  bool ignore_pulses_ = false;          // FaultSpec::kIgnore
  std::optional<int> carrier_coil_;
  std::optional<sim::Watchdog> watchdog_;
  std::unique_ptr<modbus_t, ServerContextDeleter> ctx_;
  std::unique_ptr<modbus_mapping_t, MappingDeleter> mapping_;
  std::map<int, std::unique_ptr<modbus_mapping_t, MappingDeleter>> unit_maps_;
  std::set<int> silent_units_;  // FaultSpec::kSilence
  UniqueFd listen_;
  UniqueFd wake_read_;
  UniqueFd wake_write_;
  std::thread thread_;
};

Simulator::Simulator(SimOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
Simulator::~Simulator() = default;

int Simulator::port() const noexcept { return impl_->port_; }
std::optional<int> Simulator::slot_port(std::size_t slot) const {
  const sim::SlotPort* port = sim::find_slot_port(impl_->slot_ports_, slot);
  return port ? std::optional(port->port) : std::nullopt;
}
const std::string& Simulator::host() const noexcept { return impl_->options_.host; }
const RigProfile& Simulator::profile() const noexcept { return impl_->options_.profile; }
void Simulator::start() { impl_->start(); }
void Simulator::run() { impl_->run(); }
void Simulator::stop() noexcept { impl_->stop(); }
void Simulator::request_stop() noexcept { impl_->request_stop(); }
void Simulator::inject(const FaultSpec& fault) { impl_->inject(fault); }

Attitude Simulator::true_attitude() const {
  std::lock_guard lock(impl_->mutex_);
  return impl_->rig_.true_attitude(impl_->sim_time());
}

bool Simulator::carrier_present() const {
  std::lock_guard lock(impl_->mutex_);
  return impl_->rig_.carrier(impl_->sim_time());
}

Eigen::Vector3d Simulator::expected_field(const Attitude& attitude, bool carrier) const {
  std::lock_guard lock(impl_->mutex_);
  return impl_->rig_.expected_field(attitude, carrier);
}

Eigen::Vector3d Simulator::expected_field(std::size_t slot, const Attitude& attitude,
                                          bool carrier) const {
  std::lock_guard lock(impl_->mutex_);
  return impl_->rig_.expected_field(slot, attitude, carrier);
}

Eigen::Vector3d Simulator::drift_at(double sim_seconds) {
  std::lock_guard lock(impl_->mutex_);
  return impl_->rig_.drift().at(sim_seconds);
}

std::uint64_t Simulator::requests_served() const {
  std::lock_guard lock(impl_->mutex_);
  return impl_->requests_;
}

double Simulator::sim_time() const { return impl_->sim_time(); }

double Simulator::sensor_temperature() const {
  std::lock_guard lock(impl_->mutex_);
  return impl_->rig_.sensor_temperature(impl_->sim_time());
}

bool Simulator::any_axis_moving() const {
  std::lock_guard lock(impl_->mutex_);
  return impl_->rig_.any_moving(impl_->sim_time());
}

std::optional<SimCommand> Simulator::last_command() const {
  std::lock_guard lock(impl_->mutex_);
  return impl_->commands_.last();
}

}  // namespace rig::drivers

#include "rig/drivers/heartbeat.h"

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>

#include "modbus_connection.h"

namespace rig::drivers {

namespace {

using SteadyClock = std::chrono::steady_clock;

// 1..65535 and round again: never 0, which disarms the watchdog.
std::uint16_t next_count(std::uint16_t count) {
  return static_cast<std::uint16_t>(count % 65535u + 1u);
}

}  // namespace

class Heartbeat::Impl {
 public:
  explicit Impl(const RigProfile& profile)
      : watchdog_(profile.turntable.watchdog), connection_(profile.connection) {}

  ~Impl() {
    if (!thread_.joinable()) return;
    thread_.request_stop();  // wakes the beat loop, which disarms on its way out
    thread_.join();
  }

  bool enabled() const noexcept { return watchdog_.has_value(); }

  void start() {
    if (!watchdog_ || thread_.joinable()) return;
    auto link = std::make_unique<detail::ModbusConnection>("watchdog", connection_);
    link->connect();
    count_ = next_count(count_);
    link->write_value(watchdog_->counter, count_);
    // From here on the link is the thread's alone.
    link_ = std::move(link);
    thread_ = std::jthread([this](std::stop_token stop) { beat(stop); });
  }

 private:
  // A quarter of the period: a beat may be late by up to three intervals (a slow reply, a
  // retry) before the watchdog trips.
  void beat(std::stop_token stop) {
    const auto interval = watchdog_->period / 4;
    std::mutex mutex;
    std::condition_variable_any wake;
    std::unique_lock lock(mutex);
    auto next = SteadyClock::now() + interval;
    for (;;) {
      wake.wait_until(lock, stop, next, [] { return false; });
      if (stop.stop_requested()) break;
      count_ = next_count(count_);
      try {
        link_->write_value(watchdog_->counter, count_);
      } catch (...) {
        // The connection retries and reconnects inside the write; the next beat tries again.
      }
      // On a fixed cadence, but never a burst of catch-up writes after a long stall.
      next = std::max(next + interval, SteadyClock::now());
    }
    try {
      link_->write_value(watchdog_->counter, 0);  // disarm: this process stops on purpose
    } catch (...) {
      // The controller's watchdog will trip instead: safe, only less tidy.
    }
  }

  std::optional<WatchdogProfile> watchdog_;
  Connection connection_;
  std::unique_ptr<detail::ModbusConnection> link_;
  std::uint16_t count_ = 0;
  std::jthread thread_;  // last: stopped before the members it uses go
};

Heartbeat::Heartbeat(const RigProfile& profile) : impl_(std::make_unique<Impl>(profile)) {}
Heartbeat::~Heartbeat() = default;

void Heartbeat::start() { impl_->start(); }
bool Heartbeat::enabled() const noexcept { return impl_->enabled(); }

}  // namespace rig::drivers

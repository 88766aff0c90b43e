// The simulated controller's watchdog: armed by a non-zero write to its register, disarmed by 0,
// tripped when armed and no write came within the period. Real time, not simulated time: the
// heartbeat it watches runs on the client's wall clock whatever `--speed` says, and a scaled
// period would trip 25 times early at --speed 25.
#pragma once

#include <chrono>
#include <optional>

namespace rig::drivers::sim {

class Watchdog {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Watchdog(std::chrono::milliseconds period) : period_(period) {}

  void written(double value, Clock::time_point now) {
    if (value != 0.0) {
      deadline_ = now + period_;
    } else {
      deadline_.reset();
    }
  }
  // True once when armed and the deadline has passed; disarmed then (the next non-zero write
  // arms it again), so that one silence is one fault.
  bool trips(Clock::time_point now) {
    if (!deadline_ || now < *deadline_) return false;
    deadline_.reset();
    return true;
  }
  // When trips() will next be true, if armed: how long the server may sleep.
  std::optional<Clock::time_point> deadline() const { return deadline_; }
  std::chrono::milliseconds period() const { return period_; }

 private:
  std::chrono::milliseconds period_;
  std::optional<Clock::time_point> deadline_;
};

}  // namespace rig::drivers::sim

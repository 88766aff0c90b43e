// The reference magnetometer logged through a run (issue 28): read on a thread of its own from
// the run's start to its end (before, during and after every step, homing and prompts too),
// each sample with its UTC time; the engine stores what was read with each step, in the step's
// transaction, and the rest when the run ends. A read that fails is kept as a failure (a gap
// in the table), never filled; the reference comes back when it answers again.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "rig/db/reference_samples.h"
#include "rig/drivers/devices.h"

namespace rig::procedures {

// The event that marks a step taken while the reference had a gap.
inline constexpr const char* kReferenceGapEvent = "reference-gap";

struct ReferenceLogging {
  std::chrono::milliseconds period{500};  // the profile's period_ms, in real time
  double max_gap_s = 10.0;                // the profile's max_gap_s
};

// UTC now, microseconds since 1970 (the reference samples' and the steps' clock).
int64_t utc_now_us();

class ReferenceLogger {
 public:
  // `reference` is used on the logger's thread only, from start() until stop().
  ReferenceLogger(drivers::Magnetometer& reference, ReferenceLogging logging);
  ~ReferenceLogger();  // stop()
  ReferenceLogger(const ReferenceLogger&) = delete;
  ReferenceLogger& operator=(const ReferenceLogger&) = delete;

  void start();
  void stop() noexcept;

  // What was read since the last take, in time order.
  std::vector<db::ReferenceSample> take();
  // Whether the reference had a gap longer than max_gap_s (or failed) between these times:
  // a step taken then has no reference to correct it by.
  bool gap_between(int64_t from_us, int64_t to_us) const;
  // The last failure's message, for the event that marks a step ("" when none yet).
  std::string last_failure() const;

 private:
  void run();
  void record(const db::ReferenceSample& sample, const std::string& failure);

  drivers::Magnetometer& reference_;
  ReferenceLogging logging_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::vector<db::ReferenceSample> pending_;
  // Gaps so far (from the last sample before to the first after; an open one ends "now").
  struct Gap {
    int64_t from_us = 0, to_us = 0;
  };
  std::vector<Gap> gaps_;
  std::optional<int64_t> last_good_us_;
  std::optional<int64_t> open_gap_from_us_;  // failing now, since then
  std::string last_failure_;
  std::thread thread_;
};

// The engine's hooks (run_engine.cpp); each does nothing without a logger.
// In the step's transaction: the samples read so far, and an event "reference-gap" marking the
// step when the reference had a gap between `from_us` and now. Into every session of the run (a
// batch: each sensor's, that each fit finds the one reference of the lab beside its readings).
void store_reference_with_step(ReferenceLogger* logger, db::Store& store,
                               const std::vector<int64_t>& sessions, const std::string& step_name,
                               int64_t from_us);
// When the run ends, however it ends: the logger stopped, and what it read last stored.
void store_reference_at_end(ReferenceLogger* logger, db::Store& store,
                            const std::vector<int64_t>& sessions);

}  // namespace rig::procedures

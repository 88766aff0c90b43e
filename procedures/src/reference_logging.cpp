// The reference magnetometer logged through a run (reference_logging.h).
#include "rig/procedures/reference_logging.h"

#include <cmath>

#include "rig/drivers/errors.h"

namespace rig::procedures {

int64_t utc_now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

ReferenceLogger::ReferenceLogger(drivers::Magnetometer& reference, ReferenceLogging logging)
    : reference_(reference), logging_(logging) {}

ReferenceLogger::~ReferenceLogger() { stop(); }

void ReferenceLogger::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void ReferenceLogger::stop() noexcept {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ReferenceLogger::run() {
  bool connected = false;
  auto next = std::chrono::steady_clock::now();
  // Until stopped, then once more: the run's last step has a sample after it too.
  for (bool last = false;;) {
    db::ReferenceSample sample;
    std::string failure;
    try {
      if (!connected) reference_.connect();
      connected = true;
      const drivers::MagnetometerReading r = reference_.read();
      sample.field_nT = solver::Vec3(r.field_nt[0], r.field_nt[1], r.field_nt[2]);
    } catch (const drivers::Error& e) {
      // The reference is gone for now: a gap, and the run goes on without it.
      failure = e.what();
    }
    sample.time_us = utc_now_us();
    record(sample, failure);
    if (last) return;
    next += logging_.period;
    std::unique_lock lock(mutex_);
    last = wake_.wait_until(lock, next, [this] { return stopping_; });
  }
}

void ReferenceLogger::record(const db::ReferenceSample& sample, const std::string& failure) {
  const auto max_gap_us = static_cast<int64_t>(std::llround(logging_.max_gap_s * 1e6));
  std::lock_guard lock(mutex_);
  if (!sample.field_nT) {
    // One row per outage, where it began: the next sample ends it.
    if (!open_gap_from_us_) {
      open_gap_from_us_ = last_good_us_.value_or(sample.time_us);
      pending_.push_back(sample);
    }
    last_failure_ = failure;
    return;
  }
  if (open_gap_from_us_) {
    gaps_.push_back({*open_gap_from_us_, sample.time_us});
    open_gap_from_us_.reset();
  } else if (last_good_us_ && sample.time_us - *last_good_us_ > max_gap_us) {
    gaps_.push_back({*last_good_us_, sample.time_us});  // late, slow or stalled
  }
  last_good_us_ = sample.time_us;
  pending_.push_back(sample);
}

std::vector<db::ReferenceSample> ReferenceLogger::take() {
  std::lock_guard lock(mutex_);
  std::vector<db::ReferenceSample> out;
  out.swap(pending_);
  return out;
}

bool ReferenceLogger::gap_between(int64_t from_us, int64_t to_us) const {
  const auto max_gap_us = static_cast<int64_t>(std::llround(logging_.max_gap_s * 1e6));
  std::lock_guard lock(mutex_);
  const auto overlaps = [&](int64_t a, int64_t b) { return a < to_us && b > from_us; };
  for (const Gap& g : gaps_) {
    if (overlaps(g.from_us, g.to_us)) return true;
  }
  if (open_gap_from_us_ && *open_gap_from_us_ < to_us) return true;
  // Nothing read for longer than the limit up to the step's end (no sample yet, or stalled).
  return !last_good_us_ || to_us - *last_good_us_ > max_gap_us;
}

std::string ReferenceLogger::last_failure() const {
  std::lock_guard lock(mutex_);
  return last_failure_;
}

void store_reference_with_step(ReferenceLogger* logger, db::Store& store,
                               const std::vector<int64_t>& sessions, const std::string& step_name,
                               int64_t from_us) {
  if (!logger) return;
  const auto samples = logger->take();
  const bool gap = logger->gap_between(from_us, utc_now_us());
  const std::string why = logger->last_failure();
  for (const int64_t session_id : sessions) {
    db::add_reference_samples(store, session_id, samples);
    if (!gap) continue;
    store.add_event(session_id, kReferenceGapEvent,
                    step_name + ": the reference magnetometer had a gap during this step" +
                        (why.empty() ? std::string() : " (" + why + ")"));
  }
}

void store_reference_at_end(ReferenceLogger* logger, db::Store& store,
                            const std::vector<int64_t>& sessions) {
  if (!logger) return;
  logger->stop();
  const auto samples = logger->take();
  for (const int64_t session_id : sessions) db::add_reference_samples(store, session_id, samples);
}

}  // namespace rig::procedures

// The heartbeat that keeps a turntable controller's watchdog fed (the profile's optional
// [turntable.watchdog]). A controller with a watchdog stops every axis and faults when its
// counter register stops changing for longer than its period: if this process hangs or dies
// mid-move, the table stops on its own instead of running to its target unattended.
//
// Usage: Heartbeat heartbeat(profile);
//        heartbeat.start();   // before the first move; throws when the first write fails
//        ...                  // moves; the destructor disarms the watchdog (writes 0)
//
// The heartbeat writes from a thread of its own, over a connection of its own (one libmodbus
// context per thread), so it beats however long the caller blocks.
#pragma once

#include <memory>

#include "rig/drivers/profile.h"

namespace rig::drivers {

class Heartbeat {
 public:
  explicit Heartbeat(const RigProfile& profile);
  // Stops the thread and disarms the watchdog (writes 0). Never throws: a failed disarm is the
  // controller's to time out.
  ~Heartbeat();
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;

  // Connects, writes the first beat (throws ConnectionError or DeviceError when it fails), then
  // writes a counter 1, 2, ... 65535, 1, ... at least every period / 4 from its own thread. A
  // failed write there is retried at the next beat, silently: a heartbeat that keeps failing
  // lets the watchdog trip, which is the point. A no-op when the profile has no watchdog or the
  // heartbeat already runs.
  void start();
  // The profile has a watchdog.
  bool enabled() const noexcept;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rig::drivers

#include "batch_timing.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <vector>

#include "rig/drivers/magnetometer_bus.h"

namespace rig::procedures::internal {

namespace {

std::string milliseconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f ms", seconds * 1000.0);
  return text;
}

}  // namespace

void plan_batch_sampling(const Procedure& procedure, const drivers::RigProfile& profile, Plan& plan,
                         Problems& warnings) {
  if (profile.magnetometers.size() < 2) return;
  std::vector<std::size_t> slots(profile.magnetometers.size());
  std::iota(slots.begin(), slots.end(), std::size_t{0});
  const drivers::BusRequests bus = drivers::bus_requests(profile, slots);
  const SamplingRule& rule = procedure.sampling;
  BatchSampling b;
  b.sensors = slots.size();
  b.modbus_requests = bus.modbus;
  b.serial_line_sensors = bus.serial_line;
  b.read_s = bus.seconds;
  b.tick_s = 1.0 / rule.rate_hz;
  b.window_s = rule.samples_per_attitude * b.tick_s;
  // The engine paces ticks at the rate; a tick whose reads take longer delays the next one.
  b.sampling_s = rule.samples_per_attitude * std::max(b.tick_s, b.read_s);
  if (b.read_s > b.tick_s) {
    const int line = procedure.line_of("sampling.rate_hz");
    warnings.add(line ? line : procedure.line_of("sampling"),
                 "the batch's " + std::to_string(b.sensors) + " magnetometers take " +
                     std::to_string(b.modbus_requests) + " requests a sample, about " +
                     milliseconds(b.read_s) + ", longer than the " + milliseconds(b.tick_s) +
                     " between samples at rate_hz: a step's sampling takes about " +
                     milliseconds(b.sampling_s) + ", not its window of " +
                     milliseconds(b.window_s));
  }
  plan.batch_sampling = b;
}

}  // namespace rig::procedures::internal

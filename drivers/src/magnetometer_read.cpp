#include "magnetometer_read.h"

#include <cmath>
#include <string>
#include <thread>

namespace rig::drivers::detail {

namespace {

constexpr auto kPollInterval = std::chrono::milliseconds(1);

std::uint64_t counter_value(const std::vector<std::uint16_t>& words, const Register& counter) {
  return static_cast<std::uint64_t>(std::llround(decode(words, counter.format)));
}

}  // namespace

std::vector<const Register*> magnetometer_registers(const ModbusMagnetometerProfile& m) {
  std::vector<const Register*> regs{&m.field[0], &m.field[1], &m.field[2]};
  if (m.temperature) regs.push_back(&*m.temperature);
  if (m.sample_counter) regs.push_back(&*m.sample_counter);
  return regs;
}

std::vector<int> link_request_sizes(std::span<const ModbusMagnetometerProfile* const> sensors) {
  std::vector<const Register*> regs;
  std::vector<const Register*> counters;
  for (const ModbusMagnetometerProfile* m : sensors) {
    const auto own = magnetometer_registers(*m);
    regs.insert(regs.end(), own.begin(), own.end());
    if (m->sample_counter) counters.push_back(&*m->sample_counter);
  }
  std::vector<int> sizes = ModbusConnection::request_sizes(regs);
  if (sizes.size() > 1 && !counters.empty()) {
    const auto again = ModbusConnection::request_sizes(counters);
    sizes.insert(sizes.end(), again.begin(), again.end());
  }
  return sizes;
}

std::vector<LinkReading> read_on_link(ModbusConnection& link,
                                      std::span<const SensorOnLink> sensors) {
  std::vector<LinkReading> out(sensors.size());
  std::vector<std::size_t> waiting(sensors.size());
  for (std::size_t i = 0; i < waiting.size(); ++i) waiting[i] = i;
  const auto start = Clock::now();
  while (!waiting.empty()) {
    // Every waiting sensor's registers, and where each sensor's begin.
    std::vector<const Register*> regs;
    std::vector<std::size_t> first;
    std::vector<const Register*> counters;
    for (const std::size_t s : waiting) {
      first.push_back(regs.size());
      const auto own = magnetometer_registers(*sensors[s].profile);
      regs.insert(regs.end(), own.begin(), own.end());
      if (sensors[s].profile->sample_counter)
        counters.push_back(&*sensors[s].profile->sample_counter);
    }
    // With every register in one request each counter and its field belong to the same sample.
    // Otherwise the counters are read again afterwards and a reading retried if its moved.
    const bool atomic = ModbusConnection::single_request(regs);
    const auto words = link.read_many(regs);
    const auto time = Clock::now();
    std::vector<std::vector<std::uint16_t>> again;
    if (!atomic && !counters.empty()) again = link.read_many(counters);
    std::vector<std::size_t> still;
    std::size_t counted = 0;
    for (std::size_t w = 0; w < waiting.size(); ++w) {
      const SensorOnLink& sensor = sensors[waiting[w]];
      const ModbusMagnetometerProfile& m = *sensor.profile;
      const std::size_t at = first[w];
      MagnetometerReading r;
      r.time = time;
      for (std::size_t k = 0; k < 3; ++k) r.field_nt[k] = decode(words[at + k], m.field[k].format);
      if (m.temperature) r.temperature_c = decode(words[at + 3], m.temperature->format);
      if (!m.sample_counter) {
        out[waiting[w]].reading = r;
        continue;
      }
      const std::size_t counter_at = at + (m.temperature ? 4 : 3);
      const std::uint64_t sample = counter_value(words[counter_at], *m.sample_counter);
      const bool consistent = atomic || counter_value(again[counted], *m.sample_counter) == sample;
      ++counted;
      if (consistent && sample != *sensor.last_sample) {
        *sensor.last_sample = sample;
        r.sample = sample;
        out[waiting[w]].reading = r;
      } else if (time - start >= m.sample_timeout) {
        out[waiting[w]].error =
            DeviceError(sensor.device, "read", m.sample_counter->address,
                        "no new sample within " + std::to_string(m.sample_timeout.count()) + " ms");
      } else {
        still.push_back(waiting[w]);
      }
    }
    waiting = std::move(still);
    if (!waiting.empty()) std::this_thread::sleep_for(kPollInterval);
  }
  return out;
}

}  // namespace rig::drivers::detail

#include "sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

namespace rig::procedures {

void summarize(SampleBlock& block) {
  const auto n = static_cast<double>(block.samples.size());
  solver::Vec3 sum = solver::Vec3::Zero();
  double temperature_sum = 0;
  int temperatures = 0;
  for (const auto& s : block.samples) {
    sum += s.field_nT;
    if (s.temperature_C) {
      temperature_sum += *s.temperature_C;
      ++temperatures;
    }
  }
  block.mean_nT = sum / n;
  solver::Vec3 squares = solver::Vec3::Zero();
  for (const auto& s : block.samples) squares += (s.field_nT - block.mean_nT).cwiseAbs2();
  block.stddev_nT = n > 1 ? solver::Vec3((squares / (n - 1)).cwiseSqrt()) : solver::Vec3::Zero();
  if (temperatures) block.mean_temperature_C = temperature_sum / temperatures;
}

db::Sample to_sample(const drivers::MagnetometerReading& reading,
                     drivers::Clock::time_point step_start) {
  db::Sample sample;
  sample.t_s = std::chrono::duration<double>(reading.time - step_start).count();
  sample.field_nT = solver::Vec3(reading.field_nt[0], reading.field_nt[1], reading.field_nt[2]);
  sample.temperature_C = reading.temperature_c;
  return sample;
}

void paced_ticks(int count, double rate_hz, double time_scale, const WhileWaiting& while_waiting,
                 const std::function<void()>& tick) {
  using Clock = drivers::Clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / (rate_hz * time_scale)));
  const auto start = Clock::now();
  for (int i = 0; i < count; ++i) {
    const auto due = start + i * period;
    for (auto now = Clock::now(); now < due; now = Clock::now()) {
      if (while_waiting) while_waiting();
      std::this_thread::sleep_until(std::min<Clock::time_point>(due, now + kWaitSlice));
    }
    tick();
  }
}

void take_samples(SampleBlock& block, drivers::Magnetometer& magnetometer, int count,
                  double rate_hz, double time_scale, drivers::Clock::time_point step_start,
                  const RestCheck& at_rest, const WhileWaiting& while_waiting) {
  block = SampleBlock();
  block.samples.reserve(static_cast<size_t>(count));
  paced_ticks(count, rate_hz, time_scale, while_waiting, [&] {
    if (auto problem = at_rest(); problem && !block.not_at_rest) block.not_at_rest = problem;
    block.samples.push_back(to_sample(magnetometer.read(), step_start));
  });
  summarize(block);
}

std::optional<std::string> instability(const SampleBlock& block,
                                       std::optional<double> max_stddev_nT) {
  if (!max_stddev_nT) return std::nullopt;
  static constexpr const char* kAxes = "xyz";
  for (int axis = 0; axis < 3; ++axis) {
    if (block.stddev_nT(axis) > *max_stddev_nT) {
      char text[96];
      std::snprintf(text, sizeof text, "std %c %.2f nT > %.2f nT", kAxes[axis],
                    block.stddev_nT(axis), *max_stddev_nT);
      return std::string(text);
    }
  }
  return std::nullopt;
}

}  // namespace rig::procedures

// Taking the samples of one attitude and judging whether they are stable.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rig/db/store.h"
#include "rig/drivers/devices.h"

namespace rig::procedures {

struct SampleBlock {
  std::vector<db::Sample> samples;
  solver::Vec3 mean_nT = solver::Vec3::Zero();
  solver::Vec3 stddev_nT = solver::Vec3::Zero();  // per axis, sample standard deviation
  std::optional<double> mean_temperature_C;
  // The first problem `at_rest` found while the block was taken (e.g. "not at rest: phi still
  // moving"): such a block is not a reading at the commanded attitude.
  std::optional<std::string> not_at_rest;
};

// Returns a problem when the rig is not at rest where commanded; may throw to abandon the block.
using RestCheck = std::function<std::optional<std::string>()>;

// Called at least every kWaitSlice while take_samples waits for the next sample: a stop heard
// is answered within that (issue 26), not after a slow rate's period. May throw to abandon.
using WhileWaiting = std::function<void()>;
inline constexpr std::chrono::milliseconds kWaitSlice{10};

// The second Ctrl-C, thrown from a RestCheck or a WhileWaiting: leave the current step
// unfinished and stop now (run_engine.cpp).
struct Abandoned {};

// Reads `count` samples into `block` (emptied first), paced at `rate_hz` (scaled by
// `time_scale`); each sample's t_s counts from `step_start` (db::Sample). `at_rest` runs before
// every read; the block is taken whole either way, so that an unstable one is stored with its
// figures. When a read or a check throws, the samples read so far stay in `block`: they were
// taken, and the engine keeps them (set_aside_blocks.h).
void take_samples(SampleBlock& block, drivers::Magnetometer& magnetometer, int count,
                  double rate_hz, double time_scale, drivers::Clock::time_point step_start,
                  const RestCheck& at_rest, const WhileWaiting& while_waiting = {});

// What take_samples is made of, for a batch's (batch_sampling.cpp): `tick` called `count`
// times paced at `rate_hz` (scaled by `time_scale`), `while_waiting` between; a reading as a
// sample of a step begun at `step_start`; a block's mean, spread and temperature.
void paced_ticks(int count, double rate_hz, double time_scale, const WhileWaiting& while_waiting,
                 const std::function<void()>& tick);
db::Sample to_sample(const drivers::MagnetometerReading& reading,
                     drivers::Clock::time_point step_start);
void summarize(SampleBlock& block);

// Empty when every axis is within the limit; else what is wrong, e.g. "std z 3.2 nT > 2.0 nT".
std::optional<std::string> instability(const SampleBlock& block,
                                       std::optional<double> max_stddev_nT);

}  // namespace rig::procedures

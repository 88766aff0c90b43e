// A batch's steps (batch.h, issue 29): every sensor still answering sampled in the one at-rest
// window of the step, each block judged on its own, and the step stored in every sensor's
// session in one transaction.
#include <algorithm>
#include <utility>

#include "rig/drivers/errors.h"
#include "rig/procedures/run_engine.h"
#include "sampling.h"

namespace rig::procedures {

namespace {

std::string batch_sensor_name(const BatchSensor& s) {
  return s.slot + (s.serial.empty() ? "" : " (" + s.serial + ")");
}

}  // namespace

void RunEngine::drop_sensor(BatchSensor& sensor, const std::string& why) {
  sensor.failed = why;
  const std::string message = "sensor " + batch_sensor_name(sensor) + " stopped answering: " + why +
                              "; the run goes on without it";
  // Said at once, and kept with its own session, which no later step of this run will have.
  if (options_.on_notice) options_.on_notice(message);
  store_.add_event(sensor.session_id, "sensor failed", message);
  store_.set_session_status(sensor.session_id, db::SessionStatus::kFailed, message);
  const bool any_left = std::any_of(devices_.batch->begin(), devices_.batch->end(),
                                    [](const BatchSensor& s) { return !s.failed; });
  if (!any_left)
    throw drivers::DeviceError("magnetometer", "read", std::nullopt,
                               "every sensor of the batch stopped answering");
}

void RunEngine::connect_batch() {
  for (std::size_t i = 0; i < devices_.batch->size(); ++i) {
    try {
      devices_.batch_bus->connect(i);
    } catch (const drivers::DeviceError& e) {
      drop_sensor((*devices_.batch)[i], e.what());
    }
  }
}

void RunEngine::set_batch_status(db::SessionStatus status, const std::string& why) {
  for (const BatchSensor& sensor : *devices_.batch) {
    if (sensor.failed) continue;  // its own status says why it dropped out
    store_.set_session_status(sensor.session_id, status,
                              why.empty() ? std::nullopt : std::optional(why));
  }
}

void RunEngine::run_batch_step(const RunPhase& phase, const PlannedAttitude& attitude,
                               const drivers::Attitude& command, db::Step step,
                               drivers::Clock::time_point step_start) {
  BatchSensors& sensors = *devices_.batch;
  const auto& rule = options_.sampling;
  const std::size_t n = sensors.size();
  std::vector<SampleBlock> blocks(n);
  std::vector<std::vector<std::string>> notes(n);
  std::vector<bool> unstable(n, false);
  // The sensors whose block is still to take: every one answering, then the unstable ones.
  std::vector<std::size_t> pending;
  bool not_at_rest_before = false;  // the last window's: the table is sent back before a retry
  for (std::size_t i = 0; i < n; ++i) {
    if (!sensors[i].failed) pending.push_back(i);
  }
  std::vector<SetAside> retried;  // every sensor's blocks taken again, kept beside the step
  for (int attempt = 0; !pending.empty(); ++attempt) {
    // What a stop or a fault cut short is kept once the table is stopped (keep_cut_short).
    const auto cut_short = [&](const std::string& why) {
      for (SetAside& s : retried) cut_short_.push_back(std::move(s));
      for (const std::size_t i : pending) {
        if (blocks[i].samples.empty()) continue;
        cut_short_.push_back(set_aside(sensors[i].session_id, phase, attitude, attempt + 1,
                                       "cut short: " + why, std::move(blocks[i].samples)));
      }
    };
    for (const std::size_t i : pending) blocks[i] = SampleBlock();
    std::optional<std::string> not_at_rest;
    try {
      if (attempt > 0) settle_again(command, not_at_rest_before);
      enter(RunState::kSampling, attempt ? "retry " + std::to_string(attempt) : "");
      // One window for all: the table checked once per tick, then the sensors read together
      // (those sharing a link in one request where their registers are contiguous).
      paced_ticks(
          rule.samples_per_attitude, rule.rate_hz, options_.time_scale, [this] { check_abandon(); },
          [&] {
            if (auto problem = rest_problem(command); problem && !not_at_rest)
              not_at_rest = problem;
            std::vector<std::size_t> answering;
            for (const std::size_t i : pending) {
              if (!sensors[i].failed) answering.push_back(i);
            }
            const auto results = devices_.batch_bus->read(answering);
            for (std::size_t k = 0; k < answering.size(); ++k) {
              const std::size_t i = answering[k];
              if (results[k].error)
                drop_sensor(sensors[i], results[k].error->what());
              else
                blocks[i].samples.push_back(to_sample(*results[k].reading, step_start));
            }
          });
    } catch (const Abandoned&) {
      cut_short("stop now");
      throw;
    } catch (const std::exception& e) {
      cut_short(e.what());
      throw;
    }
    not_at_rest_before = not_at_rest.has_value();
    std::vector<std::size_t> again;
    for (const std::size_t i : pending) {
      if (sensors[i].failed) continue;
      SampleBlock& block = blocks[i];
      block.not_at_rest = not_at_rest;
      summarize(block);
      auto problem = block.not_at_rest;
      if (!problem) problem = instability(block, rule.max_stddev_nT);
      if (!problem) continue;
      notes[i].push_back(attitude.label + " attempt " + std::to_string(attempt + 1) + ": " +
                         *problem);
      if (attempt >= rule.retries) {
        // Kept (never lose what was taken), marked so that no fit uses it.
        notes[i].back() += " (stored unstable after " + std::to_string(rule.retries) +
                           (rule.retries == 1 ? " retry)" : " retries)");
        unstable[i] = true;
      } else {
        retried.push_back(set_aside(sensors[i].session_id, phase, attitude, attempt + 1, *problem,
                                    std::exchange(block.samples, {})));
        again.push_back(i);
      }
    }
    pending = std::move(again);
  }

  step.chamber_C = chamber_air(phase);  // one chamber for every slot
  enter(RunState::kStoring);
  step.finished = db::utc_now_iso8601();
  step.status = db::StepStatus::kCompleted;
  std::vector<std::string> warnings;
  db::Transaction transaction(store_.database());
  for (const SetAside& s : retried)
    db::add_set_aside_block(store_, s.session_id, s.block, s.samples);
  for (std::size_t i = 0; i < n; ++i) {
    if (sensors[i].failed) continue;
    db::Step own = step;
    own.mean_nT = blocks[i].mean_nT;
    own.stddev_nT = blocks[i].stddev_nT;
    own.unstable = unstable[i];
    store_.add_step(sensors[i].session_id, own, blocks[i].samples);
    for (const auto& note : notes[i]) store_.add_event(sensors[i].session_id, "unstable", note);
    store_.add_event(sensors[i].session_id, "step",
                     phase.phase.name + " " + attitude.label +
                         (unstable[i] ? " stored unstable (left out of fits)" : " stored"));
    if (unstable[i]) warnings.push_back(batch_sensor_name(sensors[i]) + ": " + notes[i].back());
    if (!progress_.field_nT) progress_.field_nT = blocks[i].mean_nT;
  }
  store_reference_with_step(reference_.get(), store_, run_sessions(sensors.front().session_id),
                            phase.phase.name + " " + attitude.label, step_start_us_);
  transaction.commit();
  for (const auto& warning : warnings) {
    progress_.warning = true;
    enter(RunState::kStoring, "stored UNSTABLE, left out of fits: " + warning);
    progress_.warning = false;
  }
}

}  // namespace rig::procedures

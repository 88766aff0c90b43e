#include "rig/procedures/run_engine.h"

#include <algorithm>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "rig/drivers/errors.h"
#include "sampling.h"

namespace rig::procedures {

namespace {

using drivers::Clock;

// Any stop while homing: nothing has been taken yet, so nothing waits for the end of a step.
struct HomingStopped {};

constexpr std::chrono::milliseconds kHomingProgress{250};  // how often homing tells where it is

constexpr const char* kStoppingAfterStep = "stopping after this step (Ctrl-C again to stop now)";
constexpr const char* kStoppingNow = "stopping now";
constexpr const char* kStoppingHoming = "stopping now (homing, no step under way)";

constexpr drivers::Attitude kHome{0.0, 0.0, 0.0};  // where homing leaves the table

solver::Attitude to_solver(const drivers::Attitude& a) {
  return {a.phi_deg, a.gamma_deg, a.theta_deg};
}

// The measured attitude in the written turn: the attitude as written plus what the table
// missed the command by (angle_error: a device may report a continuous axis in [0, 360) or
// unwrapped, a command may pass 360). One convention for every device.
solver::Attitude written_turn(const std::array<drivers::AxisLimits, 3>& limits,
                              const drivers::Attitude& written, const drivers::Attitude& command,
                              const drivers::Attitude& measured) {
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    out[i] = written[i] + drivers::angle_error(limits[i], measured[i], command[i]);
  }
  return {out[0], out[1], out[2]};
}

drivers::DeviceFault fault_of(const drivers::TurntableStatus& s, const char* function) {
  return drivers::DeviceFault(
      "turntable", function,
      s.estop ? drivers::DeviceFault::Kind::kEmergencyStop : drivers::DeviceFault::Kind::kFault,
      s.fault_code);
}

std::set<std::pair<std::string, std::string>> completed_steps(const db::Store& store,
                                                              int64_t session_id) {
  std::set<std::pair<std::string, std::string>> done;
  for (const auto& step : store.steps(session_id)) {
    if (step.status == db::StepStatus::kCompleted) done.emplace(step.phase, step.label);
  }
  return done;
}

}  // namespace

StopUnconfirmed::StopUnconfirmed(const std::string& why)
    : DeviceStop(why.empty() ? std::string(kWarning) : why + "; " + kWarning) {}

std::string_view to_string(RunState state) {
  switch (state) {
    case RunState::kIdle:
      return "idle";
    case RunState::kPreparing:
      return "preparing";
    case RunState::kHoming:
      return "homing";
    case RunState::kMoving:
      return "moving";
    case RunState::kSettling:
      return "settling";
    case RunState::kSampling:
      return "sampling";
    case RunState::kSoaking:
      return "soaking";
    case RunState::kStoring:
      return "storing";
    case RunState::kCompleted:
      return "completed";
    case RunState::kInterrupted:
      return "interrupted";
    case RunState::kFailed:
      return "failed";
  }
  return "unknown";
}

RunEngine::RunEngine(RunDevices devices, db::Store& store, RunOptions options, Operator& op,
                     const StopRequest& stop)
    : devices_(devices), store_(store), options_(std::move(options)), operator_(op), stop_(stop) {
  if (!(options_.time_scale > 0)) throw std::invalid_argument("run: time scale must be positive");
  progress_.limits = &devices_.turntable.limits();
}

void RunEngine::enter(RunState state, const std::string& message) {
  state_ = state;
  progress_.state = state;
  progress_.message = message;
  progress_.eta_seconds = eta_seconds();
  if (options_.on_progress) options_.on_progress(progress_);
}

void RunEngine::check_abandon(bool homing) {
  const int heard = stop_.abandon_requested() ? 2 : stop_.stop_requested() ? 1 : 0;
  if (heard > stops_heard_) {
    stops_heard_ = heard;
    if (options_.on_notice)
      options_.on_notice(homing ? kStoppingHoming : heard == 2 ? kStoppingNow : kStoppingAfterStep);
  }
  if (homing && heard > 0) throw HomingStopped{};
  if (heard == 2) throw Abandoned{};
}

void RunEngine::plan_pending(const std::vector<PlannedAttitude>& pending,
                             const drivers::Attitude& from) {
  pending_ = estimate_steps(pending, from, options_.sampling, devices_.turntable.limits());
  add_switch_waits(pending_);
  next_ = 0;
  remaining_estimate_ = 0;
  for (const PlanStep& step : pending_)
    remaining_estimate_ += step.estimate.total_s() / options_.time_scale;
}

RunOutcome RunEngine::run(int64_t session_id, const std::vector<RunPhase>& phases) {
  RunOutcome outcome;
  // A batch's step is stored in every answering sensor's session at once: one that has it
  // (whichever sensors dropped out) says the table has been there.
  auto done = completed_steps(store_, session_id);
  if (devices_.batch) {
    for (const BatchSensor& sensor : *devices_.batch)
      done.merge(completed_steps(store_, sensor.session_id));
  }
  int index = 0;
  for (const auto& phase : phases) outcome.steps_total += static_cast<int>(phase.attitudes.size());
  progress_.steps = outcome.steps_total;
  std::vector<PlannedAttitude> pending;
  switching_.clear();
  for (const auto& phase : phases) {
    bool first = true;
    for (const auto& a : phase.attitudes) {
      if (done.count({phase.phase.name, a.label})) {
        ++outcome.steps_already_done;
        continue;
      }
      pending.push_back(a);
      // The phase's outputs are set before this step: its switch counts in the ETA as planned.
      switching_.push_back(first && !phase.phase.fixture_outputs.empty());
      first = false;
    }
  }
  // From home, as the plan: before the first move the ETA is `rig validate`'s estimate.
  plan_pending(pending, kHome);

  // The stop first, then the bookkeeping. A stop the table did not confirm is said in the
  // session and thrown (exit 3): nobody may believe a table at rest that may not be.
  auto finish = [&](db::SessionStatus status, const std::string& reason, RunState state) {
    const bool stopped = devices_.turntable.stop();
    std::string why = reason;
    if (!stopped) {
      why = StopUnconfirmed(reason).what();
      status = db::SessionStatus::kInterrupted;
      state = RunState::kInterrupted;
    }
    keep_cut_short();
    store_reference_at_end(reference_.get(), store_, run_sessions(session_id));
    outcome.status = status;
    outcome.reason = why;
    if (devices_.batch)
      set_batch_status(status, why);
    else
      store_.set_session_status(session_id, status,
                                why.empty() ? std::nullopt : std::optional(why));
    store_.add_event(session_id, to_string(state), why.empty() ? "run ended" : why);
    enter(state, why);
    if (!stopped) throw StopUnconfirmed(reason);
  };

  try {
    if (devices_.batch)
      set_batch_status(db::SessionStatus::kRunning, "");
    else
      store_.set_session_status(session_id, db::SessionStatus::kRunning);
    prepare(session_id);
    // Not homed: the steps go from wherever the table stands.
    if (!options_.home_first) plan_pending(pending, devices_.turntable.status().measured());
    bool homed = !options_.home_first;
    for (const auto& phase : phases) {
      const bool to_run =
          std::any_of(phase.attitudes.begin(), phase.attitudes.end(), [&](const auto& a) {
            return !done.count({phase.phase.name, a.label});
          });
      if (!to_run) {
        index += static_cast<int>(phase.attitudes.size());
        continue;
      }
      if (!start_phase(session_id, phase)) {
        finish(db::SessionStatus::kInterrupted, "operator declined phase " + phase.phase.name,
               RunState::kInterrupted);
        return outcome;
      }
      // Homing moves the table: only after the first phase's prompt has been answered.
      if (!homed) home(session_id);
      homed = true;
      for (size_t i = 0; i < phase.attitudes.size(); ++i) {
        const PlannedAttitude& attitude = phase.attitudes[i];
        const int step_index = index++;
        if (done.count({phase.phase.name, attitude.label})) continue;
        if (stop_.stop_requested()) {
          finish(db::SessionStatus::kInterrupted, stop_.reason(), RunState::kInterrupted);
          return outcome;
        }
        progress_.step = outcome.steps_already_done + outcome.steps_completed + 1;
        run_step(session_id, phase, attitude, step_index);
        ++outcome.steps_completed;
      }
    }
    finish(db::SessionStatus::kCompleted, "", RunState::kCompleted);
    return outcome;
  } catch (const StopUnconfirmed&) {
    throw;  // finish() has done the bookkeeping
  } catch (const SoakStopped& s) {
    std::ostringstream why;
    why << stop_.reason() << ", while soaking at " << s.point_c << " C";
    finish(db::SessionStatus::kInterrupted, why.str(), RunState::kInterrupted);
    return outcome;
  } catch (const HomingStopped&) {
    finish(db::SessionStatus::kInterrupted, stop_.reason() + ", while homing",
           RunState::kInterrupted);
    return outcome;
  } catch (const Abandoned&) {
    finish(db::SessionStatus::kInterrupted, stop_.reason() + ", the current step abandoned",
           RunState::kInterrupted);
    return outcome;
  } catch (const drivers::DeviceFault& e) {
    finish(db::SessionStatus::kInterrupted, e.what(), RunState::kInterrupted);
    throw DeviceStop(e.what());
  } catch (const drivers::DeviceError& e) {
    if (stop_.stop_requested()) {
      // The operator's stop came first (a signal, say, while a poll was waiting out a flaky
      // link): the run ends as that stop, with the error said beside it, and the table is
      // stopped and confirmed all the same.
      finish(db::SessionStatus::kInterrupted, stop_.reason() + "; then " + e.what(),
             RunState::kInterrupted);
      return outcome;
    }
    // Not a fault of the table (exit 1): the session is resumable all the same.
    finish(db::SessionStatus::kInterrupted, e.what(), RunState::kInterrupted);
    throw;
  } catch (const std::exception& e) {
    // Stop first: the database may be what failed, and the turntable matters more.
    const bool stopped = devices_.turntable.stop();
    const std::string why = stopped ? std::string(e.what()) : StopUnconfirmed(e.what()).what();
    try {
      if (devices_.batch)
        set_batch_status(db::SessionStatus::kFailed, why);
      else
        store_.set_session_status(session_id, db::SessionStatus::kFailed, why);
    } catch (const std::exception&) {
      // The original error is the one to report; the status could not be stored with it.
    }
    enter(RunState::kFailed, why);
    if (!stopped) throw StopUnconfirmed(e.what());
    throw;
  }
}

void RunEngine::prepare(int64_t session_id) {
  enter(RunState::kPreparing, "connecting");
  devices_.turntable.connect();
  if (devices_.batch)
    connect_batch();
  else
    devices_.magnetometer.connect();
  if (devices_.fixture) devices_.fixture->connect();
  if (devices_.reference) {
    reference_ = std::make_unique<ReferenceLogger>(*devices_.reference, options_.reference_logging);
    reference_->start();
  }
  devices_.turntable.enable();
  store_.add_event(session_id, "prepared", "devices connected, turntable enabled");
}

void RunEngine::home(int64_t session_id) {
  progress_.measured.reset();
  enter(RunState::kHoming);
  drivers::Turntable& table = devices_.turntable;
  table.home();
  // Our wait, not drivers::wait_homed, so that the observer sees the axes on their way home
  // (kHomingProgress) and a stop acts within a poll period, not when homing is over.
  const auto timeout =
      std::chrono::duration_cast<Clock::duration>(options_.home_timeout / options_.time_scale);
  const auto deadline = Clock::now() + timeout;
  auto told = Clock::now();
  for (;;) {
    check_abandon(true);
    const drivers::TurntableStatus status = table.status();
    if (status.fault || status.estop) throw fault_of(status, "home");
    if (status.all_homed() && !status.any_moving()) break;
    const auto now = Clock::now();
    if (now > deadline)
      throw drivers::DeviceError(
          "turntable", "home", std::nullopt,
          "timed out after " +
              std::to_string(
                  std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()) +
              " ms: " + (status.any_moving() ? "still moving" : "not homed"));
    if (now - told >= kHomingProgress) {
      told = now;
      progress_.measured = status.measured();
      enter(RunState::kHoming);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  progress_.measured.reset();
  store_.add_event(session_id, "homed", "turntable homed");
}

bool RunEngine::start_phase(int64_t session_id, const RunPhase& run_phase) {
  const Phase& phase = run_phase.phase;
  progress_.phase = phase.name;
  set_fixture(session_id, phase);
  if (phase.prompt) {
    devices_.turntable.stop();  // nothing moves while a person may be at the table
    if (!operator_.confirm(phase)) return false;
    store_.add_event(session_id, "confirmed", phase.name + ": " + *phase.prompt);
  }
  // The point's soak, once per point however many phases run there.
  if (run_phase.temperature_c && soaked_at_ != run_phase.temperature_c) {
    soak(session_id, *run_phase.temperature_c);
    soaked_at_ = run_phase.temperature_c;
  }
  store_.add_event(session_id, "phase", "phase " + phase.name + " started");
  return true;
}

void RunEngine::settle(const drivers::Attitude& command) {
  const auto& rule = options_.sampling;
  const auto scaled = [&](auto d) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(d) /
                                                       options_.time_scale);
  };
  const auto deadline = Clock::now() + scaled(rule.settle_timeout);
  const auto dwell = scaled(rule.settle_time);
  drivers::Turntable& table = devices_.turntable;
  // Settled means the move is done (in position, on target: MoveCheck) for the whole dwell
  // (DESIGN.md promise). The wait is ours, not drivers::wait_in_position, so that a second
  // Ctrl-C cuts it short.
  drivers::MoveCheck move(table.limits(), table.timing(), command);
  bool holding = false;
  Clock::time_point held_since{};
  for (;;) {
    check_abandon();
    const drivers::TurntableStatus status = table.status();
    if (status.fault || status.estop) throw fault_of(status, "settle");
    const auto now = Clock::now();
    if (move.done(status, now)) {
      if (!holding) {
        holding = true;
        held_since = now;
        enter(RunState::kSettling);
      }
      if (now - held_since >= dwell) return;
    } else {
      holding = false;
    }
    if (now > deadline) {
      throw drivers::DeviceError("turntable", "settle", std::nullopt,
                                 "not held in position for the settle time within " +
                                     std::to_string(rule.settle_timeout.count()) +
                                     " ms: " + move.pending(status));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::optional<std::string> RunEngine::rest_problem(const drivers::Attitude& command) {
  check_abandon();
  drivers::Turntable& table = devices_.turntable;
  const drivers::TurntableStatus status = table.status();
  if (status.fault || status.estop) throw fault_of(status, "sample");
  drivers::MoveCheck check(table.limits(), table.timing(), command);
  if (status.any_moving()) return "not at rest: " + check.pending(status);
  if (const std::string off = check.miss(status); !off.empty()) return "off attitude: " + off;
  return std::nullopt;
}

void RunEngine::settle_again(const drivers::Attitude& command, bool moved) {
  // A table found away from the command (bumped, or a move it had not finished) is sent back;
  // either way it must hold in position again before the retry.
  if (moved) {
    enter(RunState::kMoving, "back to the commanded attitude");
    devices_.turntable.move_to(command);
  }
  settle(command);
}

struct RunEngine::Sampled {
  SampleBlock block;
  int attempt = 1;  // of the block in `block`
  std::vector<std::string> notes;
  std::vector<SetAside> retried;  // the blocks taken again, kept beside the step
  bool unstable = false;
};

RunEngine::SetAside RunEngine::set_aside(int64_t session_id, const RunPhase& phase,
                                         const PlannedAttitude& attitude, int attempt,
                                         std::string reason, std::vector<db::Sample> samples) {
  return {session_id,
          {phase.phase.name, attitude.label, attempt, std::move(reason), db::utc_now_iso8601()},
          std::move(samples)};
}

void RunEngine::keep_cut_short() {
  if (cut_short_.empty()) return;
  std::size_t samples = 0;
  for (const SetAside& s : cut_short_) samples += s.samples.size();
  try {
    db::Transaction transaction(store_.database());
    for (const SetAside& s : cut_short_)
      db::add_set_aside_block(store_, s.session_id, s.block, s.samples);
    transaction.commit();
  } catch (const std::exception& e) {
    if (options_.on_notice)
      options_.on_notice("could not keep the " + std::to_string(samples) +
                         " samples of the step cut short: " + e.what());
  }
  cut_short_.clear();
}

void RunEngine::sample_at_rest(Sampled& out, int64_t session_id, const RunPhase& phase,
                               const PlannedAttitude& attitude, const drivers::Attitude& command,
                               Clock::time_point step_start) {
  const auto& rule = options_.sampling;
  const auto at_rest = [&] { return rest_problem(command); };
  for (int attempt = 0;; ++attempt) {
    out.attempt = attempt + 1;
    if (attempt > 0) settle_again(command, out.block.not_at_rest.has_value());
    enter(RunState::kSampling, attempt ? "retry " + std::to_string(attempt) : "");
    take_samples(out.block, devices_.magnetometer, rule.samples_per_attitude, rule.rate_hz,
                 options_.time_scale, step_start, at_rest, [this] { check_abandon(); });
    auto problem = out.block.not_at_rest;
    if (!problem) problem = instability(out.block, rule.max_stddev_nT);
    if (!problem) return;
    out.notes.push_back(attitude.label + " attempt " + std::to_string(attempt + 1) + ": " +
                        *problem);
    if (attempt >= rule.retries) {
      // Keep the reading (never lose what was taken), marked so that no fit uses it.
      out.notes.back() += " (stored unstable after " + std::to_string(rule.retries) +
                          (rule.retries == 1 ? " retry)" : " retries)");
      out.unstable = true;
      return;
    }
    // Taken again, and this one kept beside the step.
    out.retried.push_back(set_aside(session_id, phase, attitude, attempt + 1, *problem,
                                    std::exchange(out.block.samples, {})));
  }
}

void RunEngine::run_step(int64_t session_id, const RunPhase& phase, const PlannedAttitude& attitude,
                         int index) {
  const auto step_start = Clock::now();
  step_start_us_ = utc_now_us();  // the reference's samples from here are the step's
  const PlanStep& planned = pending_.at(next_++);
  const drivers::Attitude& command = planned.commanded;
  progress_.attitude = &attitude;
  progress_.measured.reset();
  progress_.field_nT.reset();
  current_estimate_ = planned.estimate.total_s() / options_.time_scale;
  remaining_estimate_ = std::max(0.0, remaining_estimate_ - current_estimate_);
  current_start_ = step_start;
  db::Step step;
  step.phase = phase.phase.name;
  step.index = index;
  step.label = attitude.label;
  step.set = attitude.set;
  step.commanded = to_solver(attitude.attitude);
  step.started = db::utc_now_iso8601();

  enter(RunState::kMoving);
  devices_.turntable.move_to(command);
  settle(command);
  wait_fixture(command);
  const drivers::Attitude measured = devices_.turntable.status().measured();
  progress_.measured = measured;
  step.measured = written_turn(devices_.turntable.limits(), attitude.attitude, command, measured);
  if (devices_.batch)
    run_batch_step(phase, attitude, command, step, step_start);
  else
    store_step(session_id, phase, attitude, command, step, step_start);

  done_measured_ += std::chrono::duration<double>(Clock::now() - step_start).count();
  done_estimate_ += current_estimate_;
  current_estimate_ = 0;
}

void RunEngine::store_step(int64_t session_id, const RunPhase& phase,
                           const PlannedAttitude& attitude, const drivers::Attitude& command,
                           db::Step step, Clock::time_point step_start) {
  Sampled sampled;
  const auto cut_short = [&](const std::string& why) {
    for (SetAside& s : sampled.retried) cut_short_.push_back(std::move(s));
    if (sampled.block.samples.empty()) return;  // stopped before it took one
    cut_short_.push_back(set_aside(session_id, phase, attitude, sampled.attempt,
                                   "cut short: " + why, std::move(sampled.block.samples)));
  };
  try {
    sample_at_rest(sampled, session_id, phase, attitude, command, step_start);
  } catch (const Abandoned&) {
    cut_short("stop now");
    throw;
  } catch (const std::exception& e) {
    cut_short(e.what());
    throw;
  }
  step.mean_nT = sampled.block.mean_nT;
  step.stddev_nT = sampled.block.stddev_nT;
  step.chamber_C = chamber_air(phase);  // as the samples were taken, before the next move
  progress_.field_nT = sampled.block.mean_nT;
  step.finished = db::utc_now_iso8601();
  step.status = db::StepStatus::kCompleted;
  step.unstable = sampled.unstable;

  enter(RunState::kStoring);
  db::Transaction transaction(store_.database());
  store_.add_step(session_id, step, sampled.block.samples);
  for (const SetAside& s : sampled.retried)
    db::add_set_aside_block(store_, s.session_id, s.block, s.samples);
  for (const auto& note : sampled.notes) store_.add_event(session_id, "unstable", note);
  store_.add_event(session_id, "step",
                   phase.phase.name + " " + attitude.label +
                       (sampled.unstable ? " stored unstable (left out of fits)" : " stored"));
  store_reference_with_step(reference_.get(), store_, {session_id},
                            phase.phase.name + " " + attitude.label, step_start_us_);
  transaction.commit();
  if (sampled.unstable) {
    progress_.warning = true;
    enter(RunState::kStoring, "stored UNSTABLE, left out of fits: " + sampled.notes.back());
    progress_.warning = false;
  }
}

std::vector<int64_t> RunEngine::run_sessions(int64_t session_id) const {
  if (!devices_.batch) return {session_id};
  std::vector<int64_t> sessions;
  for (const BatchSensor& sensor : *devices_.batch) sessions.push_back(sensor.session_id);
  return sessions;
}

double RunEngine::eta_seconds() const {
  const auto scaled = [this](double estimate_s) {
    return scaled_estimate_s(estimate_s, done_measured_, done_estimate_);
  };
  double current = 0;
  if (current_estimate_ > 0) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - current_start_).count();
    current = std::max(0.0, scaled(current_estimate_) - elapsed);
  }
  return scaled(remaining_estimate_) + current;
}

}  // namespace rig::procedures

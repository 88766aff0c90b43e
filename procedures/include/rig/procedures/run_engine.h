// The run engine (DESIGN.md, "Run engine"): for each phase, for each attitude, move, wait for
// in-position, settle, sample (retrying when unstable), then store the step, its samples and
// its events in one transaction before the next move.
//
// Lifecycle, after ros2_control's: one enum class state, changed only by RunEngine::enter().
//
//   kIdle -> kPreparing -> kHoming -> ([kSoaking] (kMoving -> kSettling -> kSampling ->
//         kStoring)*)* -> kCompleted
// (kSoaking: before the first step at each temperature point, soak.cpp.)
//                   any state -> kInterrupted (Ctrl-C, operator declined, device failure)
//                   any state -> kFailed      (anything else: database, programming error)
//
// On every path out of run() the turntable is commanded to stop, and the stop confirmed; an
// unconfirmed stop is StopUnconfirmed.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rig/db/set_aside_blocks.h"
#include "rig/db/store.h"
#include "rig/drivers/chamber.h"
#include "rig/drivers/devices.h"
#include "rig/procedures/batch.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"
#include "rig/procedures/reference_logging.h"

namespace rig::procedures {

// Asked before each phase that has a prompt.
class Operator {
 public:
  virtual ~Operator() = default;
  // False when the operator declines: the run stops, interrupted, and can be resumed.
  virtual bool confirm(const Phase& phase) = 0;
};

// Unattended runs (--yes, or phases whose fixture does the work).
class UnattendedOperator final : public Operator {
 public:
  bool confirm(const Phase&) override { return true; }
};

// Set from a signal handler (atomics only, so async-signal-safe). The first request stops
// the run once the current step is stored; the second (or an abandon) gives up the current
// step at once. The first reason given is the one stored with the session.
class StopRequest {
 public:
  // `reason` must outlive the request (a string literal): a signal handler cannot allocate.
  void request(const char* reason = kOperatorStop) noexcept {
    note(reason);
    count_.fetch_add(1, std::memory_order_relaxed);
  }
  void abandon(const char* reason) noexcept {
    note(reason);
    count_.fetch_add(2, std::memory_order_relaxed);
  }
  bool stop_requested() const noexcept { return count_.load(std::memory_order_relaxed) > 0; }
  bool abandon_requested() const noexcept { return count_.load(std::memory_order_relaxed) > 1; }
  std::string reason() const {
    const char* r = reason_.load(std::memory_order_relaxed);
    return r ? r : kOperatorStop;
  }

  static constexpr const char* kOperatorStop = "stopped by the operator (Ctrl-C)";

 private:
  void note(const char* reason) noexcept {
    const char* none = nullptr;
    reason_.compare_exchange_strong(none, reason, std::memory_order_relaxed);
  }
  std::atomic<int> count_{0};
  std::atomic<const char*> reason_{nullptr};
};
static_assert(std::atomic<const char*>::is_always_lock_free,
              "StopRequest is used by signal handlers");

// The turntable's fault or emergency stop stopped the run. The session is marked interrupted
// with this message; the command exits 3. Any other device failure (link lost after its
// retries, a connection that cannot be made, a move that times out or stops off target) is
// rethrown as the drivers::DeviceError it is (exit 1), after the same bookkeeping.
class DeviceStop : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The turntable did not confirm a stop within the profile's stop_timeout_ms (the link is gone,
// or the controller does not answer): it may still be moving. Thrown after the session is
// marked interrupted with that said; the command exits 3 with it, loudly. Replaces whatever
// error ended the run, which is kept at the front of the message.
class StopUnconfirmed : public DeviceStop {
 public:
  explicit StopUnconfirmed(const std::string& why);
  static constexpr const char* kWarning =
      "THE TURNTABLE MAY STILL BE MOVING: rig could not confirm its stop; check the table (or "
      "press its emergency stop) before anyone goes near it";
};

// One phase with its attitudes in run order. The engine plans the steps it has still to run
// (estimate_steps, from where the table starts): their commanded angles (continuous axes the
// short way from the step before, so a resume after homing does not unwind the turns of the
// first run) and each step's own estimate for the ETA.
struct RunPhase {
  Phase phase;
  std::vector<PlannedAttitude> attitudes;  // as written: what the steps record
  std::optional<double> temperature_c;     // the point its steps are taken at (issue 31)
};

// Every phase of the plan; with temperature points, every phase at each point in turn, its
// labels point_label()'s.
std::vector<RunPhase> run_phases(const Plan& plan);

// RunOptions::fixture_switch from the profile's `[fixture] switch_s` (fixture_switch.cpp).
std::optional<std::chrono::milliseconds> fixture_switch_time(const drivers::RigProfile& profile);

// The procedure's sampling rule; without a max_stddev_nT of its own, the profile's
// [magnetometer] max_sample_std_nT.
SamplingRule sampling_rule(const Procedure& procedure, const drivers::RigProfile& profile);

enum class RunState {
  kIdle,
  kPreparing,
  kHoming,
  kMoving,
  kSettling,
  kSampling,
  kStoring,
  kSoaking,
  kCompleted,
  kInterrupted,
  kFailed
};
std::string_view to_string(RunState state);

struct Progress {
  RunState state = RunState::kIdle;
  std::string phase;
  int step = 0;   // 1-based over the whole run
  int steps = 0;  // in the whole run
  const PlannedAttitude* attitude = nullptr;
  // Until the run completes, in real seconds: the plan's estimates of the steps to come
  // (divided by the time scale; before the first move, `rig validate`'s figure), scaled by the
  // measured time of the steps done over their estimates, less the time spent in the current
  // step. Homing and operator prompts are in neither. Refreshed at every state change.
  double eta_seconds = 0;
  std::string message;  // e.g. "retry 1: std z 3.2 nT > 2.0 nT"
  // The encoders once the step settled (while homing: where the axes are on their way), as
  // the table reports them (a continuous axis may
  // read 1368 or -90 for 288 or 270): shown through `limits` (app::angle_text).
  std::optional<drivers::Attitude> measured;
  const AxisLimitsSet* limits = nullptr;  // the turntable's
  std::optional<solver::Vec3> field_nT;   // the step's mean field once sampled
  // The message is one the operator must see now, not a status line to overwrite (a step
  // stored unstable).
  bool warning = false;
};

struct RunDevices {
  drivers::Turntable& turntable;
  drivers::Magnetometer& magnetometer;
  drivers::Fixture* fixture = nullptr;  // none: phases may not set outputs
  // A batch (batch.h): every sensor's magnetometer and session, the first one's session the
  // run's (run()'s session_id, its events and lease); `magnetometer` is then not read.
  BatchSensors* batch = nullptr;
  // With `batch`: its sensors' magnetometers, member i being (*batch)[i]'s, read together at
  // each tick (magnetometer_bus.h: one request for sensors with contiguous registers).
  drivers::MagnetometerBus* batch_bus = nullptr;
  // The profile's [reference_magnetometer], logged through the run (reference_logging.h).
  drivers::Magnetometer* reference = nullptr;
  drivers::Chamber* chamber = nullptr;  // none: phases may not have a temperature
};

// A run connects to every device and reads the turntable's status before anything is stored:
// a rig that cannot be reached leaves no session behind. Throws drivers::ConnectionError
// (host:port and cause) or drivers::DeviceError.
void check_rig(const RunDevices& devices);

struct RunOptions {
  SamplingRule sampling;  // sampling_rule(): the procedure's, with the profile's std limit
  // Divides every wait of the engine (settle dwell, sample pacing). 1 on a real rig; the
  // simulator's --speed when the engine drives `rig sim`, so that its time scaling holds.
  double time_scale = 1.0;
  std::chrono::milliseconds home_timeout{120000};
  bool home_first = true;
  std::function<void(const Progress&)> on_progress;  // called on the engine's thread
  // Told at once, on the engine's thread, from whatever wait it is in (a move, settling,
  // sampling, homing), when a stop is heard: "stopping after this step (...)", "stopping now".
  std::function<void(const std::string&)> on_notice;
  ReferenceLogging reference_logging;  // with RunDevices::reference
  // At each temperature point: the rule both the chamber's air and the sensor meet before the
  // first step there, within `soak_timeout` (real seconds, divided by time_scale too).
  drivers::SoakRule soak;
  std::chrono::seconds soak_timeout{7200};
  std::chrono::milliseconds soak_poll{1000};
  // The profile's `[fixture] switch_s`: after a phase switches an output, its first sample
  // waits until this much real time (divided by time_scale) has passed since the switch. None
  // for a manual fixture (the operator's confirmation is the wait).
  std::optional<std::chrono::milliseconds> fixture_switch;
};

struct RunOutcome {
  db::SessionStatus status = db::SessionStatus::kCompleted;  // completed or interrupted
  std::string reason;
  int steps_total = 0;
  int steps_already_done = 0;  // found in the database (resume)
  int steps_completed = 0;     // by this run
};

class RunEngine {
 public:
  RunEngine(RunDevices devices, db::Store& store, RunOptions options, Operator& op,
            const StopRequest& stop);

  // Runs every step of `phases` not yet stored as completed in `session_id`.
  // Returns completed or interrupted (Ctrl-C, operator declined). Throws DeviceStop after a
  // device failure, rethrows anything else; the session's status and reason are stored, and
  // the turntable commanded to stop, before run() returns or throws.
  RunOutcome run(int64_t session_id, const std::vector<RunPhase>& phases);

  RunState state() const { return state_; }

 private:
  void enter(RunState state, const std::string& message = {});
  void prepare(int64_t session_id);
  void home(int64_t session_id);
  bool start_phase(int64_t session_id, const RunPhase& phase);
  // Sets the point and waits for the soak rule (soak.cpp); throws drivers::DeviceError when it
  // is not met in time, SoakStopped on a stop request.
  void soak(int64_t session_id, double point_c);
  // The chamber's measured air temperature for the step being sampled at a temperature point
  // (issue 31, stored with it); none elsewhere.
  std::optional<double> chamber_air(const RunPhase& phase);
  void run_step(int64_t session_id, const RunPhase& phase, const PlannedAttitude& attitude,
                int index);
  void settle(const drivers::Attitude& command);
  // Sets the phase's fixture outputs; one that changes starts the switch time (fixture_switch.cpp).
  void set_fixture(int64_t session_id, const Phase& phase);
  // Until the switch started by set_fixture() is over, the table watched as before a sample
  // (a fault or a second stop ends the wait; one away from `command` is the samples' to catch).
  void wait_fixture(const drivers::Attitude& command);
  // The switch waits of the pending steps that start a switching phase (switching_), as the
  // plan counts them (phase_order.h), for the ETA.
  void add_switch_waits(std::vector<PlanStep>& steps) const;
  // Before every sample: no axis moving, the attitude inside the window of the command (else
  // what is wrong); throws on a fault, e-stop or a stop that abandons the step.
  std::optional<std::string> rest_problem(const drivers::Attitude& command);
  // Before a retry: back to `command` if the table `moved`, and settled there again.
  void settle_again(const drivers::Attitude& command, bool moved);
  // Samples the attitude into `out`, retrying a block that is unstable or not taken at rest
  // (the block retried is kept in `out`, set aside). When it throws, `out` holds what was taken.
  struct Sampled;
  void sample_at_rest(Sampled& out, int64_t session_id, const RunPhase& phase,
                      const PlannedAttitude& attitude, const drivers::Attitude& command,
                      drivers::Clock::time_point step_start);
  // Samples taken at a step that are not its reading (set_aside_blocks.h).
  struct SetAside {
    int64_t session_id = 0;
    db::SetAsideBlock block;
    std::vector<db::Sample> samples;
  };
  static SetAside set_aside(int64_t session_id, const RunPhase& phase,
                            const PlannedAttitude& attitude, int attempt, std::string reason,
                            std::vector<db::Sample> samples);
  // The blocks a stop or a fault cut short wait in cut_short_ until the table has been told to
  // stop (finish); then they are stored. A store that fails then is said, not thrown: the
  // run's own end is what to report.
  void keep_cut_short();
  // One sensor's step: samples it at rest and stores the step with its samples and events.
  void store_step(int64_t session_id, const RunPhase& phase, const PlannedAttitude& attitude,
                  const drivers::Attitude& command, db::Step step,
                  drivers::Clock::time_point step_start);
  // A batch's step (batch_sampling.cpp): samples every sensor still answering, retaking only
  // the blocks that are unstable, and stores the step in each one's session in one
  // transaction. `step` holds what the sensors share (the attitudes and times).
  void run_batch_step(const RunPhase& phase, const PlannedAttitude& attitude,
                      const drivers::Attitude& command, db::Step step,
                      drivers::Clock::time_point step_start);
  void connect_batch();  // each sensor; one that does not answer drops out (said at once)
  void drop_sensor(BatchSensor& sensor, const std::string& why);
  // The session statuses of a batch's other sensors follow the run's (their own if failed).
  void set_batch_status(db::SessionStatus status, const std::string& why);
  double eta_seconds() const;
  // Announces a stop newly heard; throws to abandon the step (second stop). While homing,
  // `homing`: the first stop ends it too (no reading is at stake).
  void check_abandon(bool homing = false);
  // The steps still to run, from `from`: commands and estimates (remaining_estimate_).
  void plan_pending(const std::vector<PlannedAttitude>& pending, const drivers::Attitude& from);

  RunDevices devices_;
  db::Store& store_;
  RunOptions options_;
  Operator& operator_;
  const StopRequest& stop_;
  RunState state_ = RunState::kIdle;
  Progress progress_;
  std::vector<SetAside> cut_short_;
  // For the ETA (real seconds): the plan's estimate of the steps not yet run, and of the
  // steps run so far against what they took.
  std::vector<PlanStep> pending_;  // the steps still to run, in order (plan_pending)
  std::size_t next_ = 0;           // into pending_
  int stops_heard_ = 0;            // 0, 1 (after this step) or 2 (now): announced so far
  double remaining_estimate_ = 0;
  double done_estimate_ = 0;
  double done_measured_ = 0;
  double current_estimate_ = 0;
  drivers::Clock::time_point current_start_{};
  std::unique_ptr<ReferenceLogger> reference_;  // from prepare() to the run's end
  int64_t step_start_us_ = 0;                   // the current step's start, UTC microseconds
  std::map<std::string, bool> fixture_state_;   // as last set by this run (none: unknown)
  std::optional<drivers::Clock::time_point> fixture_ready_;  // the switch under way ends then
  std::vector<bool> switching_;  // per pending step: its phase sets outputs before it
  // The sessions the run writes: `session_id`, or every sensor's of a batch.
  std::vector<int64_t> run_sessions(int64_t session_id) const;
  std::optional<double> soaked_at_;  // the point the chamber was last soaked at by this run
};

// A stop request heard while soaking: the soak ends at once (no reading is at stake).
struct SoakStopped {
  double point_c = 0.0;
};

}  // namespace rig::procedures

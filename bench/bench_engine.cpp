// The run engine (issue 4). Results: docs/benchmarks.md, "Engine".
//   build-bench/bin/bench_engine
//
// 1. The engine's own time per step: RunEngine::run() against in-memory devices that are in
//    position the moment they are commanded and return a reading the moment they are read,
//    with settle_time 0 and a sampling rate so high that every pacing sleep_until() is in the
//    past. What is left is the engine's own work per step: state changes and the progress
//    callback, the statistics, and the one SQLite transaction per step (step + samples +
//    events) on a real Store (temporary file, WAL). BM_StoreStep is that transaction alone.
// 2. Estimated against simulated duration: plan() of an example procedure against the default
//    profile (rig seconds) against a real run on the in-process Simulator at --speed S over
//    Modbus TCP on loopback (wall seconds x S). One iteration each.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "rig/db/store.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/simulator.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"
#include "rig/procedures/run_engine.h"

#ifndef RIG_PROCEDURES_DIR
#error "RIG_PROCEDURES_DIR must name procedures/examples"
#endif

namespace {

namespace fs = std::filesystem;
using namespace rig;
using drivers::Clock;

// A temporary directory holding the benchmark's database (removed at exit).
class TempDb {
 public:
  TempDb() {
    path_ = fs::temp_directory_path() / ("rig-bench-engine-" + std::to_string(::getpid()));
    fs::create_directories(path_);
  }
  ~TempDb() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDb(const TempDb&) = delete;
  TempDb& operator=(const TempDb&) = delete;
  fs::path file(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

TempDb& temp_db() {
  static TempDb instance;
  return instance;
}

// ---- Test doubles: no waiting, no I/O --------------------------------------------------------

class InstantTurntable final : public drivers::Turntable {
 public:
  InstantTurntable() {
    for (auto& l : limits_) {
      l.continuous = true;
      l.min_deg = -1e9;
      l.max_deg = 1e9;
    }
  }
  void connect() override {}
  void enable() override { enabled_ = true; }
  void disable() override { enabled_ = false; }
  void home() override { position_ = {}; }
  void move_to(const drivers::Attitude& target, const drivers::Rates&) override {
    position_ = target;
  }
  bool stop() noexcept override { return true; }
  void reset_fault() override {}
  drivers::TurntableStatus status() override {
    drivers::TurntableStatus s;
    s.enabled = enabled_;
    const std::array<double, 3> p{position_.phi_deg, position_.gamma_deg, position_.theta_deg};
    for (int i = 0; i < 3; ++i) {
      auto& a = s.axes[static_cast<size_t>(i)];
      a.position_deg = p[static_cast<size_t>(i)];
      a.in_position = true;
      a.homed = true;
    }
    return s;
  }
  const std::array<drivers::AxisLimits, 3>& limits() const noexcept override { return limits_; }

 private:
  std::array<drivers::AxisLimits, 3> limits_{};
  drivers::Attitude position_{};
  bool enabled_ = false;
};

// A fixed field with a deterministic +-1.5 nT ripple: the statistics have real work to do and
// the block is stable under max_stddev_nT = 20 (no retries).
class InstantMagnetometer final : public drivers::Magnetometer {
 public:
  void connect() override {}
  drivers::MagnetometerReading read() override {
    drivers::MagnetometerReading r;
    r.time = Clock::now();
    const double ripple = 1.5 * std::sin(0.7 * static_cast<double>(counter_));
    r.field_nt = {20000.0 + ripple, -3000.0 - ripple, 45000.0 + 0.5 * ripple};
    r.temperature_c = 21.5;
    r.sample = ++counter_;
    return r;
  }

 private:
  std::uint64_t counter_ = 0;
};

class MemoryFixture final : public drivers::Fixture {
 public:
  void connect() override {}
  std::vector<std::string> outputs() const override { return {"carrier"}; }
  void set(const std::string& output, bool on) override { outputs_[output] = on; }
  bool get(const std::string& output) override { return outputs_[output]; }

 private:
  std::map<std::string, bool> outputs_;
};

int64_t new_session(db::Store& store, const std::string& procedure) {
  db::NewSession s;
  s.source = "run";
  s.procedure = procedure;
  s.tool_version = "bench";
  return store.create_session(s);
}

// ---- 1. The engine's own time per step -------------------------------------------------------

constexpr int kStepsPerRun = 100;

// One iteration = one RunEngine::run() of kStepsPerRun steps (one phase that sets the fixture,
// a new session each time) with state.range(0) samples per step. Real time per step is the
// per_step counter; the per-run work (session status, prepare, phase and end events) is
// spread over the 100 steps. range(1) = 1: the Store with PRAGMA synchronous = NORMAL (no fsync
// at commit), as BM_StoreStep below, to separate the engine's CPU work from the fsync.
void BM_EngineStep(benchmark::State& state) {
  const int samples = static_cast<int>(state.range(0));
  const bool normal = state.range(1) != 0;
  db::Store store(
      temp_db().file("engine-" + std::to_string(samples) + (normal ? "-n" : "-f") + ".db"));
  if (normal) store.database().execute("PRAGMA synchronous = NORMAL");

  procedures::RunPhase phase;
  phase.phase.name = "reference";
  phase.phase.fixture_outputs.emplace("carrier", false);
  for (int i = 0; i < kStepsPerRun; ++i) {
    procedures::PlannedAttitude a;
    a.label = "a" + std::to_string(i);
    a.attitude = {3.6 * i, 10.0 * (i % 7), 15.0 * (i % 5)};
    phase.attitudes.push_back(a);
  }
  const std::vector<procedures::RunPhase> phases{phase};

  procedures::RunOptions options;
  options.sampling.samples_per_attitude = samples;
  options.sampling.rate_hz = 1e9;  // 1 ns between samples: every sleep_until is in the past
  options.sampling.settle_time = std::chrono::milliseconds(0);
  options.sampling.max_stddev_nT = 20.0;
  options.time_scale = 1.0;
  std::int64_t callbacks = 0;
  options.on_progress = [&callbacks](const procedures::Progress& p) {
    benchmark::DoNotOptimize(p.eta_seconds);
    ++callbacks;
  };

  InstantTurntable turntable;
  InstantMagnetometer magnetometer;
  MemoryFixture fixture;
  procedures::UnattendedOperator op;
  procedures::StopRequest stop;

  for (auto _ : state) {
    state.PauseTiming();
    const int64_t session = new_session(store, "bench");
    state.ResumeTiming();
    procedures::RunEngine engine({turntable, magnetometer, &fixture}, store, options, op, stop);
    const auto outcome = engine.run(session, phases);
    if (outcome.steps_completed != kStepsPerRun) {
      state.SkipWithError("run did not complete every step");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() * kStepsPerRun);
  state.counters["per_step"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kStepsPerRun),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["callbacks_per_step"] =
      static_cast<double>(callbacks) / static_cast<double>(state.iterations() * kStepsPerRun);
}
BENCHMARK(BM_EngineStep)
    ->ArgNames({"samples", "sync_normal"})
    ->Args({10, 0})
    ->Args({100, 0})
    ->Args({10, 1})
    ->Args({100, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The engine's storing phase alone: BEGIN IMMEDIATE, add_step with N samples, one event,
// COMMIT (WAL, the Store's default synchronous = FULL: one fsync of the WAL per commit).
// range(1) = 1: the same with PRAGMA synchronous = NORMAL (no fsync at commit), to show how
// much of it is the fsync.
void BM_StoreStep(benchmark::State& state) {
  const int samples = static_cast<int>(state.range(0));
  const bool normal = state.range(1) != 0;
  db::Store store(
      temp_db().file("store-" + std::to_string(samples) + (normal ? "-n" : "-f") + ".db"));
  if (normal) store.database().execute("PRAGMA synchronous = NORMAL");
  const int64_t session = new_session(store, "bench");

  std::vector<db::Sample> block(static_cast<size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    auto& s = block[static_cast<size_t>(i)];
    s.t_s = 0.1 * i;
    s.field_nT = solver::Vec3(20000.0 + i, -3000.0, 45000.0);
    s.temperature_C = 21.5;
  }
  db::Step step;
  step.phase = "reference";
  step.commanded = {10, 20, 30};
  step.measured = step.commanded;
  step.mean_nT = solver::Vec3(20000.0, -3000.0, 45000.0);
  step.stddev_nT = solver::Vec3(1.0, 1.0, 1.0);
  step.started = db::utc_now_iso8601();
  step.finished = step.started;
  step.status = db::StepStatus::kCompleted;

  int index = 0;
  for (auto _ : state) {
    step.index = index;
    step.label = "s" + std::to_string(index++);
    db::Transaction transaction(store.database());
    store.add_step(session, step, block);
    store.add_event(session, "step", "reference " + step.label + " stored");
    transaction.commit();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StoreStep)
    ->ArgNames({"samples", "sync_normal"})
    ->Args({10, 0})
    ->Args({100, 0})
    ->Args({10, 1})
    ->Args({100, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// What a pacing wait costs when its time point has passed (libstdc++ reads the clock once and
// returns without sleeping when the time is past).
void BM_SleepUntilPast(benchmark::State& state) {
  const auto past = Clock::now();
  for (auto _ : state) std::this_thread::sleep_until(past);
}
BENCHMARK(BM_SleepUntilPast)->UseRealTime();

// ---- 2. Estimated against simulated run duration ---------------------------------------------

const char* const kProcedures[] = {"paper.toml", "sphere24.toml"};

// range(0): index into kProcedures; range(1): simulator speed S (and the engine's time_scale).
// Counters in rig seconds: estimated_s (plan.total), simulated_s (wall x S), ratio
// (simulated / estimated), sim_clock_s (the simulator's own clock over the run), and the
// simulated time split by engine state next to the estimate's split.
void BM_SimulatedRun(benchmark::State& state) {
  const std::string name = kProcedures[state.range(0)];
  const double speed = static_cast<double>(state.range(1));
  state.SetLabel(name);

  drivers::SimOptions sim_options;
  sim_options.profile = drivers::load_default_profile();
  sim_options.port = 0;
  sim_options.speed = speed;
  sim_options.seed = 7;
  drivers::Simulator sim(sim_options);
  sim.start();
  drivers::RigProfile profile = sim_options.profile;
  drivers::apply_endpoint(profile, "127.0.0.1:" + std::to_string(sim.port()));

  const auto procedure = procedures::load_procedure(fs::path(RIG_PROCEDURES_DIR) / name);
  const auto plan = procedures::plan(procedure, profile);
  const auto phases = procedures::run_phases(plan);
  db::Store store(temp_db().file("sim-" + name + "-" + std::to_string(state.range(1)) + ".db"));

  // Wall time spent in each engine state (from one progress callback to the next).
  std::map<procedures::RunState, double> in_state;
  procedures::RunState current = procedures::RunState::kIdle;
  Clock::time_point since{};
  procedures::RunOptions options;
  options.sampling = procedure.sampling;
  options.time_scale = speed;
  options.on_progress = [&](const procedures::Progress& p) {
    const auto now = Clock::now();
    if (since != Clock::time_point{})
      in_state[current] += std::chrono::duration<double>(now - since).count();
    current = p.state;
    since = now;
  };

  double wall_s = 0, sim_clock_s = 0;
  int steps = 0;
  for (auto _ : state) {
    const int64_t session = new_session(store, procedure.text);
    auto turntable = drivers::make_turntable(profile);
    auto magnetometer = drivers::make_magnetometer(profile);
    auto fixture = drivers::make_fixture(profile);
    procedures::UnattendedOperator op;
    procedures::StopRequest stop;
    procedures::RunEngine engine({*turntable, *magnetometer, fixture.get()}, store, options, op,
                                 stop);
    const double sim_start = sim.sim_time();
    const auto start = Clock::now();
    const auto outcome = engine.run(session, phases);
    wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    sim_clock_s = sim.sim_time() - sim_start;
    steps = outcome.steps_completed;
    if (outcome.status != db::SessionStatus::kCompleted) {
      state.SkipWithError(("run not completed: " + outcome.reason).c_str());
      break;
    }
  }
  using R = procedures::RunState;
  const double estimated = plan.total.total_s();
  const double simulated = wall_s * speed;
  state.counters["steps"] = steps;
  state.counters["estimated_s"] = estimated;
  state.counters["simulated_s"] = simulated;
  state.counters["ratio"] = simulated / estimated;
  state.counters["sim_clock_s"] = sim_clock_s;
  state.counters["est_move_s"] = plan.total.move_s;
  state.counters["est_settle_s"] = plan.total.settle_s;
  state.counters["est_sample_s"] = plan.total.sample_s;
  state.counters["sim_prepare_s"] = (in_state[R::kPreparing] + in_state[R::kHoming]) * speed;
  state.counters["sim_moving_s"] = in_state[R::kMoving] * speed;
  state.counters["sim_settling_s"] = in_state[R::kSettling] * speed;
  state.counters["sim_sampling_s"] = in_state[R::kSampling] * speed;
  state.counters["sim_storing_s"] = in_state[R::kStoring] * speed;
}
BENCHMARK(BM_SimulatedRun)
    ->ArgNames({"proc", "speed"})
    ->Args({0, 20})
    ->Args({1, 20})
    ->Args({0, 5})
    ->Args({1, 5})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();

#include "rig/app/run/run.h"

#include <chrono>
#include <sstream>
#include <stdexcept>

#include "common/process.h"
#include "rig/app/common/shipped_files.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/fit/session_fit.h"
#include "rig/drivers/chamber.h"
#include "rig/drivers/heartbeat.h"
#include "rig/drivers/magnetometer_bus.h"
#include "rig/drivers/magnetometer_slots.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/solver/fit.h"

namespace rig::app {

namespace {

std::string session_name(int64_t id) { return "session " + std::to_string(id); }

// The lines of `now` that differ from `then`, for the refusal message.
std::string difference(const std::string& then, const std::string& now) {
  std::istringstream a(then), b(now);
  std::string line_a, line_b, out;
  for (int line = 1; a.good() || b.good(); ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, line_a));
    const bool more_b = static_cast<bool>(std::getline(b, line_b));
    if (!more_a && !more_b) break;
    if (!more_a) line_a.clear();
    if (!more_b) line_b.clear();
    if (line_a != line_b)
      out += "\n  line " + std::to_string(line) + ": was '" + line_a + "', now '" + line_b + "'";
  }
  return out;
}

// The session's run lease, held while this process drives it (issue 10): two processes can
// never drive one session, and a dead one is found by the next command (process.h).
class HeldLease {
 public:
  HeldLease(db::Store& store, int64_t session_id, bool take_over_stale)
      : store_(store), lease_(our_lease(session_id)) {
    store_.acquire_lease(lease_, [take_over_stale](const db::RunLease& holder) {
      return lease_holder_gone(holder) || (take_over_stale && lease_stale(holder));
    });
    beat_at_ = std::chrono::steady_clock::now();
  }
  ~HeldLease() { store_.release_lease(lease_.session_id, lease_.pid); }
  HeldLease(const HeldLease&) = delete;
  HeldLease& operator=(const HeldLease&) = delete;

  // On the engine's thread, at its state changes. A lease taken over by another process means
  // two would drive the table: this one stops (the engine stops the turntable on the throw).
  void beat() {
    const auto now = std::chrono::steady_clock::now();
    if (now - beat_at_ < kLeaseHeartbeat) return;
    beat_at_ = now;
    if (!store_.touch_lease(lease_.session_id, lease_.pid))
      throw std::runtime_error("session " + std::to_string(lease_.session_id) +
                               " was taken over by another process (rig resume --force): "
                               "this run stops");
  }

 private:
  db::Store& store_;
  db::RunLease lease_;
  std::chrono::steady_clock::time_point beat_at_;
};

// Forwards the engine's progress to the observer, and keeps the lease alive.
procedures::RunOptions run_options(const RunPlan& run, const RunSettings& settings,
                                   RunObserver& observer, HeldLease& lease) {
  procedures::RunOptions options;
  options.sampling = procedures::sampling_rule(run.procedure, run.profile);
  options.time_scale = settings.time_scale;
  options.soak = run.plan.soak;
  options.fixture_switch = procedures::fixture_switch_time(run.profile);
  if (run.plan.temperature) options.soak_timeout = run.plan.temperature->timeout;
  options.on_progress = [&observer, &lease](const procedures::Progress& p) {
    lease.beat();
    observer.progress(p);
  };
  options.on_notice = [&observer](const std::string& message) { observer.note(message); };
  if (const auto& r = run.profile.reference) options.reference_logging = {r->period, r->max_gap_s};
  return options;
}

bool paired(solver::Model model) {
  return model == solver::Model::kAffine || model == solver::Model::kScalar;
}

// A session another process still drives cannot be resumed; --force takes over only a lease
// whose holder is provably gone or, on another host, has been silent for kLeaseStaleAfter.
void refuse_live_lease(const db::Store& store, int64_t session_id, bool force) {
  for (const auto& lease : store.leases()) {
    if (lease.session_id != session_id || lease_holder_gone(lease)) continue;
    const std::string name = session_name(session_id);
    if (lease.host == host_name())
      throw std::invalid_argument(name + " is being run by " + holder_name(lease) +
                                  ": stop that run first (--force never takes over a live one)");
    if (!force || !lease_stale(lease))
      throw std::invalid_argument(
          name + " is being run by " + holder_name(lease) + " (last heartbeat " + lease.heartbeat +
          "); if that process is gone, --force takes over once its heartbeat is " +
          std::to_string(kLeaseStaleAfter.count()) + " s old");
  }
}

}  // namespace

void require_operator(const procedures::Plan& plan, bool someone_can_answer) {
  if (someone_can_answer) return;
  for (const auto& phase : plan.phases) {
    if (phase.phase.prompt)
      throw std::invalid_argument("phase " + phase.phase.name +
                                  " asks the operator to confirm, and stdin is not a terminal: "
                                  "run it on a terminal or pass --yes");
  }
}

RunPlan plan_run(const std::filesystem::path& procedure_file, const drivers::RigProfile& profile) {
  RunPlan run{
      procedures::load_procedure(find_named_file(ShippedKind::kProcedure, procedure_file.string())),
      {},
      profile};
  run.plan = procedures::plan(run.procedure, run.profile);
  return run;
}

int64_t create_run_session(db::Store& store, const RunPlan& run, const SessionInfo& info) {
  check_fit_sources(store, run.procedure);  // before anything is stored or moves
  db::NewSession session;
  session.source = "run";
  if (!info.sensor.empty()) session.sensor = info.sensor;
  if (!info.operator_name.empty()) session.operator_name = info.operator_name;
  if (!info.notes.empty()) session.notes = info.notes;
  session.rig_profile = run.profile.text;
  session.procedure = run.procedure.text;
  session.source_file = info.source_file;
  session.host = host_name();
  session.tool_version = info.tool_version;
  return store.create_session(session);
}

RunPlan plan_resume(db::Store& store, int64_t session_id, const drivers::RigProfile& profile,
                    bool force, RunObserver& observer) {
  const db::SessionRecord session = store.session(session_id);
  const std::string name = session_name(session.id);
  if (session.source != "run" || !session.procedure || !session.rig_profile)
    throw std::invalid_argument(name + " was not run on a rig: nothing to resume");
  if (session.status == db::SessionStatus::kCompleted)
    throw std::invalid_argument(name + " is already completed");
  if (session.status == db::SessionStatus::kRunning) {
    refuse_live_lease(store, session.id, force);
    observer.note(name + " was left running (the process died?): resuming it");
  }
  if (profile.text != *session.rig_profile && !force)
    throw std::invalid_argument("the rig profile differs from the one " + name +
                                " ran with (pass --force to resume anyway):" +
                                difference(*session.rig_profile, profile.text));
  RunPlan run{procedures::parse_procedure(*session.procedure, name + " procedure"), {}, profile};
  run.plan = procedures::plan(run.procedure, run.profile);
  check_fit_sources(store, run.procedure);
  store.add_event(session.id, "resumed", "resumed on " + host_name());
  return run;
}

void check_rig_reachable(const drivers::RigProfile& profile,
                         const std::vector<std::string>& slots) {
  auto turntable = drivers::make_turntable(profile);
  std::vector<std::size_t> batch;
  for (const std::string& name : slots) {
    const auto slot = drivers::find_slot(profile, name);
    if (!slot) throw std::invalid_argument("the rig profile has no magnetometer '" + name + "'");
    batch.push_back(*slot);
  }
  // A batch's sensors through the bus its run reads them by, each one's errors naming it.
  std::optional<drivers::MagnetometerBus> bus;
  if (!batch.empty()) bus.emplace(profile, batch);
  auto own = bus ? nullptr : drivers::make_magnetometer(profile);
  auto fixture = profile.fixture.outputs.empty() ? nullptr : drivers::make_fixture(profile);
  auto chamber = drivers::make_chamber(profile);
  procedures::check_rig({.turntable = *turntable,
                         .magnetometer = bus ? bus->member(0) : *own,
                         .fixture = fixture.get(),
                         .chamber = chamber.get()});
  // Every further sensor answers too: one that does not is said before a session is made.
  for (std::size_t i = 1; bus && i < bus->size(); ++i) {
    bus->member(i).connect();
    static_cast<void>(bus->member(i).read());
  }
}

procedures::RunOutcome drive_run(db::Store& store, int64_t session_id, const RunPlan& run,
                                 const RunSettings& settings, procedures::Operator& op,
                                 const procedures::StopRequest& stop, RunObserver& observer,
                                 std::optional<BatchDevices> batch) {
  auto turntable = drivers::make_turntable(run.profile);
  // A batch's sensors come with their own drivers; the engine reads those.
  auto own = batch ? nullptr : drivers::make_magnetometer(run.profile);
  drivers::Magnetometer& magnetometer = batch ? batch->bus.member(0) : *own;
  auto fixture = run.profile.fixture.outputs.empty() ? nullptr : drivers::make_fixture(run.profile);
  auto reference = drivers::make_reference_magnetometer(run.profile);
  // The chamber only when the procedure has temperature points: a run at one temperature
  // leaves the chamber as it is.
  auto chamber = run.plan.temperature ? drivers::make_chamber(run.profile) : nullptr;
  if (chamber) chamber->connect();
  procedures::UnattendedOperator unattended;
  procedures::Operator& answering =
      settings.unattended ? static_cast<procedures::Operator&>(unattended) : op;

  HeldLease lease(store, session_id, settings.take_over_stale_lease);
  // A commit waits for another program's write lock as long as the procedure allows, the table
  // at rest meanwhile (the heartbeat below feeds its watchdog), and says why it waits.
  const long long allowed_s =
      std::chrono::ceil<std::chrono::seconds>(run.procedure.database_wait).count();
  store.database().set_lock_wait(
      run.procedure.database_wait, [&observer, allowed_s](std::chrono::milliseconds waited) {
        observer.note("waiting for the database: another program holds its write lock (" +
                      std::to_string(waited.count() / 1000) + " s of at most " +
                      std::to_string(allowed_s) +
                      " s, the procedure's database_wait_s); the table is held still");
      });
  procedures::RunEngine engine({.turntable = *turntable,
                                .magnetometer = magnetometer,
                                .fixture = fixture.get(),
                                .batch = batch ? &batch->sensors : nullptr,
                                .batch_bus = batch ? &batch->bus : nullptr,
                                .reference = reference.get(),
                                .chamber = chamber.get()},
                               store, run_options(run, settings, observer, lease), answering, stop);
  // Who drove the session, for its history (the lease goes when the run ends).
  store.add_event(session_id, kProcessEvent, process_identity());
  // Fed from its own thread while the engine drives the table: if this process dies or the
  // link goes, the controller's watchdog stops the table (a profile without one: a no-op).
  drivers::Heartbeat heartbeat(run.profile);
  heartbeat.start();
  return engine.run(session_id, procedures::run_phases(run.plan));
}

std::optional<Report> fit_after_run(db::Store& store, int64_t session_id, const RunPlan& run,
                                    RunObserver& observer) {
  const solver::Model model = run.procedure.fit.model;
  if (paired(model) && store.reading_pairs(session_id).empty()) {
    // validate warned: the steps are stored, to fit later.
    observer.note(session_name(session_id) + " has no reference/carrier pairs for model " +
                  std::string(solver::to_string(model)) + ": nothing to fit now; try rig fit " +
                  std::to_string(session_id) + " --model attitude");
    return std::nullopt;
  }
  return fit_and_store(store, session_id, procedure_request(run.procedure));
}

RunResult execute_run(db::Store& store, int64_t session_id, const RunPlan& run,
                      const RunSettings& settings, procedures::Operator& op,
                      const procedures::StopRequest& stop, RunObserver& observer) {
  RunResult result;
  result.outcome = drive_run(store, session_id, run, settings, op, stop, observer, std::nullopt);
  if (result.outcome.status == db::SessionStatus::kCompleted)
    result.report = fit_after_run(store, session_id, run, observer);
  return result;
}

}  // namespace rig::app

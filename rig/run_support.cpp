#include "run_support.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <optional>

#include <iostream>
#include <stdexcept>

#include "exit_codes.h"
#include "output.h"
#include "progress.h"
#include "report.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/solver/fit.h"
#include "session_fit.h"

namespace rig::cli {

namespace {

procedures::StopRequest* g_stop = nullptr;  // for the signal handler only

void on_stop_signal(int) {
  if (g_stop) g_stop->request();  // atomics only: async-signal-safe
}

}  // namespace

bool TerminalOperator::confirm(const procedures::Phase& phase) {
  std::cerr << "\n[" << phase.name << "] " << *phase.prompt << "\nType yes to continue: "
            << std::flush;
  std::string answer;
  if (!std::getline(std::cin, answer)) return false;
  return answer == "yes" || answer == "y" || answer == "YES";
}

StopOnSignals::StopOnSignals(procedures::StopRequest& stop) {
  g_stop = &stop;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

StopOnSignals::~StopOnSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  g_stop = nullptr;
}

void require_operator(const procedures::Plan& plan, bool unattended) {
  if (unattended || isatty(STDIN_FILENO)) return;
  for (const auto& phase : plan.phases) {
    if (phase.phase.prompt)
      throw std::invalid_argument("phase " + phase.phase.name +
                                  " asks the operator to confirm, and stdin is not a terminal: "
                                  "run it on a terminal or pass --yes");
  }
}

void check_rig_reachable(const drivers::RigProfile& profile) {
  auto turntable = drivers::make_turntable(profile);
  auto magnetometer = drivers::make_magnetometer(profile);
  auto fixture = profile.fixture.outputs.empty() ? nullptr : drivers::make_fixture(profile);
  procedures::check_rig({*turntable, *magnetometer, fixture.get()});
}

int execute_run(const GlobalOptions& global, db::Store& store, int64_t session_id,
                const procedures::Procedure& procedure, const procedures::Plan& plan,
                const drivers::RigProfile& profile, const RunSettings& settings) {
  require_operator(plan, settings.unattended);
  auto turntable = drivers::make_turntable(profile);
  auto magnetometer = drivers::make_magnetometer(profile);
  auto fixture = profile.fixture.outputs.empty() ? nullptr : drivers::make_fixture(profile);

  procedures::UnattendedOperator unattended;
  TerminalOperator terminal;
  procedures::Operator& op =
      settings.unattended ? static_cast<procedures::Operator&>(unattended) : terminal;
  procedures::StopRequest stop;
  StopOnSignals signals(stop);

  procedures::RunOptions options;
  options.sampling = procedures::sampling_rule(procedure, profile);
  options.time_scale = settings.time_scale;
  options.on_progress = ProgressPrinter(stderr);
  procedures::RunEngine engine({*turntable, *magnetometer, fixture.get()}, store, options, op,
                               stop);
  // Who is driving the session, so that `rig resume` can tell a dead run from a live one.
  store.add_event(session_id, kProcessEvent, process_identity());
  const procedures::RunOutcome outcome = engine.run(session_id, procedures::run_phases(plan));
  if (outcome.status != db::SessionStatus::kCompleted) {
    std::cerr << "rig: session " << session_id << " interrupted after " << outcome.steps_completed
              << " new steps (" << outcome.reason << "); continue with: rig resume " << session_id
              << '\n';
    return kExitInterrupted;
  }
  std::cerr << "session " << session_id << " completed: " << outcome.steps_total << " steps ("
            << outcome.steps_already_done << " from before)\n";

  const bool paired = procedure.fit.model == solver::Model::kAffine ||
                      procedure.fit.model == solver::Model::kScalar;
  if (paired && store.reading_pairs(session_id).empty()) {
    // validate warned: the steps are stored, to fit later (rig fit ID --model attitude).
    std::cerr << "session " << session_id << " has no reference/carrier pairs for model "
              << solver::to_string(procedure.fit.model) << ": nothing to fit now; try rig fit "
              << session_id << " --model attitude\n";
    return kExitOk;
  }
  const SessionFit made = fit_session(store, session_id, procedure_request(procedure), profile);
  const int64_t fit_id = store.add_fit(session_id, made.options, made.result);
  const db::FitRecord record = store.fit(session_id, fit_id);
  const db::SessionRecord session = store.session(session_id);
  if (global.json) print_json(report_json(session, record));
  else print_report_text(std::cout, session, record);
  return kExitOk;
}

std::string process_identity() {
  return "pid " + std::to_string(getpid()) + " on " + host_name();
}

bool driven_by_live_process(const db::Store& store, int64_t session_id) {
  std::optional<std::string> last;
  for (const auto& event : store.events(session_id))
    if (event.kind == kProcessEvent) last = event.message;
  if (!last) return false;
  const std::string suffix = " on " + host_name();
  if (last->rfind("pid ", 0) != 0 || last->size() <= suffix.size() ||
      last->compare(last->size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;  // another host: we cannot tell, and the operator decides
  const pid_t pid = static_cast<pid_t>(std::stol(last->substr(4)));
  return pid != getpid() && (::kill(pid, 0) == 0 || errno == EPERM);
}

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

}  // namespace rig::cli

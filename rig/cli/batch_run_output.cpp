#include "batch_run_output.h"

#include <iostream>

#include "output.h"
#include "table.h"

namespace rig::cli {

namespace {

nlohmann::json sensor_json(const app::BatchSensorResult& s) {
  nlohmann::json fit = nullptr;
  if (s.report)
    fit = {{"id", s.report->fit.id},
           {"status", db::to_string(s.report->fit.status)},
           {"after_rms_nT", s.report->fit.result.fit_set.after.rms}};
  return {{"slot", s.slot},
          {"serial", s.serial},
          {"session", s.session_id},
          {"status", db::to_string(s.status)},
          {"reason", s.reason ? nlohmann::json(*s.reason) : nlohmann::json(nullptr)},
          {"fit", fit}};
}

int finish_batch(const GlobalOptions& global, const app::BatchRunResult& result,
                 const StopOnSignals& signals, const std::string& hint) {
  const procedures::RunOutcome& outcome = result.outcome;
  const bool completed = outcome.status == db::SessionStatus::kCompleted;
  const int status = completed ? kExitOk : signals.exit_status();
  if (completed)
    std::cerr << "batch " << result.batch_id
              << " completed: " << app::counted(outcome.steps_total, "step") << " ("
              << outcome.steps_already_done << " from before)\n";
  else
    std::cerr << "rig: batch " << result.batch_id << " interrupted after "
              << app::counted(outcome.steps_completed, "new step") << " (" << outcome.reason
              << "); continue with: " << hint << '\n';
  if (global.json) {
    nlohmann::json sensors = nlohmann::json::array();
    for (const auto& s : result.sensors) sensors.push_back(sensor_json(s));
    print_json({{"batch", result.batch_id},
                {"status", db::to_string(outcome.status)},
                {"reason", outcome.reason},
                {"steps_total", outcome.steps_total},
                {"resume", completed ? nlohmann::json(nullptr) : nlohmann::json(hint)},
                {"sensors", sensors},
                {"exit", status}});
    return status;
  }
  Table table({"slot", "serial", "session", "status", "fit", "after RMS nT", "note"});
  for (const auto& s : result.sensors) {
    table.add({s.slot, s.serial, std::to_string(s.session_id), std::string(db::to_string(s.status)),
               s.report ? std::to_string(s.report->fit.id) + " " +
                              std::string(db::to_string(s.report->fit.status))
                        : "-",
               s.report ? fixed(s.report->fit.result.fit_set.after.rms, 2) : "-",
               s.reason.value_or("")});
  }
  table.print(std::cout);
  return status;
}

}  // namespace

int run_batch(const GlobalOptions& global, db::Store& store, const app::RunPlan& run,
              const app::SessionInfo& info, const std::vector<app::SensorAssignment>& sensors,
              bool yes, double time_scale, StopOnSignals& signals) {
  const app::BatchSessions batch = app::create_batch_sessions(store, run, info, sensors);
  std::cerr << "batch " << batch.batch_id << ": "
            << app::counted(static_cast<long long>(batch.members.size()), "sensor") << " (sessions";
  for (const auto& m : batch.members) std::cerr << ' ' << m.session_id;
  std::cerr << "), " << run.plan.procedure_name << " on " << run.profile.name << ", "
            << procedures::format_duration(run.plan.total.total_s()) << " estimated\n";
  return resume_batch(global, store, batch.batch_id, run, {yes, time_scale, false}, signals);
}

int resume_batch(const GlobalOptions& global, db::Store& store, int64_t batch_id,
                 const app::RunPlan& run, const app::RunSettings& settings,
                 StopOnSignals& signals) {
  ProgressPrinter printer(stderr);
  TerminalOperator terminal(printer);
  const int64_t lead = store.batch(batch_id).members.front().session_id;
  const app::BatchRunResult result =
      app::execute_batch_run(store, batch_id, run, settings, terminal, signals.request(), printer);
  printer.finish();
  return finish_batch(global, result, signals,
                      resume_command(global, lead, settings.time_scale, settings.unattended));
}

}  // namespace rig::cli

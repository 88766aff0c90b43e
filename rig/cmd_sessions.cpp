// rig sessions; rig show ID
#include <cstdio>
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "table.h"

namespace rig::cli {

namespace {

using nlohmann::json;

json optional_json(const std::optional<std::string>& value) {
  return value ? json(*value) : json(nullptr);
}

json session_json(const db::SessionRecord& s) {
  return {{"id", s.id},
          {"created", s.created},
          {"source", s.source},
          {"sensor", optional_json(s.sensor)},
          {"operator", optional_json(s.operator_name)},
          {"notes", optional_json(s.notes)},
          {"source_file", optional_json(s.source_file)},
          {"source_sha256", optional_json(s.source_sha256)},
          {"status", db::to_string(s.status)},
          {"status_reason", optional_json(s.status_reason)},
          {"tool_version", s.tool_version},
          {"readings", s.readings},
          {"latest_fit", s.latest_fit ? json(*s.latest_fit) : json(nullptr)},
          {"latest_fit_after_rms_nT",
           s.latest_fit_after_rms_nT ? json(*s.latest_fit_after_rms_nT) : json(nullptr)}};
}

int run_sessions(const GlobalOptions& global) {
  const db::Store store = open_store(global, /*write=*/false);
  const auto sessions = store.sessions();
  if (global.json) {
    json list = json::array();
    for (const auto& s : sessions) list.push_back(session_json(s));
    print_json({{"sessions", list}});
    return 0;
  }
  Table table({"id", "created", "source", "sensor", "status", "readings", "fit", "after RMS nT"});
  for (const auto& s : sessions) {
    table.add({std::to_string(s.id), s.created, s.source, s.sensor.value_or("-"),
               std::string(db::to_string(s.status)), std::to_string(s.readings),
               s.latest_fit ? std::to_string(*s.latest_fit) : "-",
               s.latest_fit_after_rms_nT ? fixed(*s.latest_fit_after_rms_nT, 1) : "-"});
  }
  table.print(std::cout);
  return 0;
}

json step_json(const db::StepRecord& step) {
  auto vec = [](const std::optional<solver::Vec3>& v) {
    return v ? json::array({v->x(), v->y(), v->z()}) : json(nullptr);
  };
  return {{"id", step.id},
          {"phase", step.phase},
          {"index", step.index},
          {"label", step.label},
          {"set", solver::to_string(step.set)},
          {"commanded_deg",
           {step.commanded.phi_deg, step.commanded.gamma_deg, step.commanded.theta_deg}},
          {"mean_nT", vec(step.mean_nT)},
          {"stddev_nT", vec(step.stddev_nT)},
          {"total_nT", step.total_nT ? json(*step.total_nT) : json(nullptr)},
          {"samples", step.sample_count},
          {"status", db::to_string(step.status)},
          {"unstable", step.unstable}};
}

std::string vector_text(const std::optional<solver::Vec3>& v, const std::optional<double>& total) {
  if (v) return fixed(v->x(), 1) + " " + fixed(v->y(), 1) + " " + fixed(v->z(), 1);
  if (total) return "|F| " + fixed(*total, 1);
  return "-";
}

void print_session_header(const db::SessionRecord& s) {
  std::cout << "session " << s.id << "  " << s.created << "  " << s.source << "  "
            << db::to_string(s.status) << (s.status_reason ? " (" + *s.status_reason + ")" : "")
            << '\n';
  if (s.sensor) std::cout << "sensor    " << *s.sensor << '\n';
  if (s.operator_name) std::cout << "operator  " << *s.operator_name << '\n';
  if (s.source_file) std::cout << "file      " << *s.source_file << '\n';
  if (s.source_sha256) std::cout << "sha256    " << *s.source_sha256 << '\n';
  if (s.notes) std::cout << "notes     " << *s.notes << '\n';
  std::cout << "readings  " << s.readings << '\n';
  if (s.latest_fit) {
    std::cout << "latest fit " << *s.latest_fit << ", after RMS "
              << (s.latest_fit_after_rms_nT ? fixed(*s.latest_fit_after_rms_nT, 1) : "-")
              << " nT\n";
  }
}

int run_show(const GlobalOptions& global, int64_t id) {
  const db::Store store = open_store(global, /*write=*/false);
  const db::SessionRecord session = store.session(id);
  const auto steps = store.steps(id);
  if (global.json) {
    json list = json::array();
    for (const auto& step : steps) list.push_back(step_json(step));
    json out = session_json(session);
    out["steps"] = list;
    print_json(out);
    return 0;
  }
  print_session_header(session);
  std::cout << '\n';
  Table table({"phase", "label", "set", "phi", "gamma", "theta", "field nT (x y z)", "samples",
               "status"});
  for (const auto& step : steps) {
    table.add({step.phase, step.label, std::string(solver::to_string(step.set)),
               fixed(step.commanded.phi_deg, 2), fixed(step.commanded.gamma_deg, 2),
               fixed(step.commanded.theta_deg, 2), vector_text(step.mean_nT, step.total_nT),
               std::to_string(step.sample_count),
               std::string(db::to_string(step.status)) + (step.unstable ? " UNSTABLE" : "")});
  }
  table.print(std::cout);
  int unstable = 0;
  for (const auto& step : steps) unstable += step.unstable ? 1 : 0;
  if (unstable) {
    std::cout << unstable << " step(s) UNSTABLE after their sampling retries: left out of fits "
              << "unless rig fit --include-unstable (rig show --json: stddev_nT)\n";
  }
  return 0;
}

}  // namespace

void register_sessions(Commands& commands) {
  CLI::App* cmd = commands.app.add_subcommand("sessions", "List the sessions in the database");
  cmd->callback([&commands] {
    commands.selected = [&commands] { return run_sessions(commands.global); };
  });
}

void register_show(Commands& commands) {
  auto id = std::make_shared<int64_t>(0);
  CLI::App* cmd = commands.app.add_subcommand("show", "Show a session and its readings");
  cmd->add_option("id", *id, "Session id")->required();
  cmd->callback([&commands, id] {
    commands.selected = [&commands, id] { return run_show(commands.global, *id); };
  });
}

}  // namespace rig::cli

// rig sessions; rig show ID
#include <cstdio>
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/app/common/display_text.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/fit/fits.h"
#include "rig/app/review/session_admin.h"
#include "rig/app/review/sessions.h"
#include "table.h"

namespace rig::cli {

namespace {

using nlohmann::json;

// "26" when every step is done, else "12/26".
std::string steps_text(const app::SessionSummary& s) {
  if (s.steps_completed == s.steps) return std::to_string(s.steps);
  return std::to_string(s.steps_completed) + "/" + std::to_string(s.steps);
}

// "the" fit: the accepted one, else the latest, with its standing.
std::string fit_text(const app::SessionSummary& s) {
  const auto& fit = s.fits.fit;
  if (!fit) return "-";
  return std::to_string(fit->id) + " " + fit->model + " " +
         std::string(app::to_string(fit->standing));
}

std::string rms_text(const std::optional<app::FitBrief>& fit) {
  return fit && fit->after_rms_nT ? fixed(*fit->after_rms_nT, 1) : "-";
}

std::string newer_text(const app::SessionSummary& s) {
  const auto& newer = s.fits.newer_candidate;
  if (!newer) return "-";
  return std::to_string(newer->id) + " " + std::string(app::to_string(newer->standing)) + " " +
         rms_text(newer) + " nT";
}

struct SessionsArgs {
  app::SessionFilter filter;
  app::SessionPageRequest page;
  bool paged = false;  // a filter or a page was asked for
};

void print_sessions_table(const std::vector<app::SessionSummary>& sessions) {
  Table table({"id", "created", "source", "sensor", "status", "steps", "readings", "fit",
               "after RMS nT", "newer candidate", "tags"});
  for (const auto& summary : sessions) {
    const db::SessionRecord& s = summary.record;
    std::string tags;
    for (const auto& tag : summary.tags) tags += (tags.empty() ? "" : ",") + tag;
    table.add({std::to_string(s.id), s.created, s.source, s.sensor.value_or("-"),
               std::string(db::to_string(s.status)), steps_text(summary),
               std::to_string(summary.readings), fit_text(summary), rms_text(summary.fits.fit),
               newer_text(summary), tags.empty() ? "-" : tags});
  }
  table.print(std::cout);
}

int run_sessions(const GlobalOptions& global, const SessionsArgs& args) {
  const db::Store store = open_store(global, app::StoreAccess::kRead);
  if (!args.paged) {  // every session, oldest first, as always
    const auto sessions = app::list_sessions(store);
    if (global.json) {
      json list = json::array();
      for (const auto& s : sessions) list.push_back(app::session_json(s));
      print_json({{"sessions", list}});
    } else {
      print_sessions_table(sessions);
    }
    return 0;
  }
  // The filters and pages of rig serve's list: newest first.
  const app::SessionList found = app::find_sessions(store, args.filter, args.page);
  if (global.json) {
    print_json(app::session_list_json(found));
    return 0;
  }
  print_sessions_table(found.sessions);
  const int64_t first = found.sessions.empty() ? 0 : found.page.offset + 1;
  std::cout << "sessions " << first << " to "
            << found.page.offset + static_cast<int64_t>(found.sessions.size()) << " of "
            << found.total << " that match, newest first (--offset, --limit)\n";
  return 0;
}

std::string vector_text(const std::optional<solver::Vec3>& v, const std::optional<double>& total) {
  if (v) return fixed(v->x(), 1) + " " + fixed(v->y(), 1) + " " + fixed(v->z(), 1);
  if (total) return "|F| " + fixed(*total, 1);
  return "-";
}

void print_session_header(const app::SessionSummary& summary) {
  const db::SessionRecord& s = summary.record;
  // Stored text through app::terminal_text: a serial or a note cannot drive the terminal.
  const auto shown = [](const std::string& text) { return app::terminal_text(text); };
  std::cout << "session " << s.id << "  " << shown(s.created) << "  " << shown(s.source) << "  "
            << db::to_string(s.status)
            << (s.status_reason ? " (" + shown(*s.status_reason) + ")" : "") << '\n';
  if (s.sensor) std::cout << "sensor    " << shown(*s.sensor) << '\n';
  if (s.operator_name) std::cout << "operator  " << shown(*s.operator_name) << '\n';
  if (s.source_file) std::cout << "file      " << shown(*s.source_file) << '\n';
  if (s.source_sha256) std::cout << "sha256    " << shown(*s.source_sha256) << '\n';
  if (s.notes) std::cout << "notes     " << shown(*s.notes) << '\n';
  std::cout << "steps     " << steps_text(summary) << '\n';
  std::cout << "readings  " << summary.readings << " (" << summary.pairs
            << " reference/carrier pairs)\n";
  if (summary.fits.fit) std::cout << "fit       " << app::fit_brief_text(*summary.fits.fit) << '\n';
  if (summary.fits.newer_candidate)
    std::cout << "newer candidate: " << app::fit_brief_text(*summary.fits.newer_candidate) << '\n';
}

// JSON text indented by `spaces` more, for a document printed piece by piece.
std::string indented(const std::string& text, int spaces) {
  const std::string pad(static_cast<size_t>(spaces), ' ');
  std::string out = pad;
  for (const char c : text) {
    out += c;
    if (c == '\n') out += pad;
  }
  return out;
}

// The session's JSON as print_json would print it, with "steps" the array of its steps last,
// streamed: a session of 10^6 steps in the memory of one.
void print_show_json(const db::Store& store, const app::SessionSummary& summary,
                     const app::StepPage& page) {
  json head = app::session_json(summary);
  head.erase("steps");  // the count; `steps` is the array in `rig show --json`
  std::string text = head.dump(2);
  text.erase(text.size() - 2);  // the closing "\n}"
  std::cout << text << ",\n  \"steps\": [";
  bool first = true;
  app::visit_session_steps(store, summary.record.id, page, [&](const db::StepRecord& step) {
    std::cout << (first ? "\n" : ",\n") << indented(app::step_json(step).dump(2), 4);
    first = false;
  });
  std::cout << (first ? "]" : "\n  ]") << "\n}\n";
}

int run_show(const GlobalOptions& global, const SessionArg& named, const app::StepPage& page) {
  const db::Store store = open_store(global, app::StoreAccess::kRead);
  const int64_t id = named.in(store);
  const app::SessionSummary summary = app::session_summary(store, id);
  if (global.json) {
    print_show_json(store, summary, page);
    return 0;
  }
  print_session_header(summary);
  std::cout << '\n';
  // A run at temperature points: the chamber's air as each step was sampled (issue 31).
  const bool chamber = store.has_chamber_temperatures(id);
  std::vector<std::string> columns{
      "phase", "label", "set", "phi", "gamma", "theta", "field nT (x y z)", "samples", "status"};
  if (chamber) columns.insert(columns.end() - 1, "chamber C");
  StreamingTable table(columns, std::cout);
  int shown = 0;
  int unstable = 0;
  const auto axes = app::session_axes(summary.record);  // headings in [0, 360) (issue 26)
  app::visit_session_steps(store, id, page, [&](const db::StepRecord& step) {
    std::vector<std::string> row{
        step.phase,
        step.label,
        std::string(solver::to_string(step.set)),
        app::angle_text(step.commanded.phi_deg, axes[0]),
        app::angle_text(step.commanded.gamma_deg, axes[1]),
        app::angle_text(step.commanded.theta_deg, axes[2]),
        vector_text(step.mean_nT, step.total_nT),
        std::to_string(step.sample_count),
        std::string(db::to_string(step.status)) + (step.unstable ? " UNSTABLE" : "")};
    if (chamber) row.insert(row.end() - 1, step.chamber_C ? fixed(*step.chamber_C, 2) : "-");
    table.add(row);
    ++shown;
    unstable += step.unstable ? 1 : 0;
  });
  table.finish();
  if (shown < summary.steps) {
    std::cout << "steps " << page.offset + 1 << " to " << page.offset + shown << " of "
              << summary.steps << " shown (--offset, --limit)\n";
  }
  if (unstable) {
    std::cout << unstable << " step(s) UNSTABLE after their sampling retries: left out of fits "
              << "unless rig fit --include-unstable (rig show --json: stddev_nT)\n";
  }
  if (const std::string kept = app::set_aside_text(app::set_aside_count(store, id)); !kept.empty())
    std::cout << kept << '\n';
  return 0;
}

}  // namespace

void register_sessions(Commands& commands) {
  auto args = std::make_shared<SessionsArgs>();
  CLI::App* cmd = add_command(commands, "sessions",
                              "List the sessions in the database (all, oldest first; with a "
                              "filter or a page, those that match, newest first)");
  app::SessionFilter& f = args->filter;
  cmd->add_option("--sensor", f.sensor, "Sessions whose sensor serial contains this");
  cmd->add_option("--status", f.status, "created, running, completed, interrupted or failed");
  cmd->add_option("--procedure", f.procedure, "Sessions run with the procedure of this name");
  cmd->add_option("--tag", f.tag, "Sessions with this tag");
  cmd->add_option("--from", f.from_date, "Sessions created on or after this day (YYYY-MM-DD, UTC)");
  cmd->add_option("--to", f.to_date, "Sessions created on or before this day (YYYY-MM-DD, UTC)");
  cmd->add_option("--offset", args->page.offset, "Matching sessions to skip")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--limit", args->page.limit,
                  "Matching sessions to list at most (default 50, at most " +
                      std::to_string(app::kMaxSessionPage) + ")")
      ->check(CLI::Range(int64_t{0}, app::kMaxSessionPage));
  cmd->callback([&commands, args, cmd] {
    args->paged = false;
    for (const char* name :
         {"--sensor", "--status", "--procedure", "--tag", "--from", "--to", "--offset", "--limit"})
      args->paged = args->paged || cmd->count(name) > 0;
    commands.selected = [&commands, args] { return run_sessions(commands.global, *args); };
  });
}

void register_show(Commands& commands) {
  auto id = std::make_shared<SessionArg>();
  auto page = std::make_shared<app::StepPage>();
  auto limit = std::make_shared<int64_t>(-1);
  CLI::App* cmd = add_command(commands, "show", "Show a session and its readings");
  cmd->add_option("id", id->text, kSessionHelp)->required();
  cmd->add_option("--offset", page->offset, "Steps to skip, in plan order")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--limit", *limit, "Steps to show at most (default: all)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([&commands, id, page, limit] {
    if (*limit >= 0) page->limit = *limit;
    commands.selected = [&commands, id, page] { return run_show(commands.global, *id, *page); };
  });
}

}  // namespace rig::cli

#include "run_output.h"

#include <signal.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <iostream>

#include "exit_codes.h"
#include "output.h"
#include "report.h"
#include "rig/app/common/display_text.h"
#include "rig/app/common/text_escape.h"

namespace rig::cli {

namespace {

using app::duration_text;

// Set by SIGWINCH (the terminal was resized): the width is measured again at the next redraw.
volatile std::sig_atomic_t g_resized = 1;
void on_resize(int) { g_resized = 1; }

procedures::StopRequest* g_stop = nullptr;  // for the signal handler only
volatile std::sig_atomic_t g_last_signal = 0;

// Every signal that would end the process ends the run instead, with the turntable stopped and
// the session marked interrupted with the signal's reason (issue 10). A second signal of any
// kind abandons the current step at once; SIGQUIT does so at once.
constexpr std::array kStopSignals = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

void on_stop_signal(int signal) {
  if (g_last_signal == 0) g_last_signal = signal;
  if (!g_stop) return;
  switch (signal) {  // atomics only: async-signal-safe
    case SIGTERM:
      g_stop->request("terminated (SIGTERM)");
      break;
    case SIGHUP:
      g_stop->request("hangup (SIGHUP: the terminal or SSH session went away)");
      break;
    case SIGQUIT:
      g_stop->abandon("quit (SIGQUIT)");
      break;
    default:
      g_stop->request(procedures::StopRequest::kOperatorStop);
      break;
  }
}

// Quoted for a POSIX shell when it needs to be.
std::string shell_word(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789-_./:=+,@%") == std::string::npos)
    return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string fit_status_line(const StatusLine& line, const std::string& eta, int columns) {
  // Least important last: dropped first.
  const std::string* optional[] = {&line.phase, &line.label, &line.target, &line.at, &line.field};
  std::size_t kept = std::size(optional);
  const auto compose = [&] {
    std::string out;
    const auto word = [&out](const std::string& w) {
      if (w.empty()) return;
      if (!out.empty()) out += ' ';
      out += w;
    };
    if (kept > 0) word(line.phase);
    word(line.step);
    if (kept > 1) word(line.label);
    if (kept > 2) word(line.target);
    word(line.state);
    if (kept > 3 && !line.at.empty()) out += ", at " + line.at;
    if (kept > 4 && !line.field.empty()) out += ", field " + line.field;
    return out;
  };
  std::string out = compose() + ", ETA " + eta;
  if (columns <= 0) return out;
  // The last column stays empty: a terminal that wraps at the margin would move the cursor on.
  const auto width = static_cast<std::size_t>(std::max(1, columns - 1));
  while (out.size() > width && kept > 0) {
    --kept;
    out = compose() + ", ETA " + eta;
  }
  if (out.size() <= width) return out;
  // Still too wide (a long retry message, a very narrow terminal): the state is cut, the ETA
  // kept.
  const std::string tail = ", ETA " + eta;
  if (tail.size() >= width) return tail.substr(tail.size() - width);
  return compose().substr(0, width - tail.size()) + tail;
}

ProgressPrinter::ProgressPrinter(std::FILE* stream)
    : stream_(stream), terminal_(isatty(fileno(stream)) != 0) {
  if (!terminal_) return;
  struct sigaction action {};
  action.sa_handler = on_resize;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a resize interrupts nothing
  sigaction(SIGWINCH, &action, &old_winch_);
  g_resized = 1;
  ticker_ = std::jthread([this](std::stop_token stop) { tick(stop); });
}

ProgressPrinter::~ProgressPrinter() {
  finish();
  if (terminal_) sigaction(SIGWINCH, &old_winch_, nullptr);
}

void ProgressPrinter::finish() {
  if (ticker_.joinable()) {
    ticker_.request_stop();
    wake_.notify_all();
    ticker_.join();
  }
  std::lock_guard lock(mutex_);
  close_line();
}

void ProgressPrinter::close_line() {
  if (line_open_) std::fputc('\n', stream_);
  line_open_ = false;
  step_line_.reset();
}

int ProgressPrinter::columns() {
  if (g_resized) {
    g_resized = 0;
    struct winsize size {};
    columns_ = ioctl(fileno(stream_), TIOCGWINSZ, &size) == 0 ? size.ws_col : 0;
  }
  return columns_;
}

void ProgressPrinter::redraw() {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - eta_at_).count();
  const std::string line =
      fit_status_line(*step_line_, duration_text(eta_seconds_ - elapsed), columns());
  std::fprintf(stream_, "\r\033[K%s", line.c_str());
  std::fflush(stream_);
  line_open_ = true;
}

void ProgressPrinter::tick(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (!stop.stop_requested()) {
    wake_.wait_for(lock, stop, std::chrono::seconds(1), [] { return false; });
    if (!stop.stop_requested() && step_line_) redraw();
  }
}

void ProgressPrinter::note(const std::string& message) {
  std::lock_guard lock(mutex_);
  close_line();
  std::fprintf(stream_, "%s\n", message.c_str());
  std::fflush(stream_);
}

void ProgressPrinter::progress(const procedures::Progress& p) {
  using procedures::RunState;
  const bool step_state =
      p.attitude && (p.state == RunState::kMoving || p.state == RunState::kSettling ||
                     p.state == RunState::kSampling || p.state == RunState::kStoring);
  std::lock_guard lock(mutex_);
  if (p.state == RunState::kHoming && p.measured) {
    // Homing on its way: redrawn in place on a terminal; a log has had its "homing" line.
    if (!terminal_) return;
    StatusLine line;
    line.state = "homing";
    if (p.limits) line.at = app::attitude_text(*p.measured, *p.limits);
    step_line_ = std::move(line);
    eta_seconds_ = p.eta_seconds;
    eta_at_ = std::chrono::steady_clock::now();
    redraw();
    return;
  }
  if (!step_state) {
    close_line();
    std::fprintf(stream_, "%s%s\n", std::string(procedures::to_string(p.state)).c_str(),
                 p.message.empty() ? "" : (": " + p.message).c_str());
    std::fflush(stream_);
    return;
  }
  StatusLine line;
  line.phase = p.phase;
  line.step = std::to_string(p.step) + "/" + std::to_string(p.steps);
  line.label = app::terminal_text(p.attitude->label);
  line.state =
      std::string(procedures::to_string(p.state)) + (p.message.empty() ? "" : ": " + p.message);
  if (p.limits) {
    line.target = app::attitude_text(p.attitude->attitude, *p.limits, 1);
    if (p.measured) line.at = app::attitude_text(*p.measured, *p.limits);
  }
  if (p.field_nT) {
    char text[160];
    std::snprintf(text, sizeof text, "(%.0f, %.0f, %.0f) nT", p.field_nT->x() + 0.0,
                  p.field_nT->y() + 0.0, p.field_nT->z() + 0.0);
    line.field = text;
  }
  if (terminal_ && p.warning) {
    // A warning stays on the screen, whole (it may wrap: it is not redrawn), not overwritten.
    close_line();
    std::fprintf(stream_, "%s\n", fit_status_line(line, duration_text(p.eta_seconds), 0).c_str());
    std::fflush(stream_);
  } else if (terminal_) {
    step_line_ = std::move(line);
    eta_seconds_ = p.eta_seconds;
    eta_at_ = std::chrono::steady_clock::now();
    redraw();
  } else if (p.state == RunState::kStoring || !p.message.empty() || p.warning) {
    // One line a step (and one per retry) for logs, CI and pipes.
    std::fprintf(stream_, "%s\n", fit_status_line(line, duration_text(p.eta_seconds), 0).c_str());
    std::fflush(stream_);
  }
}

bool TerminalOperator::confirm(const procedures::Phase& phase) {
  printer_.note("[" + phase.name + "] " + *phase.prompt);
  std::cerr << "Type yes to continue: " << std::flush;
  std::string answer;
  if (!std::getline(std::cin, answer)) return false;
  return answer == "yes" || answer == "y" || answer == "YES";
}

StopOnSignals::StopOnSignals() {
  g_stop = &stop_;
  g_last_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  // No SA_RESTART: a blocking read (the operator's prompt) returns, and the run ends.
  for (std::size_t i = 0; i < kStopSignals.size(); ++i)
    sigaction(kStopSignals[i], &action, &old_[i]);
}

StopOnSignals::~StopOnSignals() {
  for (std::size_t i = 0; i < kStopSignals.size(); ++i)
    sigaction(kStopSignals[i], &old_[i], nullptr);
  g_stop = nullptr;
}

int StopOnSignals::last_signal() const { return g_last_signal; }

int StopOnSignals::exit_status() const {
  return g_last_signal ? 128 + g_last_signal : kExitInterrupted;
}

bool operator_present() { return isatty(STDIN_FILENO) != 0; }

std::string resume_command(const GlobalOptions& global, int64_t session_id, double time_scale,
                           bool yes) {
  std::string out = "rig resume " + std::to_string(session_id);
  if (global.db_explicit) out += " --db " + shell_word(global.db_path);
  if (!global.rig_profile.empty()) out += " --rig " + shell_word(global.rig_profile);
  if (!global.endpoint.empty()) out += " --endpoint " + shell_word(global.endpoint);
  if (time_scale != 1.0) out += " --time-scale " + shell_word(fixed_trimmed(time_scale));
  if (yes) out += " --yes";
  return out;
}

int finish_run(const GlobalOptions& global, int64_t session_id, const app::RunResult& result,
               const StopOnSignals& signals, const std::string& hint) {
  const procedures::RunOutcome& outcome = result.outcome;
  if (outcome.status != db::SessionStatus::kCompleted) {
    const int status = signals.exit_status();
    const std::string& why = outcome.reason;
    std::cerr << "rig: session " << session_id << " interrupted after "
              << app::counted(outcome.steps_completed, "new step") << " (" << why << ")"
              << (hint.empty() ? "" : "; continue with: " + hint) << '\n';
    if (global.json)
      print_json({{"session", session_id},
                  {"status", db::to_string(outcome.status)},
                  {"reason", why},
                  {"steps_completed", outcome.steps_completed},
                  {"resume", hint.empty() ? nlohmann::json(nullptr) : nlohmann::json(hint)},
                  {"exit", status}});
    return status;
  }
  std::cerr << "session " << session_id
            << " completed: " << app::counted(outcome.steps_total, "step") << " ("
            << outcome.steps_already_done << " from before)\n";
  if (!result.report) {
    if (global.json)
      print_json({{"session", session_id}, {"status", "completed"}, {"fit", nullptr}});
    return kExitOk;
  }
  if (global.json)
    app::write_report_json(*result.report, std::cout);
  else
    print_report_text(std::cout, *result.report);
  return kExitOk;
}

}  // namespace rig::cli

#include "run_output.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <iostream>

#include "exit_codes.h"
#include "output.h"
#include "report.h"

namespace rig::cli {

namespace {

std::string duration_text(double seconds) {
  const int s = static_cast<int>(seconds + 0.5);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%dh%02dm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(text, sizeof text, "%dm%02ds", s / 60, s % 60);
  return text;
}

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

ProgressPrinter::ProgressPrinter(std::FILE* stream)
    : stream_(stream), terminal_(isatty(fileno(stream)) != 0) {
  if (terminal_) ticker_ = std::jthread([this](std::stop_token stop) { tick(stop); });
}

ProgressPrinter::~ProgressPrinter() { finish(); }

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
  step_line_.clear();
}

void ProgressPrinter::redraw() {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - eta_at_).count();
  std::fprintf(stream_, "\r\033[K%s, ETA %s", step_line_.c_str(),
               duration_text(std::max(0.0, eta_seconds_ - elapsed)).c_str());
  std::fflush(stream_);
  line_open_ = true;
}

void ProgressPrinter::tick(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (!stop.stop_requested()) {
    wake_.wait_for(lock, stop, std::chrono::seconds(1), [] { return false; });
    if (!stop.stop_requested() && !step_line_.empty()) redraw();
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
  if (!step_state) {
    close_line();
    std::fprintf(stream_, "%s%s\n", std::string(procedures::to_string(p.state)).c_str(),
                 p.message.empty() ? "" : (": " + p.message).c_str());
    std::fflush(stream_);
    return;
  }
  const auto& a = p.attitude->attitude;
  char text[320];
  std::snprintf(text, sizeof text, "%s %d/%d %s (%.1f, %.1f, %.1f) %s%s%s", p.phase.c_str(), p.step,
                p.steps, p.attitude->label.c_str(), a.phi_deg, a.gamma_deg, a.theta_deg,
                std::string(procedures::to_string(p.state)).c_str(), p.message.empty() ? "" : ": ",
                p.message.c_str());
  std::string line = text;
  if (p.measured) {
    std::snprintf(text, sizeof text, ", at (%.2f, %.2f, %.2f)", p.measured->phi_deg,
                  p.measured->gamma_deg, p.measured->theta_deg);
    line += text;
  }
  if (p.field_nT) {
    std::snprintf(text, sizeof text, ", field (%.0f, %.0f, %.0f) nT", p.field_nT->x(),
                  p.field_nT->y(), p.field_nT->z());
    line += text;
  }
  if (terminal_ && p.warning) {  // a warning stays on the screen, not overwritten by the next
    close_line();
    std::fprintf(stream_, "%s\n", line.c_str());
    std::fflush(stream_);
  } else if (terminal_) {
    step_line_ = line;
    eta_seconds_ = p.eta_seconds;
    eta_at_ = std::chrono::steady_clock::now();
    redraw();
  } else if (p.state == RunState::kStoring || !p.message.empty() || p.warning) {
    // One line a step (and one per retry) for logs, CI and pipes.
    std::fprintf(stream_, "%s, ETA %s\n", line.c_str(), duration_text(p.eta_seconds).c_str());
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
    std::cerr << "rig: session " << session_id << " interrupted after " << outcome.steps_completed
              << " new steps (" << why << ")" << (hint.empty() ? "" : "; continue with: " + hint)
              << '\n';
    if (global.json)
      print_json({{"session", session_id},
                  {"status", db::to_string(outcome.status)},
                  {"reason", why},
                  {"steps_completed", outcome.steps_completed},
                  {"resume", hint.empty() ? nlohmann::json(nullptr) : nlohmann::json(hint)},
                  {"exit", status}});
    return status;
  }
  std::cerr << "session " << session_id << " completed: " << outcome.steps_total << " steps ("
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

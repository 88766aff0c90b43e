#include "progress.h"

#include <unistd.h>

#include <string>

namespace rig::cli {

namespace {

std::string duration_text(double seconds) {
  const int s = static_cast<int>(seconds + 0.5);
  char text[32];
  if (s >= 3600) std::snprintf(text, sizeof text, "%dh%02dm", s / 3600, (s / 60) % 60);
  else std::snprintf(text, sizeof text, "%dm%02ds", s / 60, s % 60);
  return text;
}

}  // namespace

ProgressPrinter::ProgressPrinter(std::FILE* stream)
    : stream_(stream), terminal_(isatty(fileno(stream)) != 0) {}

void ProgressPrinter::operator()(const procedures::Progress& p) {
  using procedures::RunState;
  const bool step_state = p.attitude && (p.state == RunState::kMoving ||
                                         p.state == RunState::kSettling ||
                                         p.state == RunState::kSampling ||
                                         p.state == RunState::kStoring);
  std::string line;
  if (step_state) {
    const auto& a = p.attitude->attitude;
    char text[200];
    std::snprintf(text, sizeof text, "%s %d/%d %s (%.1f, %.1f, %.1f) %s%s%s, ETA %s",
                  p.phase.c_str(), p.step, p.steps, p.attitude->label.c_str(), a.phi_deg,
                  a.gamma_deg, a.theta_deg, std::string(procedures::to_string(p.state)).c_str(),
                  p.message.empty() ? "" : ": ", p.message.c_str(),
                  duration_text(p.eta_seconds).c_str());
    line = text;
  } else {
    line = std::string(procedures::to_string(p.state)) + (p.message.empty() ? "" : ": " + p.message);
  }
  if (terminal_) {
    std::fprintf(stream_, "\r\033[K%s", line.c_str());
    line_open_ = true;
    if (!step_state || p.warning) {  // a warning stays on the screen
      std::fputc('\n', stream_);
      line_open_ = false;
    }
  } else if (!step_state || p.state == RunState::kStoring || !p.message.empty() || p.warning) {
    std::fprintf(stream_, "%s\n", line.c_str());
  }
  std::fflush(stream_);
}

}  // namespace rig::cli

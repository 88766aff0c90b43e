// Issue 26, finding 1: `rig run` on an 80-column terminal, read back from a tmux pane: the
// progress line fits (the step, the state and the ETA always), updates in place and never
// wraps. Before, it was about 130 columns and piled up in wrapped pieces.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <thread>

#include "engine_fixture.h"

namespace rig::testing {
namespace {

const std::string kRig = RIG_BINARY;
const std::string kTmux = "/usr/bin/tmux";  // Debian's (scripts/test installs it)

// A tmux server of the test's own (its socket named for this process), killed by that name.
class TmuxPane {
 public:
  TmuxPane(const std::string& command, int columns)
      : socket_("rig-console-test-" + std::to_string(getpid())) {
    const ProcessResult r =
        run_process({kTmux, "-L", socket_, "-f", "/dev/null", "new-session", "-d", "-x",
                     std::to_string(columns), "-y", "200", "-s", "run", command});
    started_ = r.status == 0;
    error_ = r.err;
  }
  ~TmuxPane() { run_process({kTmux, "-L", socket_, "kill-server"}); }
  TmuxPane(const TmuxPane&) = delete;
  TmuxPane& operator=(const TmuxPane&) = delete;

  bool started() const { return started_; }
  const std::string& error() const { return error_; }
  // The pane's lines, wrapped lines joined again (-J): a line longer than the pane wrapped.
  // The pane is tall enough (200 lines) that the run's lines never scroll out of it.
  std::vector<std::string> lines() const {
    const ProcessResult r =
        run_process({kTmux, "-L", socket_, "capture-pane", "-p", "-J", "-t", "run"});
    std::vector<std::string> out;
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);) {
      while (!line.empty() && line.back() == ' ') line.pop_back();  // -J keeps trailing blanks
      out.push_back(line);
    }
    return out;
  }

 private:
  std::string socket_;
  bool started_ = false;
  std::string error_;
};

class Console : public EngineOnSimulator {
 protected:
  static constexpr double kConsoleSpeed = 4;  // quick6 in about 6 s: several screens to read
  void SetUp() override {
    SimDevice device;
    device.speed = kConsoleSpeed;
    start_simulator({}, drivers::default_truth(), device);
  }
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(Console, TheProgressLineFitsAn80ColumnTerminalAndUpdatesInPlace) {
  const std::string command = kRig + " run " + RIG_PROCEDURES_DIR + "/quick6.toml --db " +
                              (dir_ / "run.db").string() +
                              " --endpoint 127.0.0.1:" + std::to_string(sim_->port()) +
                              " --yes --time-scale 4" + "; echo rig-exit=$?; sleep 60";
  TmuxPane pane(command, 80);
  ASSERT_TRUE(pane.started()) << pane.error();

  int screens_with_a_step = 0;
  std::vector<std::string> screen;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (bool ended = false; !ended && std::chrono::steady_clock::now() < deadline;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    screen = pane.lines();
    int progress_lines = 0;
    for (const std::string& line : screen) ended = ended || contains(line, "rig-exit=");
    for (const std::string& line : screen) {
      if (contains(line, "completed:")) break;  // the report after it is not the console's
      EXPECT_LE(line.size(), 80u) << "wrapped: " << line;
      EXPECT_FALSE(contains(line, "-0.00")) << line;  // finding 5
      if (contains(line, ", ETA ")) {
        ++progress_lines;
        EXPECT_TRUE(contains(line, "/6 ") || line.starts_with("homing")) << "the step: " << line;
      }
    }
    // One line redrawn in place, not one per event.
    EXPECT_LE(progress_lines, 1) << ::testing::PrintToString(screen);
    screens_with_a_step += progress_lines;
  }
  EXPECT_GE(screens_with_a_step, 3) << ::testing::PrintToString(screen);
  bool exited_ok = false;
  for (const std::string& line : screen) exited_ok = exited_ok || line == "rig-exit=0";
  EXPECT_TRUE(exited_ok) << ::testing::PrintToString(screen);
}

}  // namespace
}  // namespace rig::testing

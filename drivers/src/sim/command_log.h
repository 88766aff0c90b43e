// The simulator's record of what the turntable was told: the last command (Simulator::
// last_command()) and, with SimOptions::command_log, one line per command appended to a file.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>

#include "rig/drivers/profile.h"
#include "rig/drivers/simulator.h"

namespace rig::drivers::sim {

class CommandLog {
 public:
  // Throws DeviceError when `file` (not empty) cannot be opened for appending.
  explicit CommandLog(const std::filesystem::path& file);

  // `command`: what the write meant (none: an unknown code, logged as the number).
  void record(std::optional<TableCommand> command, int code, double seconds);
  const std::optional<SimCommand>& last() const noexcept { return last_; }

 private:
  std::ofstream out_;
  std::optional<SimCommand> last_;
};

}  // namespace rig::drivers::sim

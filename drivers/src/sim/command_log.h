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
  CommandLog(const CommandCodes& codes, const std::filesystem::path& file);

  void record(int code, double seconds);
  const std::optional<SimCommand>& last() const noexcept { return last_; }

 private:
  std::string name_of(int code) const;

  CommandCodes codes_;
  std::ofstream out_;
  std::optional<SimCommand> last_;
};

}  // namespace rig::drivers::sim

#include "command_log.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include "rig/drivers/errors.h"

namespace rig::drivers::sim {

CommandLog::CommandLog(const std::filesystem::path& file) {
  if (file.empty()) return;
  out_.open(file, std::ios::app);
  if (!out_) {
    throw DeviceError("sim", "command log", std::nullopt,
                      "cannot open " + file.string() + " for appending: " + std::strerror(errno));
  }
}

void CommandLog::record(std::optional<TableCommand> command, int code, double seconds) {
  const std::string name = command ? std::string(kCommandNames[static_cast<std::size_t>(*command)])
                                   : std::to_string(code);
  last_ = SimCommand{seconds, code, name};
  if (!out_.is_open()) return;
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%.3f", seconds);
  // Flushed per line: a test or a person tailing the file sees each command as it arrives, and
  // a killed simulator loses none.
  out_ << stamp << ' ' << last_->name << std::endl;
}

}  // namespace rig::drivers::sim

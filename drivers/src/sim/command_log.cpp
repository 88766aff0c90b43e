#include "command_log.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include "rig/drivers/errors.h"

namespace rig::drivers::sim {

CommandLog::CommandLog(const CommandCodes& codes, const std::filesystem::path& file)
    : codes_(codes) {
  if (file.empty()) return;
  out_.open(file, std::ios::app);
  if (!out_) {
    throw DeviceError("sim", "command log", std::nullopt,
                      "cannot open " + file.string() + " for appending: " + std::strerror(errno));
  }
}

std::string CommandLog::name_of(int code) const {
  for (const auto& [name, value] : {std::pair{"enable", codes_.enable},
                                    {"disable", codes_.disable},
                                    {"home", codes_.home},
                                    {"move", codes_.move},
                                    {"stop", codes_.stop},
                                    {"reset", codes_.reset}}) {
    if (code == value) return name;
  }
  return std::to_string(code);
}

void CommandLog::record(int code, double seconds) {
  last_ = SimCommand{seconds, code, name_of(code)};
  if (!out_.is_open()) return;
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%.3f", seconds);
  // Flushed per line: a test or a person tailing the file sees each command as it arrives, and
  // a killed simulator loses none.
  out_ << stamp << ' ' << last_->name << std::endl;
}

}  // namespace rig::drivers::sim

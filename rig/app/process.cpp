#include "process.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <optional>

namespace rig::app {

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::string process_identity() {
  return "pid " + std::to_string(getpid()) + " on " + host_name();
}

bool driven_by_live_process(const db::Store& store, int64_t session_id) {
  std::optional<std::string> last;
  for (const auto& event : store.events(session_id))
    if (event.kind == kProcessEvent) last = event.message;
  if (!last) return false;
  const std::string suffix = " on " + host_name();
  if (last->rfind("pid ", 0) != 0 || last->size() <= suffix.size() ||
      last->compare(last->size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;  // another host: we cannot tell, and the operator decides
  const pid_t pid = static_cast<pid_t>(std::stol(last->substr(4)));
  return pid != getpid() && (::kill(pid, 0) == 0 || errno == EPERM);
}

}  // namespace rig::app

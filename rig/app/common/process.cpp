#include "common/process.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace rig::app {

namespace {

// The kernel's boot id and the process's start time in ticks since boot: a pid that names the
// same process, not one the kernel handed out again after it died (or after a reboot).
std::string process_start(int64_t pid) {
  std::ifstream boot("/proc/sys/kernel/random/boot_id");
  std::string boot_id;
  std::getline(boot, boot_id);
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return {};
  // Field 2 (the command) is in brackets and may hold spaces: count from the last ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return {};
  std::istringstream rest(line.substr(close + 1));
  std::string field;
  for (int i = 3; i <= 22 && rest >> field; ++i) {
    if (i == 22) return boot_id + ":" + field;
  }
  return {};
}

bool process_alive(int64_t pid) {
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// Seconds since an ISO-8601 UTC time as the store writes it (2026-12-14T08:05:48.123Z).
double seconds_since(const std::string& iso) {
  std::tm tm{};
  std::istringstream in(iso);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return 0;  // unreadable: treated as fresh, so that nothing is taken over
  return std::difftime(std::time(nullptr), timegm(&tm));
}

}  // namespace

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::string process_identity() {
  return "pid " + std::to_string(getpid()) + " on " + host_name();
}

db::RunLease our_lease(int64_t session_id) {
  db::RunLease lease;
  lease.session_id = session_id;
  lease.host = host_name();
  lease.pid = getpid();
  lease.process_start = process_start(lease.pid);
  return lease;
}

bool lease_holder_gone(const db::RunLease& lease) {
  if (lease.host != host_name()) return false;  // another host: we cannot tell
  if (!process_alive(lease.pid)) return true;
  const std::string now = process_start(lease.pid);
  return !lease.process_start.empty() && !now.empty() && now != lease.process_start;
}

bool lease_stale(const db::RunLease& lease) {
  return seconds_since(lease.heartbeat) > static_cast<double>(kLeaseStaleAfter.count());
}

std::string holder_name(const db::RunLease& lease) {
  return "pid " + std::to_string(lease.pid) + " on " + lease.host;
}

int interrupt_abandoned_runs(db::Store& store) {
  int marked = 0;
  for (const auto& lease : store.leases()) {
    if (!lease_holder_gone(lease)) continue;
    const std::string reason = "process " + std::to_string(lease.pid) + " on " + lease.host +
                               " is gone (it died or was killed during the run)";
    if (store.interrupt_abandoned(lease.session_id, lease.pid, reason)) ++marked;
  }
  return marked;
}

}  // namespace rig::app

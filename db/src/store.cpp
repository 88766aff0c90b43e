// The calibration store over the schema of migrations.cpp: opening it, its transactions, the
// names of its statuses, times and ids. The tables each have a file: store_sessions.cpp,
// store_steps.cpp (steps, samples and the reading pairs), store_fits.cpp, store_events.cpp.
#include "rig/db/store.h"

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <random>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "rig/db/fit_json.h"
#include "rig/db/label_rule.h"
#include "rig/solver/huge_pages.h"
#include "utf8.h"
#include "write_scope.h"

namespace rig::db {
std::string_view to_string(SessionStatus status) {
  switch (status) {
    case SessionStatus::kCreated:
      return "created";
    case SessionStatus::kRunning:
      return "running";
    case SessionStatus::kCompleted:
      return "completed";
    case SessionStatus::kInterrupted:
      return "interrupted";
    case SessionStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

SessionStatus session_status_from_string(std::string_view text) {
  for (auto status : {SessionStatus::kCreated, SessionStatus::kRunning, SessionStatus::kCompleted,
                      SessionStatus::kInterrupted, SessionStatus::kFailed}) {
    if (to_string(status) == text) return status;
  }
  throw Error("unknown session status '" + std::string(text) + "'", SQLITE_CORRUPT);
}

std::string_view to_string(StepStatus status) {
  switch (status) {
    case StepStatus::kPending:
      return "pending";
    case StepStatus::kCompleted:
      return "completed";
    case StepStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

std::string utc_now_iso8601() {
  using std::chrono::system_clock;
  const auto now = std::chrono::floor<std::chrono::milliseconds>(system_clock::now());
  const auto whole = std::chrono::floor<std::chrono::seconds>(now);
  const std::time_t time = system_clock::to_time_t(whole);
  const auto millis = static_cast<int>((now - whole).count());
  std::tm utc{};
  gmtime_r(&time, &utc);
  char text[64];  // room for any int fields, which -Wformat-truncation checks
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, millis);
  return text;
}

std::string new_uuid() {
  static thread_local std::mt19937_64 bits{std::random_device{}()};
  const uint64_t high = (bits() & ~0xf000ULL) | 0x4000ULL;                        // version 4
  const uint64_t low = (bits() & 0x3fffffffffffffffULL) | 0x8000000000000000ULL;  // variant 1
  char text[40];
  std::snprintf(text, sizeof text, "%08llx-%04llx-%04llx-%04llx-%012llx",
                static_cast<unsigned long long>(high >> 32),
                static_cast<unsigned long long>((high >> 16) & 0xffff),
                static_cast<unsigned long long>(high & 0xffff),
                static_cast<unsigned long long>(low >> 48),
                static_cast<unsigned long long>(low & 0xffffffffffffULL));
  return text;
}

bool is_uuid(std::string_view text) {
  if (text.size() != 36) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (dash != (text[i] == '-')) return false;
    if (!dash && !std::isxdigit(static_cast<unsigned char>(text[i]))) return false;
  }
  return true;
}

Store::Store(const std::filesystem::path& path, Database::Mode mode) : db_(path, mode) {}

bool Store::in_transaction() const { return db_.in_transaction(); }

void Store::require_session(int64_t id) const {
  auto query_use = db_.cached("SELECT 1 FROM sessions WHERE id = ?");
  Statement& query = *query_use;
  query.bind(1, id);
  if (!query.step()) {
    throw NotFound("no session " + std::to_string(id) + " in " + db_.path().string());
  }
}

}  // namespace rig::db

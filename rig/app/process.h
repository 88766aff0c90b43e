// Which process drives a session, so that `rig resume` can tell a dead run from a live one.
// Private to rig/app.
#pragma once

#include <cstdint>
#include <string>

#include "rig/db/store.h"

namespace rig::app {

inline constexpr const char* kProcessEvent = "process";

std::string host_name();
std::string process_identity();  // "pid N on HOST"
// True when the session's last driving process runs on this host and is still alive.
bool driven_by_live_process(const db::Store& store, int64_t session_id);

}  // namespace rig::app

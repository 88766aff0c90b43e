// Which process drives a session (the run lease of db::Store), so that two processes never
// drive one session and a session left `running` by a dead process is found and marked
// interrupted. Private to rig/app.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "rig/db/store.h"

namespace rig::app {

inline constexpr const char* kProcessEvent = "process";
// A lease of another host whose heartbeat is older than this may be taken over with --force
// (this host's leases are judged by their pid, never by time).
inline constexpr std::chrono::seconds kLeaseStaleAfter{120};
// How often a run refreshes its lease's heartbeat (at most).
inline constexpr std::chrono::seconds kLeaseHeartbeat{5};

std::string host_name();
std::string process_identity();  // "pid N on HOST"

// This process's lease on `session_id` (times left to the store).
db::RunLease our_lease(int64_t session_id);
// The holder ran on this host and that process is gone (or its pid was reused).
bool lease_holder_gone(const db::RunLease& lease);
// The holder's heartbeat is older than kLeaseStaleAfter.
bool lease_stale(const db::RunLease& lease);
// "pid N on HOST"
std::string holder_name(const db::RunLease& lease);

// Marks every session left running by a process that is gone as interrupted ("process N on
// HOST is gone"). Returns how many. Needs a store opened for writing.
int interrupt_abandoned_runs(db::Store& store);

}  // namespace rig::app

// `rig push` (issue 16): a rig's finished sessions copied into the lab's central store.
//
// A session is found centrally by its UUID. A push adds what the central store does not have
// yet and never changes what it holds: the session's own fields (status, counts, times) follow
// the rig, steps and samples are added by their (phase, label), reading blocks when there are
// none, fits and events by their id on the rig, tags made on the rig since the last push by
// name. So a session that grew on the rig (resumed, refitted) is updated, and what reviewers
// did centrally (a fit made or accepted there, a tag added or removed, a note) stays. A fit accepted on the rig is accepted centrally only when the
// central session has no accepted fit; else it arrives as a candidate and the result says so.
// Each session is one transaction on the central store, under a lock on its UUID: a push that
// is killed leaves the central store as it was for that session, and two rigs (or two pushes of
// one session) never collide. The SHA-256 of the session's content on the rig is kept
// centrally; a push of unchanged content is a no-op.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rig/db/store.h"

namespace rig::db {

// Where the sessions come from, as the central store records it.
struct PushOrigin {
  std::string host{};  // the rig's host name
  std::string path{};  // its database file, absolute
};

enum class PushOutcome { kAdded, kUpdated, kUnchanged };
std::string_view to_string(PushOutcome outcome);

struct PushResult {
  std::string uuid{};
  int64_t local_id = 0;
  int64_t central_id = 0;
  PushOutcome outcome = PushOutcome::kUnchanged;
  std::string content_sha256{};
  int64_t rows = 0;                  // rows written centrally
  std::vector<std::string> notes{};  // e.g. an accept on the rig that the central store kept out
};

// Sessions a push takes: finished ones (completed, interrupted, failed). A session still
// created or running is refused by push_session (std::invalid_argument).
bool pushable(const SessionRecord& session);

// A session of the rig's file as a push copies it, read in one read transaction (held until
// the push is done) so that a run writing meanwhile is seen whole. Reading it before the
// central store's connection is up lets the two overlap. Throws NotFound for an unknown
// session, std::invalid_argument for one that is not pushable or a store that is no SQLite file.
class PushSource {
 public:
  PushSource(Store& local, int64_t local_id);
  ~PushSource();
  PushSource(const PushSource&) = delete;
  PushSource& operator=(const PushSource&) = delete;

 private:
  struct Read;
  std::unique_ptr<Read> read_;
  friend PushResult push_session(PushSource& source, Store& central, const PushOrigin& origin);
};

// Copies the session into the PostgreSQL store `central`. Throws std::invalid_argument for a
// central store that is not PostgreSQL, and db::Error for the server's failures (nothing of the
// session is written then).
PushResult push_session(PushSource& source, Store& central, const PushOrigin& origin);
// The same for session `local_id` of `local`, read first.
PushResult push_session(Store& local, int64_t local_id, Store& central, const PushOrigin& origin);

// The SHA-256 (hex) of what a push copies of the session: its fields, steps, samples, reading
// blocks, fits, events and tags, as stored on the rig.
std::string session_content_sha256(Store& local, int64_t local_id);

}  // namespace rig::db

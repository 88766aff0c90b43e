// rig serve: the web front end over rig::app (DESIGN.md, "rig/web"). It parses requests, calls
// the same rig::app functions as the command line and renders what they return: the JSON
// objects of `--json` under /api/, and pages built from the same models (the HTML report's
// sections inline). It computes nothing of its own.
//
// Security (issue 14): it binds 127.0.0.1 unless told otherwise; it is read-only unless
// `allow_edit`, and then writes only by POST with the server's CSRF token and an Origin that
// is this server; every request must name this server in its Host (a page of another site
// that resolves its name to us, DNS rebinding, is refused). Request sizes are bounded, a
// request has a deadline, and connections are capped (issue 24). No file is served from
// disk.
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace rig::web {

// One heavy request per core (at least 1): each keeps a core busy, and more at once would only
// share the cores and add their memory.
std::size_t default_max_heavy_requests();

struct ServeOptions {
  std::filesystem::path db_path;  // opened per request: read-only, or for writing
  std::string bind_address = "127.0.0.1";
  int port = 0;                  // 0: a free one, chosen when the server binds
  bool allow_edit = false;       // tags, notes, sensor serials, deletions
  std::string software_version;  // shown on the pages and in the report
  // A request's body, a form's or any other (README: 64 KiB); beyond it 413.
  std::size_t max_body_bytes = 64 * 1024;
  // Reading a whole request, its headers and body, however the bytes trickle in: a client
  // slower than this is answered 400 and dropped.
  std::chrono::seconds request_timeout{10};
  std::chrono::seconds write_timeout{5};  // each write of a response
  // A connection waits this long for its (first or next) request, and serves this many.
  std::chrono::seconds keep_alive_timeout{5};
  std::size_t keep_alive_requests = 100;
  // Connections open at once, in all and per client address; beyond them 503.
  std::size_t max_connections = 128;
  std::size_t max_connections_per_client = 32;
  // Requests that read per-reading data (reports, a session page with its report, comparisons)
  // at once; beyond them 503 with Retry-After. Light requests are not counted (issue 25).
  std::size_t max_heavy_requests = default_max_heavy_requests();
};

// Thrown when the address cannot be bound (in use, not ours): a runtime failure.
class BindError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Server {
 public:
  // Binds at once (so that port() is known before run()); throws BindError.
  explicit Server(ServeOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;
  const std::string& bind_address() const;
  // "http://127.0.0.1:PORT", what the ready line prints.
  std::string url() const;
  // Serves until stop(); returns when the last request is done.
  void run();
  // From any thread (not from a signal handler): run() returns soon after.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rig::web

// rig serve: the web front end over rig::app (DESIGN.md, "rig/web"). It parses requests, calls
// the same rig::app functions as the command line and renders what they return: the JSON
// objects of `--json` under /api/, and pages built from the same models (the HTML report's
// sections inline). It computes nothing of its own.
//
// Security (issue 14): it binds 127.0.0.1 unless told otherwise; it is read-only unless
// `allow_edit`, and then writes only by POST with the server's CSRF token and an Origin that
// is this server; every request must name this server in its Host (a page of another site
// that resolves its name to us, DNS rebinding, is refused). Request sizes are bounded and a
// slow client times out. No file is served from disk.
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace rig::web {

struct ServeOptions {
  std::filesystem::path db_path;  // opened per request: read-only, or for writing
  std::string bind_address = "127.0.0.1";
  int port = 0;                  // 0: a free one, chosen when the server binds
  bool allow_edit = false;       // tags, notes, sensor serials, deletions
  std::string software_version;  // shown on the pages and in the report
  std::size_t max_body_bytes = 64 * 1024;
  std::chrono::seconds read_timeout{5};  // a client slower than this is dropped
  std::chrono::seconds write_timeout{5};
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

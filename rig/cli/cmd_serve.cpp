// rig serve [--port N] [--bind ADDR] [--allow-edit] [connection limits]: the web front end
// (rig::web) on 127.0.0.1. Prints `listening http://HOST:PORT` when it accepts connections; SIGINT
// or SIGTERM stops it after the requests in flight, within a second (exit 0, as `rig sim`: a
// server's end).
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "command.h"
#include "exit_codes.h"
#include "rig/app/common/store_access.h"
#include "rig/web/server.h"
#include "version.h"

namespace rig::cli {

namespace {

struct ServeArgs {
  int port = 8080;
  std::string bind = "127.0.0.1";
  bool allow_edit = false;
  web::ServeOptions limits;  // the connection limits; defaults from rig::web
};

// How long a stop waits for the requests in flight: SIGTERM is answered within a second.
constexpr std::chrono::milliseconds kStopGrace{900};

int g_stop_pipe[2] = {-1, -1};  // the signal handler's one write goes here

void on_stop_signal(int signal) {
  const unsigned char byte = static_cast<unsigned char>(signal);
  [[maybe_unused]] const auto written = write(g_stop_pipe[1], &byte, 1);  // async-signal-safe
}

bool is_loopback(const std::string& address) {
  return address == "127.0.0.1" || address == "::1" || address == "localhost";
}

int run_serve(const GlobalOptions& global, const ServeArgs& args) {
  // The database must be there and readable now, not at the first request.
  { const db::Store check = app::open_store(global.db_path, app::StoreAccess::kRead); }
  web::ServeOptions options = args.limits;
  options.db_path = global.db_path;
  options.bind_address = args.bind;
  options.port = args.port;
  options.allow_edit = args.allow_edit;
  options.software_version = kVersion;
  web::Server server(options);
  if (!is_loopback(args.bind))
    std::cerr << "rig serve: WARNING: listening on " << args.bind
              << ", not on 127.0.0.1: whoever can reach that address can read every session"
              << (args.allow_edit ? ", and change or delete them" : "") << '\n';

  if (pipe2(g_stop_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // The stop is asked of the server from a thread, not from the handler: httplib's stop()
  // is not async-signal-safe. The same pipe wakes the thread when the server ends otherwise.
  // A request whose work checks no stop token (a report's JSON at 10^6 readings is built in
  // one piece, seconds long) must not hold the stop: after kStopGrace the process ends without
  // it. Nothing is lost: such work only reads, and SQLite's WAL is safe at any instant.
  std::mutex mutex;
  std::condition_variable ended_changed;
  bool ended = false;
  std::thread watcher([&] {
    unsigned char byte = 0;
    while (read(g_stop_pipe[0], &byte, 1) < 0 && errno == EINTR) {
    }
    server.stop();
    std::unique_lock lock(mutex);
    if (!ended_changed.wait_for(lock, kStopGrace, [&ended] { return ended; })) {
      std::cerr << "rig serve: stopped, without the requests still running after "
                << kStopGrace.count() << " ms\n";
      std::_Exit(kExitOk);
    }
  });

  // The ready line tests wait for: one line, flushed.
  std::cout << "listening " << server.url() << std::endl;
  server.run();
  {
    const std::lock_guard lock(mutex);
    ended = true;
  }
  ended_changed.notify_all();
  on_stop_signal(0);  // wakes the watcher if no signal did
  watcher.join();
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  close(g_stop_pipe[0]);
  close(g_stop_pipe[1]);
  std::cerr << "rig serve: stopped\n";
  return kExitOk;
}

}  // namespace

void register_serve(Commands& commands) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* cmd =
      add_command(commands, "serve", "Web pages and a JSON API over the database, on 127.0.0.1");
  cmd->add_option("--port", args->port, "TCP port; 0 picks a free one")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--bind", args->bind,
                  "Address to listen on (default 127.0.0.1; another one is warned about)")
      ->capture_default_str();
  cmd->add_flag("--allow-edit", args->allow_edit,
                "Allow tags, notes, serial corrections and deletions from the pages (POST with a "
                "CSRF token, same origin only)");
  web::ServeOptions& limits = args->limits;
  const auto seconds = [cmd](const std::string& name, std::chrono::seconds& value,
                             const std::string& help) {
    cmd->add_option_function<int>(
           name, [&value](int s) { value = std::chrono::seconds(s); }, help)
        ->default_str(std::to_string(value.count()))
        ->check(CLI::Range(1, 3600));
  };
  seconds("--request-timeout", limits.request_timeout,
          "Seconds to read a whole request, headers and body; a slower client is dropped");
  seconds("--keep-alive-timeout", limits.keep_alive_timeout,
          "Seconds a connection may wait idle for its next request");
  cmd->add_option("--keep-alive-requests", limits.keep_alive_requests,
                  "Requests served on one connection before it is closed")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--max-connections", limits.max_connections,
                  "Connections open at once; beyond them 503")
      ->capture_default_str()
      ->check(CLI::Range(1, 900));
  cmd->add_option("--max-connections-per-client", limits.max_connections_per_client,
                  "Connections open at once from one client address; beyond them 503")
      ->capture_default_str()
      ->check(CLI::Range(1, 900));
  cmd->add_option("--max-heavy-requests", limits.max_heavy_requests,
                  "Reports, session pages and comparisons computed at once (default: the cores); "
                  "beyond them 503 with Retry-After")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_serve(commands.global, *args); };
  });
}

}  // namespace rig::cli

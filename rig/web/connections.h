// How rig serve holds its connections (private to rig/web): so that slow, idle or many clients
// cannot starve it (issue 24, finding 2).
//
// cpp-httplib's own model gives each connection one of a fixed pool of threads (8 here) for its
// whole life, and bounds each read (not a request) by its read timeout: 8 clients sending a
// byte every 2 s, or 8 idle keep-alive connections, held every thread. So HttpServer keeps
// httplib's parser and routing but owns the connection:
//   - a thread for every admitted connection (ConnectionPool grows to the cap, never beyond):
//     one that is slow costs a thread, not the others' turn;
//   - at most `max_connections` in all and `max_connections_per_client` per client address;
//     beyond them a connection is answered 503 (the pre-routing handler sees over_capacity())
//     after a short read, and closed unanswered if too many are being refused at once;
//   - a deadline for reading a whole request, headers and body (DeadlineStream), not per read;
//   - keep-alive: at most `keep_alive_requests` per connection, and `keep_alive_timeout` of
//     idleness before (and between) them; an idle connection then closes, freeing its place.
// Why a stream of our own rather than a watchdog closing slow sockets: httplib reads through
// its Stream interface and lets a server subclass run process_request() on any Stream, so the
// deadline is one poll() bound where the bytes are read, with no second thread racing the
// worker for the socket.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "http.h"
#include "rig/web/server.h"

namespace rig::web {

// httplib's TaskQueue as a pool that starts a thread whenever every thread is busy, up to
// `max_threads` (then jobs wait). Threads are kept until shutdown().
class ConnectionPool final : public httplib::TaskQueue {
 public:
  explicit ConnectionPool(std::size_t max_threads) : max_threads_(max_threads) {}
  ~ConnectionPool() override;
  void enqueue(std::function<void()> fn) override;
  void shutdown() override;

 private:
  void work();

  const std::size_t max_threads_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  std::size_t idle_ = 0;
  bool shutdown_ = false;
};

// The connections open now, per client address and in all.
class Admissions {
 public:
  enum class Verdict { kServe, kRefuse, kDrop };
  // A connection's place, given back when it is destroyed.
  class Ticket {
   public:
    Ticket(Admissions& owner, std::string address, Verdict verdict)
        : owner_(owner), address_(std::move(address)), verdict_(verdict) {}
    ~Ticket() { owner_.release(address_, verdict_); }
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    Verdict verdict() const { return verdict_; }

   private:
    Admissions& owner_;
    std::string address_;
    Verdict verdict_;
  };

  Admissions(std::size_t max_total, std::size_t max_per_client)
      : max_total_(max_total), max_per_client_(max_per_client) {}
  Ticket admit(const std::string& address);

  // Connections being answered 503 at once; beyond them others are closed unanswered, so that
  // a flood costs at most this many threads besides the admitted ones.
  static constexpr std::size_t kMaxRefusing = 16;

 private:
  void release(const std::string& address, Verdict verdict);

  const std::size_t max_total_, max_per_client_;
  std::mutex mutex_;
  std::map<std::string, std::size_t> per_client_;
  std::size_t total_ = 0, refusing_ = 0;
};

class HttpServer : public httplib::Server {
 public:
  explicit HttpServer(const ServeOptions& options);
  // httplib closes its listening socket when its listen loop is stopped; one bound and never
  // run (a server stopped before it ran) would keep it open, and the port taken, until exit.
  ~HttpServer() override;

  // After binding: a listen backlog of max_connections instead of httplib's 5, so that a burst
  // of connections is not dropped by the kernel (each dropped SYN costs its client 1 s, 3 s...)
  // before the server can answer or refuse it.
  void widen_backlog();

  // True for a request of a connection beyond a cap: it is to be answered 503.
  static bool over_capacity(const httplib::Request& req);
  // The socket of the connection whose request this thread is serving (httplib runs a route's
  // handler on its connection's thread), INVALID_SOCKET outside one: what a heavy request
  // watches for its client hanging up (heavy.h).
  static socket_t client_socket();

 private:
  bool process_and_close_socket(socket_t sock) override;
  // Waits until a request starts (its first byte) for at most `idle`; false when none came,
  // the client closed or the server is stopping.
  bool wait_for_request(socket_t sock, bool buffered, std::chrono::milliseconds idle) const;

  const ServeOptions& options_;
  Admissions admissions_;
};

}  // namespace rig::web

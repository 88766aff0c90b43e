#include "connections.h"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <tuple>

namespace rig::web {

namespace {

using Clock = std::chrono::steady_clock;

// A refused connection gets this long to send its request line (to learn whether it asked
// the API, and so answers JSON), then it is closed.
constexpr std::chrono::milliseconds kRefusalTime{1000};
// How often a connection waiting for its next request looks whether the server is stopping.
constexpr std::chrono::milliseconds kStopCheck{100};
// The request header that marks a connection beyond a cap; set only by the server (any the
// client sent is removed first).
constexpr const char* kOverCapacity = "X-Rig-Over-Capacity";

thread_local socket_t t_client_socket = INVALID_SOCKET;

// poll() for `events` for at most `timeout`, retried after a signal.
bool poll_for(socket_t sock, short events, std::chrono::milliseconds timeout) {
  pollfd p{sock, events, 0};
  const auto until = Clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
    const int n = poll(&p, 1, static_cast<int>(std::max<int64_t>(0, left.count())));
    if (n >= 0 || errno != EINTR) return n > 0;
  }
}

std::pair<std::string, int> numeric_name(const sockaddr_storage& address, socklen_t length) {
  std::array<char, NI_MAXHOST> host{};
  std::array<char, NI_MAXSERV> port{};
  if (getnameinfo(reinterpret_cast<const sockaddr*>(&address), length, host.data(), host.size(),
                  port.data(), port.size(), NI_NUMERICHOST | NI_NUMERICSERV) != 0)
    return {"", 0};
  return {host.data(), std::atoi(port.data())};
}

std::pair<std::string, int> peer_of(socket_t sock) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (getpeername(sock, reinterpret_cast<sockaddr*>(&address), &length) != 0) return {"", 0};
  return numeric_name(address, length);
}

std::pair<std::string, int> local_of(socket_t sock) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (getsockname(sock, reinterpret_cast<sockaddr*>(&address), &length) != 0) return {"", 0};
  return numeric_name(address, length);
}

// httplib's Stream over a connected socket, where every read of a request ends at one
// deadline for the whole request (set by start_request), however the bytes trickle in, and
// every write waits at most the write timeout. Buffered, as httplib's own SocketStream, but
// kept for the connection's life, so that bytes of a next (pipelined) request are not lost.
class DeadlineStream final : public httplib::Stream {
 public:
  DeadlineStream(socket_t sock, std::pair<std::string, int> peer,
                 std::chrono::milliseconds write_timeout)
      : sock_(sock), peer_(std::move(peer)), write_timeout_(write_timeout) {}

  void start_request(std::chrono::milliseconds deadline) { deadline_ = Clock::now() + deadline; }
  bool buffered() const { return offset_ < size_; }
  // The last request's deadline passed before it was read: the connection is to be closed.
  bool expired() const { return expired_; }

  bool is_readable() const override {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline_ - Clock::now());
    if (left.count() > 0 && poll_for(sock_, POLLIN, left)) return true;
    expired_ = true;  // nothing came before the deadline (or the socket failed): close it
    return false;
  }
  bool is_writable() const override { return poll_for(sock_, POLLOUT, write_timeout_); }

  ssize_t read(char* ptr, size_t size) override {
    if (!buffered()) {
      if (!is_readable()) return -1;
      const ssize_t n = recv(sock_, buffer_.data(), buffer_.size(), 0);
      if (n <= 0) return n;
      offset_ = 0;
      size_ = static_cast<std::size_t>(n);
    }
    const std::size_t n = std::min(size, size_ - offset_);
    std::memcpy(ptr, buffer_.data() + offset_, n);
    offset_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    return send(sock_, ptr, size, MSG_NOSIGNAL);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    std::tie(ip, port) = peer_;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    std::tie(ip, port) = local_of(sock_);
  }
  socket_t socket() const override { return sock_; }

 private:
  socket_t sock_;
  std::pair<std::string, int> peer_;
  std::chrono::milliseconds write_timeout_;
  Clock::time_point deadline_ = Clock::now();
  mutable bool expired_ = false;
  std::array<char, 4096> buffer_{};
  std::size_t offset_ = 0, size_ = 0;
};

// Shuts the connection down and closes it when the connection's work ends, however it ends,
// and is the thread's client_socket() until then.
class SocketCloser {
 public:
  explicit SocketCloser(socket_t sock) : sock_(sock) { t_client_socket = sock; }
  ~SocketCloser() {
    t_client_socket = INVALID_SOCKET;
    shutdown(sock_, SHUT_RDWR);
    close(sock_);
  }
  SocketCloser(const SocketCloser&) = delete;
  SocketCloser& operator=(const SocketCloser&) = delete;

 private:
  socket_t sock_;
};

}  // namespace

ConnectionPool::~ConnectionPool() { shutdown(); }

void ConnectionPool::enqueue(std::function<void()> fn) {
  std::lock_guard lock(mutex_);
  jobs_.push_back(std::move(fn));
  if (jobs_.size() > idle_ && threads_.size() < max_threads_)
    threads_.emplace_back([this] { work(); });
  ready_.notify_one();
}

void ConnectionPool::shutdown() {
  {
    std::lock_guard lock(mutex_);
    shutdown_ = true;
  }
  ready_.notify_all();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
}

void ConnectionPool::work() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      ++idle_;
      ready_.wait(lock, [this] { return !jobs_.empty() || shutdown_; });
      --idle_;
      if (jobs_.empty()) return;  // shut down, and nothing left to do
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    job();
  }
}

Admissions::Ticket Admissions::admit(const std::string& address) {
  std::lock_guard lock(mutex_);
  std::size_t& mine = per_client_[address];
  Verdict verdict = Verdict::kServe;
  if (total_ >= max_total_ || mine >= max_per_client_)
    verdict = refusing_ < kMaxRefusing ? Verdict::kRefuse : Verdict::kDrop;
  if (verdict == Verdict::kServe) {
    ++mine;
    ++total_;
  } else {
    if (verdict == Verdict::kRefuse) ++refusing_;
    if (mine == 0) per_client_.erase(address);
  }
  return Ticket(*this, address, verdict);
}

void Admissions::release(const std::string& address, Verdict verdict) {
  std::lock_guard lock(mutex_);
  if (verdict == Verdict::kRefuse) --refusing_;
  if (verdict != Verdict::kServe) return;
  --total_;
  if (--per_client_[address] == 0) per_client_.erase(address);
}

HttpServer::HttpServer(const ServeOptions& options)
    : options_(options), admissions_(options.max_connections, options.max_connections_per_client) {
  // A thread for each admitted connection and each being refused, and a few for those being
  // closed unanswered: no admitted connection ever waits for a thread.
  // httplib owns the queue (a unique_ptr in its listen loop), hence the new.
  new_task_queue = [this] {
    return new ConnectionPool(options_.max_connections + Admissions::kMaxRefusing + 4);
  };
}

HttpServer::~HttpServer() {
  const socket_t sock = svr_sock_.exchange(INVALID_SOCKET);
  if (sock != INVALID_SOCKET) close(sock);
}

void HttpServer::widen_backlog() {
  const auto backlog =
      std::min<std::size_t>(options_.max_connections + Admissions::kMaxRefusing, SOMAXCONN);
  if (svr_sock_ != INVALID_SOCKET) ::listen(svr_sock_, static_cast<int>(backlog));  // resizes it
}

bool HttpServer::over_capacity(const httplib::Request& req) {
  return req.has_header(kOverCapacity);
}

socket_t HttpServer::client_socket() { return t_client_socket; }

bool HttpServer::wait_for_request(socket_t sock, bool buffered,
                                  std::chrono::milliseconds idle) const {
  if (buffered) return true;
  const auto until = Clock::now() + idle;
  while (svr_sock_ != INVALID_SOCKET) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
    if (left.count() <= 0) return false;
    if (poll_for(sock, POLLIN, std::min(left, kStopCheck))) return true;
  }
  return false;
}

bool HttpServer::process_and_close_socket(socket_t sock) {
  const SocketCloser closer(sock);
  auto peer = peer_of(sock);
  const Admissions::Ticket ticket = admissions_.admit(peer.first);
  if (ticket.verdict() == Admissions::Verdict::kDrop) return false;
  const bool refuse = ticket.verdict() == Admissions::Verdict::kRefuse;
  using std::chrono::milliseconds;
  const milliseconds idle = refuse ? kRefusalTime : milliseconds(options_.keep_alive_timeout);
  const milliseconds deadline = refuse ? kRefusalTime : milliseconds(options_.request_timeout);
  const std::size_t requests = refuse ? 1 : std::max<std::size_t>(1, options_.keep_alive_requests);
  DeadlineStream stream(sock, std::move(peer), options_.write_timeout);
  const auto mark = [refuse](httplib::Request& req) {
    req.headers.erase(kOverCapacity);
    if (refuse) req.set_header(kOverCapacity, "1");
  };
  bool ok = false;
  for (std::size_t served = 0; served < requests; ++served) {
    if (!wait_for_request(sock, stream.buffered(), idle)) break;
    stream.start_request(deadline);
    bool closed = false;
    ok = process_request(stream, served + 1 == requests, closed, mark);
    if (!ok || closed || stream.expired()) break;
  }
  return ok;
}

}  // namespace rig::web

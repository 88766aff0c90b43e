#include "heavy.h"

#include <malloc.h>
#include <poll.h>
#include <sys/eventfd.h>

#include <cerrno>
#include <cstdint>
#include <stdexcept>

#include "connections.h"
#include "routes.h"

namespace rig::web {

namespace {

// How long a heavy request waits for a place before it is refused, and what it is then told
// to wait: about what one takes at 10^5 readings.
constexpr std::chrono::milliseconds kQueueWait{1000};
constexpr const char* kRetryAfterSeconds = "2";

}  // namespace

HeavyRequests::Slot::Slot(HeavyRequests& owner, int client)
    : owner_(owner), done_(eventfd(0, EFD_CLOEXEC)) {
  if (!done_) throw std::runtime_error("eventfd failed: cannot watch a heavy request's client");
  watcher_ = std::thread([this, client] { watch(client); });
}

HeavyRequests::Slot::~Slot() {
  const uint64_t one = 1;
  [[maybe_unused]] const auto written = write(done_.get(), &one, sizeof one);
  watcher_.join();
  owner_.leave(this);
  malloc_trim(0);
}

void HeavyRequests::Slot::watch(int client) {
  // POLLRDHUP: the client closed its end (FIN); POLLHUP and POLLERR (a reset) come unasked.
  // Bytes of a next, pipelined request (POLLIN) are not a hang-up: they are not asked for.
  pollfd fds[2] = {{done_.get(), POLLIN, 0}, {client, POLLRDHUP, 0}};
  for (;;) {
    const int n = poll(fds, client >= 0 ? 2 : 1, -1);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 || fds[0].revents != 0) return;
    if (fds[1].revents & (POLLRDHUP | POLLHUP | POLLERR)) {
      source_.request_stop();
      return;
    }
  }
}

std::unique_ptr<HeavyRequests::Slot> HeavyRequests::enter(int client,
                                                          std::chrono::milliseconds wait) {
  std::unique_lock lock(mutex_);
  if (!left_.wait_for(lock, wait,
                      [this] { return running_.size() < cap_ || stopping_.stop_requested(); }))
    return nullptr;
  auto slot = std::make_unique<Slot>(*this, client);
  running_.insert(slot.get());
  if (stopping_.stop_requested()) slot->source_.request_stop();
  return slot;
}

void HeavyRequests::stop_all() {
  std::lock_guard lock(mutex_);
  stopping_.request_stop();
  for (Slot* slot : running_) slot->source_.request_stop();
  left_.notify_all();
}

void HeavyRequests::leave(Slot* slot) {
  std::lock_guard lock(mutex_);
  running_.erase(slot);
  left_.notify_one();
}

std::shared_ptr<HeavyRequests::Slot> enter_heavy(const Context& context,
                                                 const httplib::Request& req,
                                                 httplib::Response& res) {
  std::shared_ptr<HeavyRequests::Slot> slot =
      context.heavy->enter(HttpServer::client_socket(), kQueueWait);
  if (!slot) {
    res.set_header("Retry-After", kRetryAfterSeconds);
    send_error(req, res, 503,
               "the server is busy with " + std::to_string(context.options.max_heavy_requests) +
                   " reports or comparisons already (rig serve --max-heavy-requests): try "
                   "again in a few seconds");
  }
  return slot;
}

httplib::Server::Handler heavy_route(const Context& context, HeavyHandler fn) {
  return [&context, fn = std::move(fn)](const httplib::Request& req, httplib::Response& res) {
    const auto slot = enter_heavy(context, req, res);
    if (slot) fn(req, res, slot->token());
  };
}

}  // namespace rig::web

// The requests that read per-reading data (private to rig/web; issue 25): a report, a session
// page with its report inline, a comparison. One of them at 10^6 readings takes seconds of a
// core and hundreds of MB, so that a few abandoned ones took the lab's server down. Here:
//   - at most `cap` run at once; one beyond it waits up to a second for a place (a page of a
//     small session takes milliseconds: fifty reviewers at once must not be refused for it),
//     then the route answers 503 with Retry-After (the light requests, the sessions list,
//     assets, live status, never come here);
//   - each has a std::stop_source, asked to stop when its client hangs up (a watcher thread
//     polls the connection's socket for the peer's FIN or RST: the handler itself is busy in
//     rig::app and reads nothing) or when the server stops; rig::app's long loops check the
//     token between blocks of readings and throw app::Cancelled;
//   - when one ends, the memory it freed goes back to the system (malloc_trim): glibc keeps it
//     otherwise in the arena of the thread that freed it, and the server grew by a report's
//     peak for every thread that had served one.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <set>
#include <stop_token>
#include <thread>

#include "rig/drivers/unique_fd.h"

namespace rig::web {

class HeavyRequests {
 public:
  explicit HeavyRequests(std::size_t cap) : cap_(cap) {}

  // A heavy request's place under the cap, for as long as it runs.
  class Slot {
   public:
    // Watches `client` (a connected socket, or -1 for none) for the peer hanging up.
    Slot(HeavyRequests& owner, int client);
    ~Slot();
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;

    std::stop_token token() const { return source_.get_token(); }

   private:
    friend class HeavyRequests;
    void watch(int client);

    HeavyRequests& owner_;
    std::stop_source source_;
    drivers::detail::UniqueFd done_;  // an eventfd: written when the request ends
    std::thread watcher_;
  };

  // A slot, or nullptr when `cap` heavy requests ran for all of `wait`.
  std::unique_ptr<Slot> enter(int client, std::chrono::milliseconds wait);
  // Asks every heavy request in flight to stop, and every later one at once: the server stops.
  void stop_all();
  // Requested by stop_all(): for other waits that must not hold the server's end (live.cpp).
  std::stop_token server_stopping() const { return stopping_.get_token(); }

 private:
  void leave(Slot* slot);

  const std::size_t cap_;
  std::mutex mutex_;
  std::condition_variable left_;  // a slot was given back, or the server stops
  std::set<Slot*> running_;
  std::stop_source stopping_;
};

}  // namespace rig::web

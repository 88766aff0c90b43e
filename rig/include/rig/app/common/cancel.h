#pragma once
// Work a front end may abandon: a web client that went away, a server told to stop, an
// operator's Ctrl-C. Long per-reading work (a report, a JSON stream, a fit of a large session)
// takes a std::stop_token and checks it between blocks of readings; when a stop was asked
// for, it throws Cancelled, which unwinds through the RAII handles like any other error and
// which a front end answers without logging it as a fault.
#include <stdexcept>
#include <stop_token>

namespace rig::app {

struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("cancelled: the work was abandoned before it finished") {}
};

inline void throw_if_cancelled(const std::stop_token& stop) {
  if (stop.stop_requested()) throw Cancelled();
}

}  // namespace rig::app

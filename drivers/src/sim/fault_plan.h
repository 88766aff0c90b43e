// Which injected faults hit a given request, and when the fault/e-stop triggers fire.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rig/drivers/simulator.h"

namespace rig::drivers {
// Kinds that fire once (at a request count or a simulated time) rather than hit requests.
bool fires_once(FaultSpec::Kind kind);
}  // namespace rig::drivers

namespace rig::drivers::sim {

class FaultPlan {
 public:
  struct Action {
    std::chrono::milliseconds delay{0};
    bool drop = false;
    bool exception = false;
    bool close = false;
    bool raise_fault = false;
    bool raise_estop = false;
    std::optional<std::size_t> stuck_axis;
    std::optional<std::size_t> short_axis;
    // kNoise and kSilence, by the magnetometer's name (empty: the first).
    std::vector<std::pair<std::string, double>> slot_noise;
    std::vector<std::string> silenced;
    bool ignore_pulses = false;
  };

  // Arms `fault` relative to `requests_so_far` and the simulated time `now_s`.
  void add(const FaultSpec& fault, std::uint64_t requests_so_far, double now_s);
  // What to do with request number `request` (1-based) arriving at simulated time `now_s`.
  Action on_request(std::uint64_t request, double now_s);

 private:
  struct Armed {
    FaultSpec spec;
    std::uint64_t first;  // first request hit
    std::optional<double> at_s;
    bool fired = false;
  };
  std::vector<Armed> armed_;
};

}  // namespace rig::drivers::sim

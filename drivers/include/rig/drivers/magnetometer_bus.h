// The magnetometers of a batch read together (issue 29, "sensors that share a bus"): slots on one
// connection and unit id (several sensors behind one multiplexer board, say) share one link, and
// each tick reads all of them with one read_many(): one Modbus request where their registers are
// contiguous (or a few addresses apart), else one request per run of registers, in turn. Slots on
// other unit ids or connections, and serial-line instruments, are read in turn after them.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "rig/drivers/devices.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/profile.h"

namespace rig::drivers {

class MagnetometerBus {
 public:
  // The magnetometers of `slots` of `profile`, member i being slot slots[i].
  MagnetometerBus(const RigProfile& profile, std::span<const std::size_t> slots);
  ~MagnetometerBus();
  MagnetometerBus(const MagnetometerBus&) = delete;
  MagnetometerBus& operator=(const MagnetometerBus&) = delete;

  std::size_t size() const noexcept { return members_.size(); }
  // Opens the member's link (once for every member on it); throws DeviceError.
  void connect(std::size_t member);
  // One member as a magnetometer of its own (connect(), then read() of it alone), for what
  // reads one sensor (the pre-run check, a soak's sensor temperature).
  Magnetometer& member(std::size_t member);

  // One new reading of each of `members` (indices; each once), in the order given. A member
  // whose link fails, or whose sample counter does not move within its sample_timeout_ms, has
  // its error and no reading; the others are not held up by it beyond that.
  struct Result {
    std::optional<MagnetometerReading> reading;
    std::optional<DeviceError> error;
  };
  std::vector<Result> read(std::span<const std::size_t> members);

 private:
  class View;
  struct Link;
  struct Member;
  std::vector<std::unique_ptr<Link>> links_;
  std::vector<std::unique_ptr<Member>> members_;
};

// What one tick of a batch's sampling asks of the wire (one read of every slot of `slots`,
// every sample new at the first look): its Modbus requests, its serial-line instruments (which
// stream lines on their own and are not counted), and how long the requests take. Over RTU that
// is each request's and response's frame at the line's baud with the 3.5-character silences
// (the device's own turnaround not included); over TCP kTcpRequestS a request, a round trip on
// a lab LAN. What `rig validate` times a batch's step sampling from.
inline constexpr double kTcpRequestS = 0.002;
struct BusRequests {
  std::size_t modbus = 0;
  std::size_t serial_line = 0;
  double seconds = 0.0;
};
BusRequests bus_requests(const RigProfile& profile, std::span<const std::size_t> slots);

}  // namespace rig::drivers

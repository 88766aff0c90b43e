// The simulated rig behind a real Modbus TCP server (libmodbus) on 127.0.0.1: what `rig sim`
// runs, and what tests start in-process. It serves exactly the registers of a RigProfile:
// turntable commands (a command register, or coils and registers set and pulsed), targets and
// rates (holding), status words, discrete inputs and coils, positions and the magnetometer
// (input), fixture outputs (coils), encoded with the profile's types, orders, scales and offsets.
//
// Usage: Simulator sim(options);   // binds and listens: port() is known, clients may connect
//        sim.start();              // serves on its own thread (or run() on this one)
//        ... sim.stop();           // or the destructor; request_stop() from a signal handler
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/drivers/kinematics.h"
#include "rig/drivers/lab_drift.h"
#include "rig/drivers/magnetic_truth.h"
#include "rig/drivers/profile.h"

namespace rig::drivers {

// A fault to inject, armed relative to when it is added: it hits the requests numbered
// after_requests + 1 .. after_requests + count counted from then (or, for kFault and kEstop,
// fires once after after_requests requests or after_seconds of simulated time, whichever comes
// first). Requests are counted over every client.
struct FaultSpec {
  enum class Kind {
    kDelay,      // reply `delay` late
    kDrop,       // swallow the request: no reply, not executed
    kException,  // reply with exception 04 (server device failure), not executed
    kClose,      // close the client's connection instead of replying
    kFault,      // raise the turntable's fault bit (fault code 9)
    kEstop,      // raise the emergency stop
    kStuck,      // the axis' next move ends but its "moving" bit stays set (until reset/home)
    kShort,      // the axis' next move stops 2 degrees short, reporting "in position" there
    kNoise,      // from then on the magnetometer's noise is `noise_nt` per axis (1 sigma)
    kIgnore,     // from then on the controller takes no pulse command (a PLC stopped): the
                 // pulse outputs it should clear stay set, and nothing happens
    kSilence,    // from then on the magnetometer `slot` (on a unit id of its own) answers no
                 // request: a sensor of a batch that stopped answering (issue 29)
  };
  Kind kind = Kind::kDrop;
  std::size_t axis = 0;  // kStuck, kShort: 0 phi, 1 gamma, 2 theta
  double noise_nt = 0;   // kNoise
  std::string slot;      // kNoise, kSilence: the profile's magnetometer by name; empty: the first
  std::uint64_t after_requests = 0;
  std::optional<double> after_seconds;
  std::chrono::milliseconds delay{0};
  std::uint64_t count = 1;
};

// "KIND[=VALUE][@N|@SECONDSs][xCOUNT]", KIND one of delay, drop, exception, close, fault, estop,
// stuck, short, noise, ignore (fires once). VALUE: the delay of `delay`, the axis (phi, gamma,
// theta; default phi) of stuck and short, which, like fault and estop, fire once (they arm the
// axis' next move), and the magnetometer noise in nT of `noise` (fires once; a burst is a
// noise=2000 then a noise=1.5, the truth's usual level). Examples: "delay=300ms@5x2", "drop@10",
// "close@20", "fault@2.5s", "estop@40", "stuck=gamma@30", "short@1.5s". A trailing "/SLOT"
// aims noise and silence (fires once) at one magnetometer of a batch: "noise=2000@40/slot3",
// "silence@3s/slot2". Throws ProfileError (file "--fault") when malformed.
FaultSpec parse_fault(std::string_view spec);

// The fault code the simulated turntable reports when its watchdog trips: armed by a non-zero
// write to the profile's [turntable.watchdog] register, and no further write came within
// period_ms. Every axis is stopped at once; `reset` clears it as any fault.
inline constexpr std::uint16_t kWatchdogFaultCode = 0x57;

// A command as the simulator received it: a write to the command register, or to a command's
// coil or register (a level set or cleared, a pulse set).
struct SimCommand {
  double seconds = 0.0;  // real (not simulated) seconds since the simulator started
  int code = 0;          // the value written (a code; 1 or 0 to an output)
  std::string name;      // "enable", "disable", "home", "move", "stop", "reset", else the code
};

struct SimOptions {
  RigProfile profile;
  MagneticTruth truth = default_truth();
  std::string host = "127.0.0.1";
  int port = 1502;     // 0: a free port
  double speed = 1.0;  // simulated seconds per real second
  std::uint64_t seed = 1;
  std::vector<FaultSpec> faults;
  // The lab field's drift, seen by the table's sensor and by the reference magnetometer, which
  // is served on the profile's [reference_magnetometer] registers when it has some (issue 28).
  LabDriftOptions drift;
  ReferenceTruth reference;
  int max_clients = 16;
  // The turntable's status (status words, positions, fault code) is refreshed every this many
  // real milliseconds, as a controller's own cycle does; reads in between see the last refresh.
  // 0: fresh at every request. The magnetometer is a device of its own and always fresh.
  std::chrono::milliseconds status_refresh{0};
  // Report continuous axes in [0, 360), as many controllers do, instead of the unwrapped angle.
  bool wrap_continuous = false;
  // When set, one line per write to the command register is appended to this file,
  // "<real seconds since start> <command name or code>", flushed at once (for tests and
  // people checking what the table was last told).
  std::filesystem::path command_log;
  // Told one line for a person when something happens on the device's own initiative (the
  // watchdog tripping). Called on the serving thread; `rig sim` prints it to stderr.
  std::function<void(const std::string&)> on_event;
};

class Simulator {
 public:
  // Binds and listens; throws DeviceError when the port cannot be bound or the command log
  // cannot be opened, ProfileError when the truth names an unknown carrier output.
  explicit Simulator(SimOptions options);
  ~Simulator();  // stop()
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  int port() const noexcept;
  // The port magnetometer `slot` is served on when its profile entry has a connection of its
  // own (a free one when that connection's port is 0); none: on port().
  std::optional<int> slot_port(std::size_t slot) const;
  const std::string& host() const noexcept;
  const RigProfile& profile() const noexcept;

  void start();                  // serve on a thread owned by the simulator
  void run();                    // serve on this thread until request_stop()
  void stop() noexcept;          // request_stop() and join the thread
  void request_stop() noexcept;  // async-signal-safe: writes one byte to a pipe

  void inject(const FaultSpec& fault);  // thread-safe; armed from the current request count

  // Truth for tests (thread-safe).
  Attitude true_attitude() const;
  bool carrier_present() const;
  Eigen::Vector3d expected_field(const Attitude& attitude, bool carrier) const;
  // The noise-free reading of the profile's magnetometer `slot` (0: the first, as above).
  Eigen::Vector3d expected_field(std::size_t slot, const Attitude& attitude, bool carrier) const;
  Eigen::Vector3d drift_at(double sim_seconds);  // the lab field's drift then (lab_drift.h)
  std::uint64_t requests_served() const;
  double sim_time() const;            // simulated seconds since construction
  double sensor_temperature() const;  // degrees C, noise-free (the chamber's lag, or the truth's)
  bool any_axis_moving() const;
  std::optional<SimCommand> last_command() const;  // none before the first

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rig::drivers

// The rig profile: one physical rig described as data (DESIGN.md, "Rig profile"), so that a
// real vendor's register map is written as a TOML file, not as code. drivers/profiles/
// default.toml documents every key; it is the profile `rig sim` serves.
#pragma once

#include <array>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "rig/drivers/kinematics.h"
#include "rig/drivers/register_codec.h"

namespace rig::drivers {

struct TcpEndpoint {
  std::string host = "127.0.0.1";
  int port = 1502;
};

struct RtuLine {
  std::string device;
  int baud = 19200;
  char parity = 'N';  // 'N', 'E' or 'O'
  int data_bits = 8;
  int stop_bits = 1;
};

struct Connection {
  std::variant<TcpEndpoint, RtuLine> transport;
  int unit_id = 1;
  std::chrono::milliseconds response_timeout{500};
  int retries = 3;                              // attempts after the first one
  std::chrono::milliseconds retry_backoff{20};  // doubled after each failed attempt
};

enum class Table { kHolding, kInput, kCoil, kDiscrete };
std::string_view to_string(Table table) noexcept;

struct Register {
  std::string name;  // "turntable.registers.status": the key path, for messages
  Table table = Table::kHolding;
  int address = 0;
  RegisterFormat format;  // ignored for coils and discrete inputs
  int line = 0;           // line in the profile, for messages

  // Registers (or bits) occupied.
  int count() const noexcept;
};

// The turntable's commands, and how each reaches the device (`[turntable.commands]`).
enum class TableCommand { kEnable, kDisable, kHome, kMove, kStop, kReset };
inline constexpr std::array<std::string_view, 6> kCommandNames{"enable", "disable", "home",
                                                               "move",   "stop",    "reset"};

// One command as the device takes it:
//   kCode   a value written to TurntableProfile::command (a vendor's command-code register);
//   kLevel  a coil (or holding register) set and left: `enable` held at 1 while the axes may
//           move, 0 to disable (the profile's `disable` is then that output set to 0);
//   kPulse  a coil (or holding register) set to 1, then either cleared by the device when it
//           takes the command (no pulse_ms: rig waits for it, within confirm_timeout_ms), or
//           cleared by rig after `pulse_ms`.
struct CommandWrite {
  enum class Kind { kCode, kLevel, kPulse };
  Kind kind = Kind::kCode;
  int code = 0;                                    // kCode
  Register output;                                 // kLevel, kPulse: coil or holding register
  bool on = true;                                  // kLevel: the value written (disable: false)
  std::optional<std::chrono::milliseconds> pulse;  // kPulse: rig writes 0 after this
};

// Command codes, for a table that takes every command as a code (the defaults of a profile
// without `[turntable.commands]`).
struct CommandCodes {
  int enable = 1;
  int disable = 2;
  int home = 3;
  int move = 4;
  int stop = 5;
  int reset = 6;
};

// Where the profile says a status flag is: a bit of a status word (`enabled = 0`), or a
// discrete input or coil holding that flag alone (`enabled = { table = "discrete", address = 0 }`).
struct FlagSource {
  int bit = 0;                    // bit of the word (0 = least significant), when no input
  std::optional<Register> input;  // the discrete input or coil
  int line = 0;                   // 0: not written in the profile (a default)

  static FlagSource of_bit(int n) {
    FlagSource f;
    f.bit = n;
    return f;
  }
};

// Table-wide flags: in the table's status word, or discrete inputs / coils.
struct StatusBits {
  FlagSource enabled = FlagSource::of_bit(0);
  FlagSource fault = FlagSource::of_bit(1);
  FlagSource estop = FlagSource::of_bit(2);
};
// Per-axis flags. Written in `[turntable.axis_status_bits]` they are the table's, for every
// axis (moving, limit: some axis; in_position, homed: every axis); an axis' own `status_bits`
// wins. `limit` may have no source (a table without limit switches it reports).
struct AxisStatusBits {
  FlagSource moving = FlagSource::of_bit(0);
  FlagSource in_position = FlagSource::of_bit(1);
  FlagSource homed = FlagSource::of_bit(2);
  FlagSource limit = FlagSource::of_bit(3);
};

struct AxisLimits {
  bool continuous = false;  // no angle limits (the outer heading axis, usually)
  double min_deg = -180.0;
  double max_deg = 180.0;
  double max_rate_deg_s = 10.0;
  double max_acceleration_deg_s2 = 20.0;
  double in_position_deg = 0.01;  // in-position window, +- around the target

  bool allows(double angle_deg) const noexcept {
    return continuous || (angle_deg >= min_deg && angle_deg <= max_deg);
  }
};

// Per axis: outer (phi), middle (gamma), inner (theta).
struct AxisRegisters {
  Register target;               // holding: commanded angle, degrees
  std::optional<Register> rate;  // holding: commanded rate, deg/s; none: the device's own speed
  Register position;             // input: measured angle, degrees
  // The word holding this axis' status bits: its own register, a word shared with other axes,
  // or (none) the table's status word, whose bits then hold for every axis.
  std::optional<Register> status;
  AxisStatusBits status_bits;  // where in that word
};

// One status flag as the driver reads it: bit `bit` of TurntableProfile::status_words[word]
// (a discrete input or coil is a "word" of its own, read as 0 or 1: bit 0).
struct StatusBit {
  std::size_t word = 0;
  int bit = 0;
};
struct TableStatusSource {
  StatusBit enabled, fault, estop;
};
struct AxisStatusSource {
  StatusBit moving, in_position, homed;
  std::optional<StatusBit> limit;  // none: the table reports no limit switch
};

// How the device answers a command in its status (a real table refreshes its status on its own
// cycle, so the first read after a write may still show the state before it).
struct StatusTiming {
  // Reads sooner than this after a command may predate it; a confirmation that cannot be told
  // apart from the earlier state (homing an already homed table) is believed only after it.
  std::chrono::milliseconds latency{0};
  // A command not shown in the status within this fails ("enable: not confirmed ...").
  std::chrono::milliseconds confirm_timeout{2000};
};

// The device's watchdog (`[turntable.watchdog]`): a holding register the controller expects a
// changing non-zero value in at least every `period`; when none comes, it stops every axis and
// faults. Writing 0 disarms it. rig::drivers::Heartbeat keeps it fed.
struct WatchdogProfile {
  Register counter;  // holding, written raw (no scale or offset): 1..65535, wrapping
  std::chrono::milliseconds period{1000};
};

struct TurntableProfile {
  std::optional<Register> command;     // holding: command codes written here (kCode commands)
  std::optional<Register> status;      // input/holding: the table's status word, when it has one
  std::optional<Register> fault_code;  // input: vendor fault code, 0 = none
  std::array<AxisRegisters, 3> axes;   // outer, middle, inner
  std::array<AxisLimits, 3> limits;
  std::array<CommandWrite, 6> commands;  // by TableCommand
  StatusBits status_bits;
  StatusTiming timing;
  // Turntable::stop() keeps commanding a stop and reading the status this long for every axis
  // to show at rest (`turntable.stop_timeout_ms`), reconnecting between attempts.
  std::chrono::milliseconds stop_timeout{5000};
  std::optional<WatchdogProfile> watchdog;
  // Derived by the parser: the distinct status words, discrete inputs and coils the flags are
  // read from (the table's status word first, when there is one), and where each flag is in
  // them. The driver reads and the simulator writes exactly these.
  std::vector<Register> status_words;
  TableStatusSource table_status;
  std::array<AxisStatusSource, 3> axis_status;

  const CommandWrite& command_of(TableCommand c) const noexcept {
    return commands[static_cast<std::size_t>(c)];
  }
};

// "discrete input 2", "coil 8", "bit 3 of input register 0": where a flag or command is, for
// messages and `rig probe`.
std::string describe_bit(const Register& word, int bit);
std::string describe_output(const Register& reg);

// Every status flag of the profile and where it is read, in a fixed order ("enabled",
// "fault", "estop", then "phi moving", ...), for `rig probe`.
struct FlagLocation {
  std::string flag;
  std::string source;
};
std::vector<FlagLocation> status_sources(const TurntableProfile& table);

struct ModbusMagnetometerProfile {
  std::optional<int> unit_id;                      // default: the connection's
  std::array<Register, 3> field;                   // x, y, z in nT after scale and offset
  std::optional<Register> temperature;             // degrees Celsius
  std::optional<Register> sample_counter;          // increments once per new sample
  std::chrono::milliseconds sample_timeout{2000};  // wait at most this for a new sample
};

struct SerialLineMagnetometerProfile {
  RtuLine line;         // device and framing (the Modbus fields are reused)
  std::string pattern;  // ECMAScript regex with named groups (?<x>) (?<y>) (?<z>), optional t
  double scale = 1.0;   // nT per unit of the instrument's numbers
  std::chrono::milliseconds read_timeout{2000};
};

struct MagnetometerProfile {
  std::variant<ModbusMagnetometerProfile, SerialLineMagnetometerProfile> kind;
  // Per axis, nT: a block of samples spread wider is unstable (retaken, at worst stored marked
  // unstable). A procedure's own limit wins over this one.
  std::optional<double> max_sample_std_nT;
  // The sensor's noise model, per axis, nT (issue 27): the white sigma of one sample, and the
  // floor that averaging does not go below (the Allan-deviation minimum; 0 when averaging always
  // helps). What `rig validate` predicts a procedure's uncertainty from; none: no prediction.
  std::optional<Eigen::Vector3d> noise_nT;
  Eigen::Vector3d averaging_floor_nT = Eigen::Vector3d::Zero();
};

// One magnetometer of a rig that carries several (issue 29, `[[magnetometer]]`): its name, its
// own driver and register map (and unit id), and its mounting. A profile with one
// `[magnetometer]` has one slot, named "sensor". magnetometer_slots.h works with them.
struct MagnetometerSlot {
  std::string name;
  MagnetometerProfile magnetometer;
  // The sensor's nominal orientation on the table: sensor frame -> table frame at the zero
  // attitude (`mounting_deg = [yaw, pitch, roll]`, R = Rz Ry Rx); identity when not written.
  Eigen::Matrix3d mounting = Eigen::Matrix3d::Identity();
  // A Modbus slot's own `[magnetometer.connection]` (the keys of [connection]): a sensor on a
  // port or serial line of its own. None: the profile's [connection].
  std::optional<Connection> connection;
  int line = 0;
};

// [reference_magnetometer] (issue 28): a fixed magnetometer beside the rig (a variometer),
// logged through every run so that the fit can remove the lab field's drift. Any driver a
// magnetometer can use, with the same keys as [magnetometer], and two of its own.
struct ReferenceMagnetometerProfile {
  MagnetometerProfile sensor;
  // One sample at least this often (period_ms); faster instruments are read no faster.
  std::chrono::milliseconds period{500};
  // The reference is interpolated onto a reading's time only between samples at most this far
  // apart (max_gap_s); a reading in a longer gap has no reference.
  double max_gap_s = 10.0;
  int line = 0;
};

struct FixtureProfile {
  std::map<std::string, int> outputs;  // name -> coil address
  // `switch_s`: how long the fixture takes to change its outputs' state (the carrier slid in
  // or out), in seconds; none for a manual fixture, which does not switch in seconds. The
  // engine waits it out after a switch; a procedure may take both phases at each attitude
  // (`order = "per-attitude"`) only with it (issue 27).
  std::optional<double> switch_s;
  int switch_line = 0;
};

// The lab's magnetic field where the rig stands, in the table frame (kinematics.h: at the zero
// attitude an ideal sensor reads it as is). What the single-phase `attitude` model fits
// against; a site survey, or a value estimated by `rig fit --lab-field-from SESSION`.
struct SiteField {
  Eigen::Vector3d lab_field_nT = Eigen::Vector3d::Zero();
  Eigen::Vector3d uncertainty_nT = Eigen::Vector3d::Zero();  // 1 sigma per axis
  int line = 0;
};

// A thermal chamber around the sensor on the table (`[chamber]`, issue 31): where its setpoint is
// written and its measured air temperature read, the setpoints it accepts, how fast it may
// ramp, how its air and the sensor lag behind the setpoint (first-order time constants, for
// `rig validate`'s ETA), and the default soak rule a temperature point must meet before sampling.
struct SoakRule {
  double within_c = 0.2;           // |T - point| at most this, chamber and sensor ...
  std::chrono::seconds hold{300};  // ... for this long without a break
  int line = 0;
};
struct ChamberProfile {
  std::optional<int> unit_id;  // default: the connection's
  Register setpoint;           // holding, degrees Celsius
  Register measured;           // input or holding, degrees Celsius
  double min_c = -40.0;
  double max_c = 85.0;
  double ramp_c_per_min = 2.0;  // the chamber's ramp limit
  double lag_s = 120.0;         // air behind the ramped setpoint
  double sensor_lag_s = 300.0;  // sensor behind the air
  SoakRule soak;
  int line = 0;

  bool allows(double setpoint_c) const noexcept {
    return setpoint_c >= min_c && setpoint_c <= max_c;
  }
};

struct RigProfile {
  std::string name;
  std::filesystem::path source;  // the file it was read from
  std::string text;              // the file's text, as read (stored with sessions)
  Connection connection;
  TurntableProfile turntable;
  KinematicChain kinematics;
  MagnetometerProfile magnetometer;             // the first slot's: what a one-sensor run uses
  std::vector<MagnetometerSlot> magnetometers;  // every slot, the first one first
  FixtureProfile fixture;
  std::optional<SiteField> site;
  std::optional<ReferenceMagnetometerProfile> reference;
  std::optional<ChamberProfile> chamber;

  // Every register of the profile, for the simulator and the overlap check.
  std::vector<const Register*> all_registers() const;
};

// Parses a profile; throws ProfileError "file:line: what is wrong", with every problem found
// (one line each, ProfileError::problems()). `source_name` is what messages call the file.
RigProfile parse_profile(const std::string& text, const std::string& source_name);
RigProfile load_profile(const std::filesystem::path& path);

// The shipped default profile: share/rig/default.toml next to the executable's bin/, else the
// source tree's drivers/profiles/default.toml.
std::filesystem::path default_profile_path();
RigProfile load_default_profile();

// --endpoint HOST:PORT: replaces the connection's transport by Modbus TCP to that endpoint.
// Throws ProfileError (file "--endpoint") when malformed.
void apply_endpoint(RigProfile& profile, const std::string& host_port);

}  // namespace rig::drivers

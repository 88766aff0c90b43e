// What the sections of the rig profile's parser share (profile.cpp and profile_*.cpp): every
// problem of a file at once, the typed keys with their range checks, a register entry, and
// each section's parser. Private to drivers.
#pragma once

#include <algorithm>
#include <chrono>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "rig/drivers/profile.h"
#include "toml_reader.h"

namespace rig::drivers::detail {

// Every problem of a file at once: each part is parsed on its own, and a part that fails adds
// its error here instead of ending the parse.
class Problems {
 public:
  template <typename Part>
  void check(Part&& part) {
    try {
      part();
    } catch (const ProfileError& e) {
      for (const auto& p : e.problems()) list_.push_back(p);
    }
  }
  bool empty() const { return list_.empty(); }
  void throw_if_any() {
    if (list_.empty()) return;
    std::stable_sort(list_.begin(), list_.end(), [](const ProfileError& a, const ProfileError& b) {
      return a.line() < b.line();
    });
    throw ProfileError(std::move(list_));
  }

 private:
  std::vector<ProfileError> list_;
};

// Bounds that more than one section checks: a register's scale, and a timeout.
inline constexpr double kMinScale = 1e-9;
inline constexpr double kMaxScale = 1e9;
inline constexpr long long kMaxTimeoutMs = 600'000;  // ten minutes

// Keys (profile_keys.cpp).
std::string shown(double value);
int int_in(const TomlSection& s, std::string_view key, long long lo, long long hi, bool required,
           int fallback);
std::chrono::milliseconds ms_in(const TomlSection& s, std::string_view key, long long lo,
                                long long hi, std::chrono::milliseconds fallback,
                                bool required = false);
double positive_up_to(const TomlSection& s, std::string_view key, double hi, const char* unit);
// `own_keys`: the caller checks the entry's keys itself (a command has two more).
Register parse_register(const TomlSection& parent, std::string_view key, bool own_keys = false);
void require_table(const TomlSection& s, const Register& r, std::initializer_list<Table> tables);

// [connection] and a serial line (profile_connection.cpp).
RtuLine parse_line(const TomlSection& s, const char* default_device);
Connection parse_connection(const TomlSection& s);

// The status flags, each from a bit, a discrete input or a coil (profile_status.cpp).
void parse_table_bits(const TomlSection& s, StatusBits& bits);
void parse_axis_bits(const TomlSection& s, AxisStatusBits& bits);
void derive_status(TurntableProfile& t, const std::string& file, Problems& problems);

// [turntable] (profile_turntable.cpp).
TurntableProfile parse_turntable(const TomlSection& s, const std::string& file, Problems& problems);

// [kinematics], [magnetometer], [fixture], [site] (profile_sensor.cpp).
KinematicChain parse_kinematics(const TomlSection& s);
MagnetometerProfile parse_magnetometer(const TomlSection& s);
FixtureProfile parse_fixture(const TomlSection& s);
// Two entries of one table sharing an address would make the map ambiguous (profile.cpp).
void check_register_overlaps(std::vector<const Register*> regs, const std::string& file);
// Keys a `[[magnetometer]]` entry has beside parse_magnetometer's (profile_magnetometers.cpp).
inline constexpr std::string_view kSlotName = "name";
inline constexpr std::string_view kSlotMounting = "mounting_deg";
inline constexpr std::string_view kSlotConnection = "connection";
// `[magnetometer]` (one slot) or `[[magnetometer]]` (several), refusing duplicate names
// (profile_magnetometers.cpp).
std::vector<MagnetometerSlot> parse_magnetometers(const TomlSection& root);
// Registers of the slots after the first one that share a unit id with each other or with
// the turntable must not overlap (the first slot is checked with the turntable's).
void check_slot_overlaps(const RigProfile& p, const std::string& file);
SiteField parse_site(const TomlSection& s);

// [reference_magnetometer] (profile_reference.cpp).
ReferenceMagnetometerProfile parse_reference(const TomlSection& s);
// [chamber] (profile_chamber.cpp).
ChamberProfile parse_chamber(const TomlSection& s);
SoakRule parse_soak(const TomlSection& s);

}  // namespace rig::drivers::detail

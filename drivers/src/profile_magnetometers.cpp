// `[magnetometer]` or `[[magnetometer]]` of a rig profile (issue 29), and what the rest of rig
// asks of the slots (magnetometer_slots.h).
#include <Eigen/Geometry>
#include <map>
#include <numbers>

#include "profile_keys.h"
#include "rig/drivers/magnetometer_slots.h"

namespace rig::drivers {

std::string slot_name_problem(std::string_view name) {
  if (name.empty() || name.size() > 32) return "must be 1 to 32 characters";
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return "may hold only letters, digits, '_' and '-'";
  }
  return {};
}

int slot_unit_id(const RigProfile& profile, std::size_t slot) {
  const auto* m =
      std::get_if<ModbusMagnetometerProfile>(&profile.magnetometers.at(slot).magnetometer.kind);
  if (!m) return -1;
  return m->unit_id.value_or(slot_connection(profile, slot).unit_id);
}

Connection slot_connection(const RigProfile& profile, std::size_t slot) {
  return profile.magnetometers.at(slot).connection.value_or(profile.connection);
}

bool slot_has_own_connection(const RigProfile& profile, std::size_t slot) {
  return profile.magnetometers.at(slot).connection.has_value();
}

RigProfile slot_profile(const RigProfile& profile, std::size_t slot) {
  RigProfile out = profile;
  out.magnetometer = profile.magnetometers.at(slot).magnetometer;
  // One sensor's drivers reach it where it is (ModbusMagnetometer takes `connection`).
  if (const auto& own = profile.magnetometers[slot].connection) out.connection = *own;
  return out;
}

std::optional<std::size_t> find_slot(const RigProfile& profile, std::string_view name) {
  for (std::size_t i = 0; i < profile.magnetometers.size(); ++i) {
    if (profile.magnetometers[i].name == name) return i;
  }
  return std::nullopt;
}

Eigen::Matrix3d mounting_rotation(double yaw_deg, double pitch_deg, double roll_deg) {
  constexpr double kRad = std::numbers::pi / 180.0;
  return (Eigen::AngleAxisd(yaw_deg * kRad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kRad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kRad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

namespace detail {

namespace {

MagnetometerSlot parse_slot(const TomlSection& s, bool named) {
  MagnetometerSlot slot;
  slot.line = s.line();
  slot.name = s.string(kSlotName, named).value_or(std::string(kSingleSlotName));
  if (const std::string problem = slot_name_problem(slot.name); !problem.empty())
    s.fail_key(kSlotName, problem);
  if (const auto m = s.numbers<3>(kSlotMounting))
    slot.mounting = mounting_rotation((*m)[0], (*m)[1], (*m)[2]);
  slot.magnetometer = parse_magnetometer(s);
  if (const auto c = s.section(kSlotConnection)) slot.connection = parse_connection(*c);
  return slot;
}

}  // namespace

std::vector<MagnetometerSlot> parse_magnetometers(const TomlSection& root) {
  const toml::node* node = root.table().get("magnetometer");
  if (!node || node->is_table()) return {parse_slot(*root.section("magnetometer", true), false)};
  const toml::array* array = node->as_array();
  if (!array || array->empty() || !array->is_array_of_tables())
    root.fail_key("magnetometer", "must be one [magnetometer] table or [[magnetometer]] entries");
  std::vector<MagnetometerSlot> slots;
  Problems problems;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::table& entry = *(*array)[i].as_table();
    const TomlSection named(entry, "magnetometer", root.file());
    problems.check([&] {
      // Messages name the slot: "magnetometer[slot2].registers.x".
      const std::string name = named.string(kSlotName, true).value_or("");
      MagnetometerSlot slot =
          parse_slot(TomlSection(entry, "magnetometer[" + name + "]", root.file()), true);
      for (const auto& other : slots) {
        if (other.name == slot.name)
          named.fail_key(kSlotName, "'" + slot.name + "' names two magnetometers");
      }
      slots.push_back(std::move(slot));
    });
  }
  problems.throw_if_any();
  return slots;
}

void check_slot_overlaps(const RigProfile& p, const std::string& file) {
  // By device (the profile's connection, or a slot's own, and a unit id): the turntable's
  // registers (and the first slot's, in all_registers) under the connection's unit id, each
  // further slot's under its own.
  std::map<std::pair<bool, int>, std::vector<const Register*>> by_unit;
  std::vector<const Register*>& shared = by_unit[{false, p.connection.unit_id}];
  for (std::size_t i = 0; i < p.magnetometers.size(); ++i) {
    const auto* m = std::get_if<ModbusMagnetometerProfile>(&p.magnetometers[i].magnetometer.kind);
    const int unit = slot_unit_id(p, i);
    const bool own = slot_has_own_connection(p, i);
    // The first slot under the connection's unit id is in all_registers() already.
    if (!m || (i == 0 && !own && unit == p.connection.unit_id)) continue;
    // A slot on a connection of its own is a device of its own.
    auto& regs = own ? by_unit[{true, static_cast<int>(i)}] : by_unit[{false, unit}];
    for (const auto& r : m->field) regs.push_back(&r);
    if (m->temperature) regs.push_back(&*m->temperature);
    if (m->sample_counter) regs.push_back(&*m->sample_counter);
  }
  if (!shared.empty()) {
    const auto all = p.all_registers();
    shared.insert(shared.end(), all.begin(), all.end());
  }
  for (auto& [unit, regs] : by_unit) check_register_overlaps(regs, file);
}

}  // namespace detail
}  // namespace rig::drivers

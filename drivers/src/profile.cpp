#include "rig/drivers/profile.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "profile_keys.h"
#include "rig/drivers/serial_line_magnetometer.h"
#include "rig/drivers/spelling.h"
#include "rig/drivers/toml_guard.h"
#include "toml_reader.h"

namespace rig::drivers {

using detail::Problems;
using detail::TomlSection;
// Each section's parser (profile_keys.h).
using detail::parse_chamber;
using detail::parse_connection;
using detail::parse_fixture;
using detail::parse_kinematics;
using detail::parse_reference;
using detail::parse_site;
using detail::parse_turntable;

std::string_view to_string(Table table) noexcept {
  switch (table) {
    case Table::kHolding:
      return "holding";
    case Table::kInput:
      return "input";
    case Table::kCoil:
      return "coil";
    case Table::kDiscrete:
      return "discrete";
  }
  return "?";
}

int Register::count() const noexcept {
  if (table == Table::kCoil || table == Table::kDiscrete) return 1;
  return static_cast<int>(register_count(format.type));
}

std::vector<const Register*> RigProfile::all_registers() const {
  std::vector<const Register*> out;
  if (turntable.command) out.push_back(&*turntable.command);
  for (const auto& c : turntable.commands) {
    // `disable` of a level enable is the enable output itself.
    if (c.kind == CommandWrite::Kind::kPulse || (c.kind == CommandWrite::Kind::kLevel && c.on)) {
      out.push_back(&c.output);
    }
  }
  // Status words, inputs and coils once each, however many flags share them.
  for (const auto& word : turntable.status_words) out.push_back(&word);
  if (turntable.status_words.empty() && turntable.status) out.push_back(&*turntable.status);
  if (turntable.fault_code) out.push_back(&*turntable.fault_code);
  if (turntable.watchdog) out.push_back(&turntable.watchdog->counter);
  for (const auto& axis : turntable.axes) {
    out.insert(out.end(), {&axis.target, &axis.position});
    if (axis.rate) out.push_back(&*axis.rate);
  }
  const auto add_sensor = [&out](const MagnetometerProfile& sensor) {
    if (const auto* m = std::get_if<ModbusMagnetometerProfile>(&sensor.kind)) {
      for (const auto& r : m->field) out.push_back(&r);
      if (m->temperature) out.push_back(&*m->temperature);
      if (m->sample_counter) out.push_back(&*m->sample_counter);
    }
  };
  add_sensor(magnetometer);
  if (reference) add_sensor(reference->sensor);
  if (chamber) out.insert(out.end(), {&chamber->setpoint, &chamber->measured});
  return out;
}

std::string describe_output(const Register& reg) {
  switch (reg.table) {
    case Table::kCoil:
      return "coil " + std::to_string(reg.address);
    case Table::kDiscrete:
      return "discrete input " + std::to_string(reg.address);
    case Table::kInput:
      return "input register " + std::to_string(reg.address);
    case Table::kHolding:
      return "holding register " + std::to_string(reg.address);
  }
  return "?";
}

std::string describe_bit(const Register& word, int bit) {
  if (word.table == Table::kCoil || word.table == Table::kDiscrete) return describe_output(word);
  return "bit " + std::to_string(bit) + " of " + describe_output(word);
}

std::vector<FlagLocation> status_sources(const TurntableProfile& t) {
  std::vector<FlagLocation> out;
  const auto add = [&](std::string flag, const StatusBit& b) {
    out.push_back({std::move(flag), describe_bit(t.status_words.at(b.word), b.bit)});
  };
  add("enabled", t.table_status.enabled);
  add("fault", t.table_status.fault);
  add("estop", t.table_status.estop);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string axis = std::string(kAxisNames[i]) + " ";
    const AxisStatusSource& a = t.axis_status[i];
    add(axis + "moving", a.moving);
    add(axis + "in_position", a.in_position);
    add(axis + "homed", a.homed);
    if (a.limit) add(axis + "limit", *a.limit);
  }
  return out;
}

void detail::check_register_overlaps(std::vector<const Register*> regs, const std::string& file) {
  std::sort(regs.begin(), regs.end(), [](const Register* a, const Register* b) {
    return std::pair(a->table, a->address) < std::pair(b->table, b->address);
  });
  for (std::size_t i = 1; i < regs.size(); ++i) {
    const Register& a = *regs[i - 1];
    const Register& b = *regs[i];
    if (a.table == b.table && a.address + a.count() > b.address) {
      const Register& later = a.line > b.line ? a : b;
      const Register& earlier = a.line > b.line ? b : a;
      throw ProfileError(file, later.line,
                         later.name + " overlaps " + earlier.name + " (" +
                             std::string(to_string(b.table)) + " register " +
                             std::to_string(b.address) + ")");
    }
  }
}

RigProfile parse_profile(const std::string& text, const std::string& source_name) {
  const toml::table root = detail::parse_toml(text, source_name);
  const TomlSection s(root, "", source_name);
  RigProfile p;
  p.source = source_name;
  p.text = text;
  Problems problems;
  problems.check([&] {
    s.allow_only({"name", "connection", "turntable", "kinematics", "magnetometer", "fixture",
                  "site", "reference_magnetometer", "chamber"});
  });
  problems.check([&] { p.name = s.string("name").value_or("rig"); });
  problems.check([&] { p.connection = parse_connection(*s.section("connection", true)); });
  problems.check(
      [&] { p.turntable = parse_turntable(*s.section("turntable", true), source_name, problems); });
  problems.check([&] {
    if (const auto k = s.section("kinematics")) p.kinematics = parse_kinematics(*k);
  });
  problems.check([&] {
    p.magnetometers = detail::parse_magnetometers(s);
    p.magnetometer = p.magnetometers.front().magnetometer;
  });
  problems.check([&] {
    if (const auto f = s.section("fixture")) p.fixture = parse_fixture(*f);
  });
  problems.check([&] {
    if (const auto site = s.section("site")) p.site = parse_site(*site);
  });
  problems.check([&] {
    if (const auto r = s.section("reference_magnetometer")) p.reference = parse_reference(*r);
    if (const auto c = s.section("chamber")) p.chamber = parse_chamber(*c);
  });
  // Overlaps only between registers that parsed: a failed one holds defaults.
  if (problems.empty())
    problems.check([&] { detail::check_register_overlaps(p.all_registers(), source_name); });
  if (problems.empty()) problems.check([&] { detail::check_slot_overlaps(p, source_name); });
  problems.throw_if_any();
  return p;
}

RigProfile load_profile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProfileError(path.string(), 0, "cannot open the rig profile");
  return parse_profile(read_toml_text(in), path.string());
}

std::filesystem::path default_profile_path() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "rig" / "default.toml";
    if (std::filesystem::exists(installed, ec)) return installed;
  }
  return RIG_SOURCE_DEFAULT_PROFILE;
}

RigProfile load_default_profile() { return load_profile(default_profile_path()); }

void apply_endpoint(RigProfile& profile, const std::string& host_port) {
  const auto colon = host_port.rfind(':');
  auto bad = [&] { throw ProfileError("--endpoint", 0, "'" + host_port + "' is not HOST:PORT"); };
  if (colon == std::string::npos || colon == 0 || colon + 1 == host_port.size()) bad();
  const std::string port_text = host_port.substr(colon + 1);
  if (port_text.find_first_not_of("0123456789") != std::string::npos || port_text.size() > 5) bad();
  const int port = std::stoi(port_text);
  if (port < 1 || port > 65535) bad();
  profile.connection.transport = TcpEndpoint{host_port.substr(0, colon), port};
}

}  // namespace rig::drivers

// [kinematics], [magnetometer], [fixture] and [site] of a rig profile (profile_keys.h).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "profile_keys.h"
#include "rig/drivers/serial_line_magnetometer.h"
#include "rig/drivers/spelling.h"

namespace rig::drivers::detail {

KinematicChain parse_kinematics(const TomlSection& s) {
  s.allow_only({"outer", "middle", "inner"});
  KinematicChain chain;
  const std::array<const char*, 3> keys{"outer", "middle", "inner"};
  for (std::size_t i = 0; i < 3; ++i) {
    if (const auto text = s.string(keys[i])) {
      const auto link = parse_chain_link(*text);
      if (!link) s.fail_key(keys[i], "must be a sensor axis with a sign: +x, -x, +y, -y, +z, -z");
      chain.links[i] = *link;
    }
  }
  return chain;
}

namespace {

// A per-axis value in nT: [x, y, z], or one number for all three.
std::optional<Eigen::Vector3d> per_axis(const TomlSection& s, const std::string& key) {
  const toml::node* node = s.table().get(key);
  if (!node) return std::nullopt;
  Eigen::Vector3d out;
  if (node->is_array()) {
    const auto each = *s.numbers<3>(key);
    out = {each[0], each[1], each[2]};
  } else {
    out.setConstant(*s.number(key));
  }
  if (!out.allFinite()) s.fail_key(key, "must be finite (nT)");
  return out;
}

}  // namespace

MagnetometerProfile parse_magnetometer(const TomlSection& s) {
  MagnetometerProfile m;
  const std::string kind = *s.string("kind", true);
  if (kind == "modbus") {
    s.allow_only({"kind", "unit_id", "sample_timeout_ms", "registers", "max_sample_std_nT",
                  "noise_nT", "averaging_floor_nT", kSlotName, kSlotMounting, kSlotConnection});
    ModbusMagnetometerProfile p;
    if (s.has("unit_id")) p.unit_id = int_in(s, "unit_id", 0, 247, true, 1);
    p.sample_timeout = ms_in(s, "sample_timeout_ms", 1, kMaxTimeoutMs, p.sample_timeout);
    const auto regs = s.section("registers", true);
    regs->allow_only({"x", "y", "z", "temperature", "sample_counter"});
    const std::array<const char*, 3> axes{"x", "y", "z"};
    for (std::size_t i = 0; i < 3; ++i) {
      p.field[i] = parse_register(*regs, axes[i]);
      require_table(*regs, p.field[i], {Table::kInput, Table::kHolding});
    }
    if (regs->has("temperature")) {
      p.temperature = parse_register(*regs, "temperature");
      require_table(*regs, *p.temperature, {Table::kInput, Table::kHolding});
    }
    if (regs->has("sample_counter")) {
      p.sample_counter = parse_register(*regs, "sample_counter");
      require_table(*regs, *p.sample_counter, {Table::kInput, Table::kHolding});
      const ValueType t = p.sample_counter->format.type;
      if (t != ValueType::kUInt16 && t != ValueType::kUInt32) {
        regs->fail(p.sample_counter->line, p.sample_counter->name + ": must be uint16 or uint32");
      }
    }
    m.kind = std::move(p);
  } else if (kind == "serial") {
    s.allow_only({"kind", "device", "baud", "parity", "data_bits", "stop_bits", "pattern", "scale",
                  "read_timeout_ms", "max_sample_std_nT", "noise_nT", "averaging_floor_nT",
                  kSlotName, kSlotMounting});
    SerialLineMagnetometerProfile p;
    p.line = parse_line(s, "");
    p.pattern = *s.string("pattern", true);
    try {
      LinePattern check(p.pattern);
    } catch (const std::invalid_argument& e) {
      s.fail_key("pattern", e.what());
    }
    p.scale = s.number("scale").value_or(1.0);
    if (!(std::abs(p.scale) >= kMinScale && std::abs(p.scale) <= kMaxScale))
      s.fail_key("scale", "must be non-zero and within 1e-9 .. 1e9 in magnitude");
    p.read_timeout = ms_in(s, "read_timeout_ms", 1, kMaxTimeoutMs, p.read_timeout);
    m.kind = std::move(p);
  } else {
    s.fail_key("kind", "must be \"modbus\" or \"serial\", not '" + kind + "'");
  }
  m.max_sample_std_nT = s.number("max_sample_std_nT");
  if (m.max_sample_std_nT && !(*m.max_sample_std_nT > 0)) {
    s.fail_key("max_sample_std_nT", "must be above 0 (nT)");
  }
  m.noise_nT = per_axis(s, "noise_nT");
  if (m.noise_nT && !(m.noise_nT->array() > 0).all())
    s.fail_key("noise_nT", "must be above 0 on every axis (nT, 1 sigma of one sample)");
  if (const auto floor = per_axis(s, "averaging_floor_nT")) {
    if (!m.noise_nT) s.fail_key("averaging_floor_nT", "needs noise_nT, the white noise it floors");
    if (!(floor->array() >= 0).all())
      s.fail_key("averaging_floor_nT", "must be zero or positive on every axis (nT)");
    m.averaging_floor_nT = *floor;
  }
  return m;
}

FixtureProfile parse_fixture(const TomlSection& s) {
  s.allow_only({"outputs", "switch_s"});
  FixtureProfile f;
  if (s.number("switch_s")) {
    f.switch_s = positive_up_to(s, "switch_s", kMaxTimeoutMs / 1000.0, "s");
    f.switch_line = s.key_line("switch_s");
  }
  if (const auto outputs = s.section("outputs")) {
    for (const auto& name : outputs->keys()) {
      const int coil = int_in(*outputs, name, 0, 65535, true, 0);
      for (const auto& [other, address] : f.outputs) {
        if (address == coil) {
          outputs->fail_key(name, "coil " + std::to_string(coil) + " is already '" + other + "'");
        }
      }
      f.outputs[name] = coil;
    }
  }
  return f;
}

// lab_field = [x, y, z]; lab_field_uncertainty = N (every axis) or [ux, uy, uz], nT, 1 sigma.
SiteField parse_site(const TomlSection& s) {
  s.allow_only({"lab_field", "lab_field_uncertainty"});
  SiteField site;
  site.line = s.key_line("lab_field");
  const auto field = s.numbers<3>("lab_field");
  if (!field) s.fail(s.line(), "site: missing required key 'site.lab_field' ([x, y, z] in nT)");
  site.lab_field_nT = {(*field)[0], (*field)[1], (*field)[2]};
  if (!site.lab_field_nT.allFinite() || site.lab_field_nT.norm() < 1000.0) {
    s.fail_key("lab_field", "must be the lab's field in nT (|B| of at least 1000 nT)");
  }
  if (const auto u = per_axis(s, "lab_field_uncertainty")) site.uncertainty_nT = *u;
  if (!(site.uncertainty_nT.array() >= 0).all() || !site.uncertainty_nT.allFinite()) {
    s.fail_key("lab_field_uncertainty", "must be zero or positive (nT, 1 sigma)");
  }
  return site;
}

// Two entries of one table sharing an address would make the map ambiguous.

}  // namespace rig::drivers::detail

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "rig/drivers/errors.h"
#include "rig/drivers/magnetic_truth.h"
#include "rig/drivers/toml_guard.h"
#include "toml_reader.h"

namespace rig::drivers {

using detail::TomlSection;

Eigen::Vector3d MagneticTruth::offset_at(double t) const {
  const double dt = t - reference_temperature_c;
  return offset_nt + dt * offset_tempco_nt_c + dt * dt * offset_tempco2_nt_c2;
}

Eigen::Vector3d MagneticTruth::scale_at(double t) const {
  const double dt = t - reference_temperature_c;
  return scale.cwiseProduct(Eigen::Vector3d::Ones() + dt * scale_tempco_per_c);
}

Eigen::Vector3d MagneticTruth::expected_field(const Eigen::Matrix3d& rotation, bool carrier) const {
  return expected_field(rotation, carrier, temperature_c);
}

Eigen::Vector3d MagneticTruth::expected_field(const Eigen::Matrix3d& rotation, bool carrier,
                                              double t) const {
  const Eigen::Vector3d f = rotation.transpose() * lab_field_nt;
  const Eigen::Vector3d cf = non_orthogonality * f;
  const Eigen::Vector3d inner =
      carrier ? Eigen::Vector3d(soft_iron * (cf + hard_iron_nt) + hard_iron_nt) : cf;
  return scale_at(t).asDiagonal() * inner + offset_at(t);
}

Eigen::Matrix3d non_orthogonality_from_angles(double a_deg, double b_deg, double c_deg) {
  constexpr double kRad = std::numbers::pi / 180.0;
  const double sa = std::sin(a_deg * kRad);
  const double sb = std::sin(b_deg * kRad);
  const double sc = std::sin(c_deg * kRad);
  Eigen::Matrix3d c;
  c << 1.0, 0.0, 0.0,                     //
      sa, std::sqrt(1.0 - sa * sa), 0.0,  //
      sb, sc, std::sqrt(1.0 - sb * sb - sc * sc);
  return c;
}

Eigen::Matrix3d soft_iron_from_dipole(const Eigen::Vector3d& position_m, double volume_m3,
                                      const Eigen::Vector3d& susceptibility) {
  const double r = position_m.norm();
  const Eigen::Vector3d u = position_m / r;
  const double k = volume_m3 / (4.0 * std::numbers::pi * r * r * r);
  return Eigen::Matrix3d::Identity() +
         k * (3.0 * u * u.transpose() - Eigen::Matrix3d::Identity()) * susceptibility.asDiagonal();
}

MagneticTruth default_truth() {
  MagneticTruth t;
  t.non_orthogonality = non_orthogonality_from_angles(0.05, -0.03, 0.04);
  t.soft_iron << 1.012, 0.004, -0.003,  //
      0.002, 1.018, 0.006,              //
      -0.004, 0.003, 1.009;
  return t;
}

namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

Eigen::Matrix3d matrix(const TomlSection& s, std::string_view key) {
  const toml::node* node = s.table().get(key);
  const toml::array* rows = node ? node->as_array() : nullptr;
  Eigen::Matrix3d m;
  if (!rows || rows->size() != 3) s.fail_key(key, "must be a 3x3 array of numbers");
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::array* row = (*rows)[i].as_array();
    if (!row || row->size() != 3) s.fail_key(key, "must be a 3x3 array of numbers");
    for (std::size_t j = 0; j < 3; ++j) {
      const auto v = (*row)[j].value<double>();
      if (!v) s.fail_key(key, "must be a 3x3 array of numbers");
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = *v;
    }
  }
  return m;
}

double positive(const TomlSection& s, std::string_view key, double fallback, bool zero_ok) {
  const double v = s.number(key).value_or(fallback);
  if (v < 0.0 || (!zero_ok && v == 0.0)) s.fail_key(key, "must be positive");
  return v;
}

}  // namespace

MagneticTruth parse_truth(const std::string& text, const std::string& source_name) {
  const toml::table root = detail::parse_toml(text, source_name);
  const TomlSection s(root, "", source_name);
  s.allow_only({"field", "sensor", "carrier", "turntable", "chamber"});
  MagneticTruth t = default_truth();
  if (const auto f = s.section("field")) {
    f->allow_only({"lab"});
    if (const auto lab = f->numbers<3>("lab")) t.lab_field_nt = vec(*lab);
  }
  if (const auto sensor = s.section("sensor")) {
    sensor->allow_only({"offset", "scale", "non_orthogonality_deg", "c", "noise", "sample_rate",
                        "temperature", "reference_temperature", "offset_tempco", "offset_tempco2",
                        "scale_tempco_ppm"});
    if (const auto v = sensor->numbers<3>("offset")) t.offset_nt = vec(*v);
    if (const auto v = sensor->numbers<3>("scale")) t.scale = vec(*v);
    if (sensor->has("c") && sensor->has("non_orthogonality_deg")) {
      sensor->fail_key("c", "give either c or non_orthogonality_deg, not both");
    }
    if (const auto v = sensor->numbers<3>("non_orthogonality_deg")) {
      t.non_orthogonality = non_orthogonality_from_angles((*v)[0], (*v)[1], (*v)[2]);
    }
    if (sensor->has("c")) t.non_orthogonality = matrix(*sensor, "c");
    t.noise_nt = positive(*sensor, "noise", t.noise_nt, true);
    t.sample_rate_hz = positive(*sensor, "sample_rate", t.sample_rate_hz, false);
    t.temperature_c = sensor->number("temperature").value_or(t.temperature_c);
    t.reference_temperature_c =
        sensor->number("reference_temperature").value_or(t.reference_temperature_c);
    if (const auto v = sensor->numbers<3>("offset_tempco")) t.offset_tempco_nt_c = vec(*v);
    if (const auto v = sensor->numbers<3>("offset_tempco2")) t.offset_tempco2_nt_c2 = vec(*v);
    if (const auto v = sensor->numbers<3>("scale_tempco_ppm"))
      t.scale_tempco_per_c = 1e-6 * vec(*v);
  }
  if (const auto c = s.section("chamber")) {
    c->allow_only({"lag_s", "sensor_lag_s", "hunt", "hunt_period_s"});
    t.chamber_lag_s = positive(*c, "lag_s", t.chamber_lag_s, false);
    t.sensor_lag_s = positive(*c, "sensor_lag_s", t.sensor_lag_s, false);
    t.chamber_hunt_c = positive(*c, "hunt", t.chamber_hunt_c, true);
    t.chamber_hunt_period_s = positive(*c, "hunt_period_s", t.chamber_hunt_period_s, false);
  }
  if (const auto c = s.section("carrier")) {
    c->allow_only({"output", "hard_iron", "soft_iron", "dipole"});
    t.carrier_output = c->string("output").value_or(t.carrier_output);
    if (const auto v = c->numbers<3>("hard_iron")) t.hard_iron_nt = vec(*v);
    if (c->has("soft_iron") && c->has("dipole")) {
      c->fail_key("dipole", "give either soft_iron or dipole, not both");
    }
    if (c->has("soft_iron")) t.soft_iron = matrix(*c, "soft_iron");
    if (const auto d = c->section("dipole")) {
      d->allow_only({"position", "volume", "susceptibility"});
      const auto p = d->numbers<3>("position");
      if (!p) d->fail(d->line(), "missing required key 'carrier.dipole.position'");
      if (vec(*p).norm() <= 0.0) d->fail_key("position", "must not be the sensor's position");
      const double volume = positive(*d, "volume", 0.0, false);
      const auto sus = d->numbers<3>("susceptibility");
      if (!sus) d->fail(d->line(), "missing required key 'carrier.dipole.susceptibility'");
      t.soft_iron = soft_iron_from_dipole(vec(*p), volume, vec(*sus));
    }
  }
  if (const auto tt = s.section("turntable")) {
    tt->allow_only({"angle_noise", "start", "attitude_offset"});
    t.angle_noise_deg = positive(*tt, "angle_noise", t.angle_noise_deg, true);
    if (const auto v = tt->numbers<3>("start")) t.start_attitude_deg = *v;
    if (const auto v = tt->numbers<3>("attitude_offset")) t.attitude_offset_deg = *v;
  }
  return t;
}

MagneticTruth load_truth(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProfileError(path.string(), 0, "cannot open the truth file");
  return parse_truth(read_toml_text(in), path.string());
}

}  // namespace rig::drivers

#include "rig/app/run/probe.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "rig/app/run/turntable_actions.h"
#include "rig/drivers/modbus_devices.h"

namespace rig::app {

namespace {

// Mean, sample standard deviation and mean total of readings (the sensor's or the reference's).
template <typename Probed>
void add_mean_and_spread(Probed& p) {
  const auto& readings = p.readings;
  const double n = static_cast<double>(readings.size());
  for (const auto& r : readings) {
    for (std::size_t k = 0; k < 3; ++k) p.mean_nT[k] += r.field_nt[k] / n;
    p.total_mean_nT += std::hypot(r.field_nt[0], r.field_nt[1], r.field_nt[2]) / n;
  }
  for (const auto& r : readings)
    for (std::size_t k = 0; k < 3; ++k)
      p.stddev_nT[k] += (r.field_nt[k] - p.mean_nT[k]) * (r.field_nt[k] - p.mean_nT[k]);
  for (auto& v : p.stddev_nT) v = readings.size() > 1 ? std::sqrt(v / (n - 1.0)) : 0.0;
}

void add_statistics(ProbeResult& p) {
  add_mean_and_spread(p);
  const auto& readings = p.readings;
  std::vector<double> axis(readings.size());
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < readings.size(); ++i) axis[i] = readings[i].field_nt[k];
    p.allan[k] = solver::allan_deviation(axis);
    p.noise[k] = solver::axis_noise(p.allan[k]);
  }
}

nlohmann::json noise_json(const ProbeResult& p) {
  nlohmann::json axes = nlohmann::json::array();
  for (std::size_t k = 0; k < 3; ++k) {
    nlohmann::json curve = nlohmann::json::array();
    for (const auto& point : p.allan[k])
      curve.push_back({{"samples", point.samples}, {"deviation_nT", point.deviation}});
    axes.push_back({{"white_nT", p.noise[k].white},
                    {"averaging_floor_nT", p.noise[k].floor},
                    {"floor_samples", p.noise[k].floor_samples},
                    {"allan_deviation", curve}});
  }
  return axes;
}

}  // namespace

ProbeResult probe_rig(const drivers::RigProfile& profile, int samples) {
  ProbeResult p;
  p.rig = profile.name;
  auto turntable = drivers::make_turntable(profile);
  turntable->connect();
  p.turntable = turntable->status();
  p.status_sources = drivers::status_sources(profile.turntable);

  auto magnetometer = drivers::make_magnetometer(profile);
  magnetometer->connect();
  for (int i = 0; i < samples; ++i) p.readings.push_back(magnetometer->read());
  add_statistics(p);

  if (auto reference = drivers::make_reference_magnetometer(profile)) {
    reference->connect();
    ReferenceProbe r;
    for (int i = 0; i < samples; ++i) r.readings.push_back(reference->read());
    add_mean_and_spread(r);
    p.reference = std::move(r);
  }
  if (auto chamber = drivers::make_chamber(profile)) {
    chamber->connect();
    p.chamber = chamber->read();
  }

  auto fixture = drivers::make_fixture(profile);
  for (const auto& name : fixture->outputs()) p.fixture.emplace_back(name, fixture->get(name));
  return p;
}

nlohmann::json probe_json(const ProbeResult& p) {
  nlohmann::json samples = nlohmann::json::array();
  for (const auto& r : p.readings) {
    samples.push_back({{"field_nT", r.field_nt},
                       {"temperature_C", r.temperature_c ? nlohmann::json(*r.temperature_c)
                                                         : nlohmann::json(nullptr)}});
  }
  nlohmann::json fixture = nlohmann::json::object();
  for (const auto& [name, on] : p.fixture) fixture[name] = on;
  nlohmann::json sources = nlohmann::json::object();
  for (const auto& f : p.status_sources) sources[f.flag] = f.source;
  nlohmann::json reference = nullptr;
  if (p.reference) {
    reference = {{"samples", p.reference->readings.size()},
                 {"mean_nT", p.reference->mean_nT},
                 {"stddev_nT", p.reference->stddev_nT},
                 {"total_mean_nT", p.reference->total_mean_nT}};
  }
  return {{"rig", p.rig},
          {"turntable", turntable_status_json(p.turntable)},
          {"magnetometer",
           {{"samples", samples},
            {"mean_nT", p.mean_nT},
            {"stddev_nT", p.stddev_nT},
            {"total_mean_nT", p.total_mean_nT},
            {"noise", noise_json(p)}}},
          {"reference_magnetometer", reference},
          {"chamber", p.chamber ? nlohmann::json{{"measured_C", p.chamber->measured_c},
                                                 {"setpoint_C", p.chamber->setpoint_c}}
                                : nlohmann::json(nullptr)},
          {"fixture", fixture},
          {"status_sources", sources}};
}

}  // namespace rig::app

// Runs at temperature points against the simulator's chamber over Modbus, for the thermal fit's
// tests (issue 31): a quick chamber (30 C/min, lags of 10 and 15 s) so that each point soaks in
// a few real seconds at --speed 100, and a sensor with the tempcos.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>

#include "rig/db/store.h"
#include "sim_run.h"

namespace rig::app::testing {

inline constexpr double kThermalSpeed = 100.0;

// 12 attitudes at each point, one phase: the attitude model against the profile's [site].
inline std::string thermal_procedure_text(const std::string& points) {
  std::ostringstream out;
  out << "name = \"thermal-fit\"\n\n[[phase]]\nname = \"reference\"\n\n"
      << "[sampling]\nsamples = 4\nrate_hz = 20.0\nsettle_s = 0.2\n\n"
      << "[temperature]\npoints = [" << points << "]\n"
      << "soak = { within_C = 0.3, for_min = 0.5 }\ntimeout_min = 20\n\n"
      << "[[generate]]\nkind = \"sphere\"\ncount = 12\n\n[fit]\nmodel = \"attitude\"\n";
  return out.str();
}

inline drivers::MagneticTruth thermal_truth(bool bent) {
  drivers::MagneticTruth truth = drivers::default_truth();
  truth.noise_nt = 1.0;
  truth.temperature_c = 20.0;
  truth.chamber_lag_s = 10.0;
  truth.sensor_lag_s = 15.0;
  truth.reference_temperature_c = 20.0;
  truth.offset_tempco_nt_c = {2.0, -1.5, 0.8};
  truth.scale_tempco_per_c = {30e-6, -20e-6, 10e-6};
  if (bent) truth.offset_tempco2_nt_c2 = {0.03, -0.02, 0.015};
  return truth;
}

// One run of the procedure above at `points` (e.g. "-20, 20, 60"); returns its session. With
// `drift`, the lab field drifts so, and the rig logs tests/data/reference-magnetometer.toml.
inline int64_t run_thermal_points(db::Store& store, const std::filesystem::path& dir,
                                  const std::string& points, bool bent, std::uint64_t seed,
                                  const std::optional<drivers::LabDriftOptions>& drift = {}) {
  drivers::SimOptions options;
  std::string text = drivers::load_default_profile().text;
  const std::string ramp = "ramp_C_per_min = 2.0";
  text.replace(text.find(ramp), ramp.size(), "ramp_C_per_min = 30.0");
  if (drift) {
    std::ifstream section(std::string(RIG_TEST_DATA_DIR) + "/reference-magnetometer.toml");
    text += "\n" + std::string(std::istreambuf_iterator<char>(section), {});
    options.drift = *drift;
  }
  options.profile = drivers::parse_profile(text, "quick-chamber.toml");
  options.truth = thermal_truth(bent);
  options.speed = kThermalSpeed;
  options.seed = seed;
  const auto file = dir / ("thermal-" + std::to_string(seed) + ".toml");
  std::ofstream(file) << thermal_procedure_text(points);
  const SimulatedRun run = run_on_simulator(store, options, file.string());
  EXPECT_EQ(run.result.outcome.status, db::SessionStatus::kCompleted) << run.result.outcome.reason;
  return run.session;
}

}  // namespace rig::app::testing

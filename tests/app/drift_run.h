// Runs with a reference magnetometer on a simulator whose lab field drifts (issue 28): the
// shipped profile with tests/data/reference-magnetometer.toml appended, a procedure of
// procedures/examples, on an ephemeral port.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "rig/app/common/profiles.h"
#include "rig/drivers/simulator.h"
#include "sim_run.h"

namespace rig::app::testing {

inline constexpr double kDriftSpeed = 50.0;

inline drivers::RigProfile reference_rig() {
  std::ifstream section(std::string(RIG_TEST_DATA_DIR) + "/reference-magnetometer.toml");
  std::stringstream text;
  text << drivers::load_default_profile().text << '\n' << section.rdbuf();
  return drivers::parse_profile(text.str(), "reference-rig.toml");
}

// procedures/examples/NAME.toml, seeded, run to completion.
inline int64_t run_with_reference(db::Store& store, const std::string& name,
                                  const drivers::LabDriftOptions& drift) {
  drivers::SimOptions options;
  options.profile = reference_rig();
  options.speed = kDriftSpeed;
  options.seed = 3;
  options.drift = drift;
  const SimulatedRun run =
      run_on_simulator(store, options, std::string(RIG_PROCEDURES_DIR) + "/" + name + ".toml");
  EXPECT_EQ(run.result.outcome.status, db::SessionStatus::kCompleted) << run.result.outcome.reason;
  return run.session;
}

}  // namespace rig::app::testing

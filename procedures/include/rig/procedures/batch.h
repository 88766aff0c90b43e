// A batch run (issue 29): several magnetometers on the table at once, a session each. The
// engine (run_engine.h, RunDevices::batch, read through RunDevices::batch_bus) samples every sensor
// still answering in the same at-rest window of each step and stores the step in every one's
// session in one transaction. A sensor that stops answering is said at once
// (RunOptions::on_notice), its session marked failed with why, and the run goes on with the others;
// a sensor whose block stays unstable has its step stored unstable, and only its own block is
// retaken.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rig/drivers/magnetometer_bus.h"

namespace rig::procedures {

struct BatchSensor {
  std::string slot;    // the rig profile's [[magnetometer]] name
  std::string serial;  // the sensor's, as its session's `sensor`
  int64_t session_id = 0;
  // Why it dropped out of this run (it stopped answering); its session is marked failed.
  std::optional<std::string> failed;
};

using BatchSensors = std::vector<BatchSensor>;

}  // namespace rig::procedures

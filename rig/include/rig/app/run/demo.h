// `rig demo`: a whole calibration against the simulator, start to report, in one call. The
// simulator serves on a free port of 127.0.0.1 for the run's length only.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "rig/app/common/profiles.h"
#include "rig/app/run/run.h"

namespace rig::app {

struct DemoRequest {
  RigChoice rig;  // the profile the simulator serves (its endpoint is the simulator's)
  double speed = 25.0;
  std::uint64_t seed = 1;
  std::filesystem::path procedure;  // empty: the shipped paper.toml
  // Where the session is kept; empty: a temporary directory removed before run_demo returns.
  std::filesystem::path database;
  std::string tool_version;
};

struct DemoResult {
  int64_t session_id = 0;
  RunResult run;
  std::optional<std::filesystem::path> kept;  // the database, when `database` was given
};

DemoResult run_demo(const DemoRequest& request, const procedures::StopRequest& stop,
                    RunObserver& observer);

}  // namespace rig::app

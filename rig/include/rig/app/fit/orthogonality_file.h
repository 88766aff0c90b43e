// --orthogonality FILE: the sensor's non-orthogonality matrix C (paper eq. 4), as TOML:
//   C = [[1.0, 0.0012, -0.0004], [0.0, 1.0, 0.0021], [0.0, 0.0, 1.0]]
#pragma once

#include <string>

#include "rig/solver/reading.h"

namespace rig::app {

// Throws std::invalid_argument "file:line: what is wrong" (exit 2).
solver::Mat3 read_orthogonality_file(const std::string& path);

}  // namespace rig::app

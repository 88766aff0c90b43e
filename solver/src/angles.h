// Degrees and radians, for the files that convert between them. One definition, so that the
// files can share a unity batch (cmake/RigCompileTime.cmake).
#pragma once

#include <numbers>

namespace rig::solver::internal {

inline constexpr double kDeg = 180.0 / std::numbers::pi;  // degrees per radian
inline constexpr double kRad = std::numbers::pi / 180.0;  // radians per degree

}  // namespace rig::solver::internal

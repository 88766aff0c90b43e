#include "rig/app/common/display_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rig/drivers/errors.h"

namespace rig::app {

std::string duration_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  return text;
}

std::string angle_text(double deg, const drivers::AxisLimits& limits, int decimals) {
  // Rounded first, so that 359.999 is not printed as 360.00 and -0.001 not as -0.00.
  const double unit = std::pow(10.0, decimals);
  double shown = std::round(deg * unit);
  if (limits.continuous) {
    const double turn = 360.0 * unit;
    shown = std::fmod(shown, turn);
    if (shown < 0) shown += turn;
  }
  shown /= unit;
  if (shown == 0) shown = 0.0;  // -0.0 too: printed without its sign
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, shown);
  return text;
}

std::string attitude_text(const drivers::Attitude& attitude,
                          const std::array<drivers::AxisLimits, 3>& limits, int decimals) {
  return "(" + angle_text(attitude.phi_deg, limits[0], decimals) + ", " +
         angle_text(attitude.gamma_deg, limits[1], decimals) + ", " +
         angle_text(attitude.theta_deg, limits[2], decimals) + ")";
}

std::string angles_text(const solver::Attitude& attitude,
                        const std::array<drivers::AxisLimits, 3>& limits, int decimals) {
  return angle_text(attitude.phi_deg, limits[0], decimals) + " " +
         angle_text(attitude.gamma_deg, limits[1], decimals) + " " +
         angle_text(attitude.theta_deg, limits[2], decimals);
}

std::array<drivers::AxisLimits, 3> session_axes(const db::SessionRecord& session) {
  if (!session.rig_profile) return {};
  try {
    return drivers::parse_profile(*session.rig_profile, "stored profile").turntable.limits;
  } catch (const drivers::ProfileError&) {
    return {};  // a profile of an older rig that no longer parses: shown as stored
  }
}

}  // namespace rig::app

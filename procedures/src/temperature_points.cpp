#include "rig/procedures/temperature_points.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "temperature_plan.h"

namespace rig::procedures {

std::string point_label(const std::string& label, double point_c) {
  std::ostringstream out;
  out << label << '@' << point_c << 'C';
  return out.str();
}

std::optional<double> label_point(const std::string& label) {
  const auto at = label.rfind('@');
  if (at == std::string::npos || label.size() < at + 3 || label.back() != 'C') return std::nullopt;
  const std::string number = label.substr(at + 1, label.size() - at - 2);
  std::istringstream in(number);
  double point = 0.0;
  if (!(in >> point) || !in.eof()) return std::nullopt;
  return point;
}

double soak_estimate_s(const drivers::ChamberProfile& chamber, double from_c, double to_c,
                       const drivers::SoakRule& rule) {
  // The same model as the simulator's chamber (a ramp-limited target, the air lagging it, the
  // sensor lagging the air), integrated in steps of a fiftieth of the shorter lag, until the
  // air and the sensor are both inside the band for good: once the ramp is over, both only
  // approach the point, so the first time both are inside (past the ramp) is that time.
  const double ramp = chamber.ramp_c_per_min / 60.0;
  const double h = std::min(chamber.lag_s, chamber.sensor_lag_s) / 50.0;
  const double ramp_s = std::abs(to_c - from_c) / ramp;
  double target = from_c, air = from_c, sensor = from_c, t = 0.0;
  const double limit_s = ramp_s + 50.0 * (chamber.lag_s + chamber.sensor_lag_s);
  while (t < limit_s) {
    const bool inside =
        std::abs(air - to_c) <= rule.within_c && std::abs(sensor - to_c) <= rule.within_c;
    if (inside && t >= ramp_s) break;
    target += std::clamp(to_c - target, -ramp * h, ramp * h);
    air += (target - air) * -std::expm1(-h / chamber.lag_s);
    sensor += (air - sensor) * -std::expm1(-h / chamber.sensor_lag_s);
    t += h;
  }
  return t + static_cast<double>(rule.hold.count());
}

namespace internal {

void plan_temperature(const Procedure& procedure, const drivers::RigProfile& profile, Plan& plan,
                      Problems& errors, Problems& warnings) {
  if (!procedure.temperature) return;
  const TemperaturePlan& t = *procedure.temperature;
  if (!profile.chamber) {
    errors.add(t.line, "[temperature] needs a thermal chamber, and rig '" + profile.name +
                           "' has none: add [chamber] to the rig profile");
    return;
  }
  const drivers::ChamberProfile& chamber = *profile.chamber;
  for (double point : t.points_c) {
    if (!chamber.allows(point)) {
      std::ostringstream why;
      why << "temperature point " << point << " C is outside the chamber's " << chamber.min_c
          << " .. " << chamber.max_c << " C (rig profile, [chamber])";
      errors.add(t.line, why.str());
    }
  }
  plan.temperature = t;
  plan.soak = chamber.soak;
  if (t.within_c) plan.soak.within_c = *t.within_c;
  if (t.hold) plan.soak.hold = *t.hold;
  // Every phase at every point, and the soak before each point.
  TimeEstimate per_point = plan.total;
  TimeEstimate total;
  double from = kRoomTemperatureC;
  for (double point : t.points_c) {
    total += per_point;
    const double soak_s = soak_estimate_s(chamber, from, point, plan.soak);
    total.soak_s += soak_s;
    if (soak_s > static_cast<double>(t.timeout.count())) {
      std::ostringstream why;
      why << "the soak at " << point << " C takes about " << std::lround(soak_s / 60.0)
          << " min from " << from << " C (the chamber's ramp and lags), more than timeout_min = "
          << std::lround(static_cast<double>(t.timeout.count()) / 60.0)
          << ": the run would stop there";
      warnings.add(t.line, why.str());
    }
    from = point;
  }
  plan.total = total;
}

}  // namespace internal

}  // namespace rig::procedures

// RunEngine::soak (run_engine.h): a temperature point's setpoint, and the wait for its soak rule
// (issue 31). Both the chamber's air and the sensor's own temperature register must be inside
// the rule's band for its whole hold, without a break; a sensor without a temperature register
// is judged by the air alone, and the event log says so. The table is at rest meanwhile.
#include <cmath>
#include <sstream>
#include <thread>

#include "rig/drivers/errors.h"
#include "rig/procedures/run_engine.h"

namespace rig::procedures {

namespace {

using Clock = drivers::Clock;

std::string fixed(double v, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}

std::string rule_text(const drivers::SoakRule& rule) {
  return "within " + fixed(rule.within_c, 2) + " C for " +
         fixed(static_cast<double>(rule.hold.count()) / 60.0, 1) + " min";
}

}  // namespace

void RunEngine::soak(int64_t session_id, double point_c) {
  if (!devices_.chamber) {
    throw std::invalid_argument("a temperature point needs the rig profile's [chamber]");
  }
  drivers::Chamber& chamber = *devices_.chamber;
  const drivers::SoakRule& rule = options_.soak;
  const auto scaled = [&](auto d) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(d) /
                                                       options_.time_scale);
  };
  const std::string point = fixed(point_c, 1) + " C";
  devices_.turntable.stop();  // nothing moves while the chamber settles
  chamber.set_setpoint(point_c);
  store_.add_event(session_id, "chamber", "setpoint " + point + "; soak rule " + rule_text(rule));
  const auto start = Clock::now();
  const auto deadline = start + scaled(options_.soak_timeout);
  const auto hold = scaled(rule.hold);
  // Since when both have been inside the band without a break (held: they are).
  bool held = false;
  Clock::time_point inside_since{};
  std::optional<std::pair<Clock::time_point, double>> last;
  double rate_c_min = 0.0;
  bool told_no_sensor = false;
  std::optional<Clock::time_point> told;  // the last progress report
  for (;;) {
    if (stop_.stop_requested()) {
      if (options_.on_notice) options_.on_notice("stopping the soak at " + point + " now");
      throw SoakStopped{point_c};
    }
    const drivers::ChamberReading air = chamber.read();
    const std::optional<double> sensor = devices_.magnetometer.read().temperature_c;
    const auto now = Clock::now();
    if (!sensor && !told_no_sensor) {
      store_.add_event(session_id, "chamber",
                       "the magnetometer reports no temperature: the soak judges the air alone");
      told_no_sensor = true;
    }
    // In the rig's own time (a simulator's seconds at its speed), per minute.
    if (last && now > last->first) {
      const double minutes =
          std::chrono::duration<double>(now - last->first).count() * options_.time_scale / 60.0;
      rate_c_min = (air.measured_c - last->second) / minutes;
    }
    last = {now, air.measured_c};
    const bool inside = std::abs(air.measured_c - point_c) <= rule.within_c &&
                        (!sensor || std::abs(*sensor - point_c) <= rule.within_c);
    if (inside && !held) inside_since = now;
    held = inside;
    if (held && now - inside_since >= hold) {
      store_.add_event(session_id, "soaked",
                       point + ": air " + fixed(air.measured_c, 2) + " C" +
                           (sensor ? ", sensor " + fixed(*sensor, 2) + " C" : "") + ", " +
                           rule_text(rule));
      return;
    }
    std::string state = "soaking at " + point + ": air " + fixed(air.measured_c, 2) + " C";
    if (sensor) state += ", sensor " + fixed(*sensor, 2) + " C";
    state += ", " + fixed(rate_c_min, 2) + " C/min; ";
    if (held) {
      const double left =
          std::chrono::duration<double>(hold - (now - inside_since)).count() * options_.time_scale;
      state += "inside the band, " + fixed(left / 60.0, 1) + " min more to hold";
    } else {
      state += "not yet " + rule_text(rule);
    }
    if (now >= deadline) {
      throw drivers::DeviceError(
          "chamber", "soak", std::nullopt,
          "did not soak at " + point + " within the procedure's timeout of " +
              fixed(static_cast<double>(options_.soak_timeout.count()) / 60.0, 1) +
              " min (rule: " + rule_text(rule) + "); last: " + state.substr(state.find("air")) +
              "; nothing was sampled at this point");
    }
    // Said every ten seconds of the rig's time: a soak of an hour is a few hundred lines.
    if (!told || now - *told >= scaled(std::chrono::seconds(10))) {
      enter(RunState::kSoaking, state);
      told = now;
    }
    std::this_thread::sleep_until(std::min(deadline, now + scaled(options_.soak_poll)));
  }
}

std::optional<double> RunEngine::chamber_air(const RunPhase& phase) {
  if (!phase.temperature_c || !devices_.chamber) return std::nullopt;
  return devices_.chamber->read().measured_c;
}

}  // namespace rig::procedures

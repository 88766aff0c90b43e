#include "thermal_chamber.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rig::drivers::sim {

namespace {

// Over one step the input of each lag moves linearly (the ramp, or the air between its two
// ends), and a first-order lag driven by a ramp of slope q has the exact solution
//   y(t + h) = u(t + h) - q tau + (y(t) - u(t) + q tau) e^(-h / tau).
double lag_step(double y, double u0, double u1, double h, double tau) {
  const double q = (u1 - u0) / h;
  return u1 - q * tau + (y - u0 + q * tau) * std::exp(-h / tau);
}

}  // namespace

ThermalChamber::ThermalChamber(const ChamberProfile& profile, const MagneticTruth& truth)
    : ramp_c_per_s_(profile.ramp_c_per_min / 60.0),
      lag_s_(truth.chamber_lag_s),
      sensor_lag_s_(truth.sensor_lag_s),
      hunt_c_(truth.chamber_hunt_c),
      hunt_period_s_(truth.chamber_hunt_period_s),
      setpoint_c_(truth.temperature_c),
      target_c_(truth.temperature_c),
      air_c_(truth.temperature_c),
      sensor_c_(truth.temperature_c) {}

void ThermalChamber::set_setpoint(double setpoint_c, double now) {
  advance(now);
  setpoint_c_ = setpoint_c;
}

double ThermalChamber::air(double now) {
  advance(now);
  return air_c_ + hunt(now);
}

double ThermalChamber::hunt(double t) const {
  return hunt_c_ * std::sin(2.0 * std::numbers::pi * t / hunt_period_s_);
}

double ThermalChamber::sensor(double now) {
  advance(now);
  return sensor_c_;
}

void ThermalChamber::advance(double now) {
  // Steps of a twentieth of the shorter lag: hours of simulated time cost a few hundred steps,
  // and the air, linear within a step only approximately, drives the sensor within 0.1 %.
  const double step = std::min(lag_s_, sensor_lag_s_) / 20.0;
  while (time_ < now) {
    const double h = std::min(step, now - time_);
    const double ramp = ramp_c_per_s_ * h;
    const double target = target_c_ + std::clamp(setpoint_c_ - target_c_, -ramp, ramp);
    const double air = lag_step(air_c_, target_c_, target, h, lag_s_);
    sensor_c_ = lag_step(sensor_c_, air_c_ + hunt(time_), air + hunt(time_ + h), h, sensor_lag_s_);
    air_c_ = air;
    target_c_ = target;
    time_ += h;
  }
}

}  // namespace rig::drivers::sim

#include "axis_motion.h"

#include <algorithm>
#include <cmath>

namespace rig::drivers::sim {

void AxisMotion::start(double target_deg, double rate_deg_s, double accel_deg_s2, double now_s) {
  from_ = position(now_s);
  to_ = target_deg;
  t0_ = now_s;
  accel_ = accel_deg_s2;
  const double distance = std::abs(to_ - from_);
  if (distance * accel_ < rate_deg_s * rate_deg_s) {  // triangle: never reaches the rate
    t_acc_ = std::sqrt(distance / accel_);
    peak_ = accel_ * t_acc_;
    total_ = 2.0 * t_acc_;
  } else {
    t_acc_ = rate_deg_s / accel_;
    peak_ = rate_deg_s;
    total_ = 2.0 * t_acc_ + (distance - rate_deg_s * t_acc_) / rate_deg_s;
  }
}

void AxisMotion::halt(double now_s) {
  const double here = position(now_s);
  from_ = to_ = here;
  total_ = 0.0;
  t0_ = now_s;
}

double AxisMotion::position(double now_s) const {
  const double tau = std::clamp(now_s - t0_, 0.0, total_);
  const double sign = to_ >= from_ ? 1.0 : -1.0;
  double travelled = 0.0;
  if (tau < t_acc_) {
    travelled = 0.5 * accel_ * tau * tau;
  } else if (tau < total_ - t_acc_) {
    travelled = 0.5 * accel_ * t_acc_ * t_acc_ + peak_ * (tau - t_acc_);
  } else {
    const double left = total_ - tau;
    travelled = std::abs(to_ - from_) - 0.5 * accel_ * left * left;
  }
  if (tau >= total_) return to_;
  return from_ + sign * travelled;
}

}  // namespace rig::drivers::sim

// The simulated thermal chamber (issue 31), without any I/O. Times are simulated seconds, so
// `rig sim --speed` scales thermal time as it scales motion.
//
// The controller walks its internal target from where it was toward the written setpoint at
// most ramp_c_per_min; the air follows that target with a first-order lag (chamber_lag_s), and
// hunts around it by chamber_hunt_c when the truth says so (a chamber that never settles); the
// sensor, inside, follows the air with its own first-order lag (sensor_lag_s):
//   dA/dt = (target - A) / lag,   dS/dt = (A - S) / sensor_lag
// integrated exactly over steps short against both lags.
#pragma once

#include "rig/drivers/magnetic_truth.h"
#include "rig/drivers/profile.h"

namespace rig::drivers::sim {

class ThermalChamber {
 public:
  ThermalChamber(const ChamberProfile& profile, const MagneticTruth& truth);

  void set_setpoint(double setpoint_c, double now);
  double setpoint() const { return setpoint_c_; }
  double air(double now);     // the chamber's measured (noise-free) air temperature
  double sensor(double now);  // the sensor's own temperature

 private:
  void advance(double now);
  double hunt(double t) const;  // the air's swing around its lagged value

  double ramp_c_per_s_;
  double lag_s_;
  double sensor_lag_s_;
  double hunt_c_;
  double hunt_period_s_;
  double setpoint_c_;
  double target_c_;  // the ramped setpoint
  double air_c_;
  double sensor_c_;
  double time_ = 0.0;
};

}  // namespace rig::drivers::sim

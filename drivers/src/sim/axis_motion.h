// One simulated turntable axis: a trapezoidal velocity profile (accelerate at a, cruise at v,
// decelerate at a; a triangle when the move is too short to reach v), evaluated in closed form
// at any simulated time so that motion does not depend on how often clients poll.
// Simplification: a new move or a stop starts from rest at the current position.
#pragma once

namespace rig::drivers::sim {

class AxisMotion {
 public:
  explicit AxisMotion(double position_deg = 0.0) : from_(position_deg), to_(position_deg) {}

  void start(double target_deg, double rate_deg_s, double accel_deg_s2, double now_s);
  void halt(double now_s);  // stays where it is at now_s
  double position(double now_s) const;
  bool moving(double now_s) const { return now_s < t0_ + total_; }
  double target() const { return to_; }
  double duration() const { return total_; }

 private:
  double from_;
  double to_;
  double t0_ = 0.0;
  double accel_ = 1.0;
  double peak_ = 0.0;   // peak velocity reached
  double t_acc_ = 0.0;  // time accelerating (= time decelerating)
  double total_ = 0.0;  // whole move
};

}  // namespace rig::drivers::sim

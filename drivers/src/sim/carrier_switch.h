// The simulated fixture's carrier (issue 27): a coil write starts the switch, and the sensor
// sees the new state only once the profile's `[fixture] switch_s` has passed (simulated
// seconds), as a slide that takes that long to move the carrier in or out. Without a switch
// time it follows the coil at once, as before.
#pragma once

namespace rig::drivers::sim {

class CarrierSwitch {
 public:
  explicit CarrierSwitch(double switch_s) : switch_s_(switch_s) {}

  void command(bool present, double now) {
    if (present == target_) return;  // a rewrite of the same state restarts nothing
    present_ = at(now);
    target_ = present;
    done_at_ = now + switch_s_;
  }
  bool at(double now) const { return now >= done_at_ ? target_ : present_; }
  bool commanded() const { return target_; }

 private:
  double switch_s_;
  bool present_ = false;
  bool target_ = false;
  double done_at_ = 0.0;
};

}  // namespace rig::drivers::sim

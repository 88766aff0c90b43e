// The simulated rig's physics and state, without any I/O: the turntable (three AxisMotion,
// enable, homing, limits, fault and e-stop), the magnetometer (MagneticTruth sampled at its
// rate, seeded noise) and the carrier fixture. Times are simulated seconds.
//
// Turntable lifecycle (one state, changed only in set_mode()):
//   kDisabled --enable--> kEnabled --fault--> kFaulted --reset--> kEnabled
//   any --estop--> kEstopped --reset--> kDisabled;  kEnabled --disable--> kDisabled
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <random>

#include "axis_motion.h"
#include "carrier_switch.h"
#include "rig/drivers/lab_drift.h"
#include "rig/drivers/magnetic_truth.h"
#include "rig/drivers/profile.h"
#include "rig/drivers/simulator.h"
#include "sensor_slots.h"
#include "thermal_chamber.h"

namespace rig::drivers::sim {

// Values of the fault_code register.
inline constexpr std::uint16_t kFaultNone = 0;
inline constexpr std::uint16_t kFaultLimit = 1;       // target outside the axis limits
inline constexpr std::uint16_t kFaultNotEnabled = 2;  // motion commanded while disabled
inline constexpr std::uint16_t kFaultNotHomed = 3;    // move before homing
inline constexpr std::uint16_t kFaultBadCommand = 4;  // unknown command value
inline constexpr std::uint16_t kFaultInjected = 9;    // fault injection
inline constexpr std::uint16_t kFaultWatchdog = kWatchdogFaultCode;  // 0x57, no heartbeat

class SimRig {
 public:
  enum class Mode { kDisabled, kEnabled, kFaulted, kEstopped };

  struct AxisState {
    double measured_deg = 0.0;
    bool moving = false;
    bool in_position = false;
    bool homed = false;
    bool limit = false;
  };
  struct State {
    Mode mode = Mode::kDisabled;
    std::uint16_t fault_code = kFaultNone;
    std::array<AxisState, 3> axes;
  };
  using Sample = SensorSample;

  SimRig(const RigProfile& profile, const MagneticTruth& truth, std::uint64_t seed);

  // `c`: none for a code the profile does not know (the table faults, kFaultBadCommand).
  void command(std::optional<TableCommand> c, const Attitude& target,
               const std::array<double, 3>& rates, double now);
  // The carrier as the sensor sees it at `now`: the last command once the switch time passed.
  void set_carrier(bool present, double now) { carrier_.command(present, now); }
  bool carrier(double now) const { return carrier_.at(now); }
  void raise_fault(std::uint16_t code, double now);
  void raise_estop(double now);
  // Device faults that do not raise the fault bit. Each hits the next move of `axis`:
  // stuck: the axis reaches its target but keeps reporting "moving" until a reset or home;
  // short: the axis stops kShortByDeg short of its target and reports "in position" there.
  void arm_stuck(std::size_t axis) { stuck_armed_.at(axis) = true; }
  void arm_short(std::size_t axis) { short_armed_.at(axis) = true; }
  static constexpr double kShortByDeg = 2.0;
  void set_noise(double noise_nt) { truth_.noise_nt = noise_nt; }
  // The profile's further magnetometers (sensor_slots.h); slot 0 is the one above.
  std::size_t slots() const noexcept { return slots_.size(); }
  void set_noise(std::size_t slot, double noise_nt);
  const Sample& sample(std::size_t slot, double now);
  Eigen::Vector3d expected_field(std::size_t slot, const Attitude& attitude, bool carrier) const;
  // The lab field's drift (lab_drift.h), added to the field the sensor sees; none by default.
  void set_drift(LabDrift drift) { drift_ = std::move(drift); }
  LabDrift& drift() { return drift_; }

  State state(double now);           // measured angles carry encoder noise
  const Sample& sample(double now);  // a new sample each 1/rate seconds
  Attitude true_attitude(double now) const;
  // Where the sensor is at the table's `table` angles: with the truth's attitude_offset_deg.
  Attitude sensed_attitude(const Attitude& table) const;
  bool any_moving(double now) const;  // without the encoder noise state() draws
  Eigen::Vector3d expected_field(const Attitude& attitude, bool carrier) const;
  Mode mode() const { return mode_; }
  // The thermal chamber, when the profile has one; without it the sensor stays at the truth's
  // temperature_c.
  std::optional<ThermalChamber>& chamber() { return chamber_; }
  double sensor_temperature(double now);

 private:
  void set_mode(Mode next) { mode_ = next; }
  void halt_all(double now);
  void update(double now);  // homing completes when its motion ends

  TurntableProfile table_;
  KinematicChain chain_;
  MagneticTruth truth_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_noise_{0.0, 1.0};
  std::array<AxisMotion, 3> axes_;
  std::array<bool, 3> homed_{};
  std::array<bool, 3> homing_{};
  std::array<bool, 3> has_target_{};
  std::array<bool, 3> limit_{};
  std::array<bool, 3> stuck_armed_{};
  std::array<bool, 3> short_armed_{};
  std::array<bool, 3> stuck_{};
  Mode mode_ = Mode::kDisabled;
  std::uint16_t fault_code_ = kFaultNone;
  CarrierSwitch carrier_;
  Sample sample_;
  bool sampled_ = false;
  SensorSlots slots_;
  Eigen::Matrix3d mounting_ = Eigen::Matrix3d::Identity();  // the first slot's
  LabDrift drift_;
  std::optional<ThermalChamber> chamber_;
};

}  // namespace rig::drivers::sim

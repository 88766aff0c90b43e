#include "sim_rig.h"

#include <algorithm>
#include <cmath>

#include "rig/drivers/kinematics.h"

namespace rig::drivers::sim {

SimRig::SimRig(const RigProfile& profile, const MagneticTruth& truth, std::uint64_t seed)
    : table_(profile.turntable),
      chain_(profile.kinematics),
      truth_(truth),
      rng_(seed),
      carrier_(profile.fixture.switch_s.value_or(0.0)),
      slots_(profile, truth, seed) {
  if (!profile.magnetometers.empty()) mounting_ = profile.magnetometers.front().mounting;
  for (std::size_t i = 0; i < 3; ++i) axes_[i] = AxisMotion(truth.start_attitude_deg[i]);
  if (profile.chamber) chamber_.emplace(*profile.chamber, truth);
}

double SimRig::sensor_temperature(double now) {
  return chamber_ ? chamber_->sensor(now) : truth_.temperature_c;
}

void SimRig::halt_all(double now) {
  for (std::size_t i = 0; i < 3; ++i) {
    axes_[i].halt(now);
    homing_[i] = false;
  }
}

void SimRig::raise_fault(std::uint16_t code, double now) {
  if (mode_ == Mode::kEstopped) return;
  halt_all(now);
  fault_code_ = code;
  set_mode(Mode::kFaulted);
}

void SimRig::raise_estop(double now) {
  halt_all(now);
  set_mode(Mode::kEstopped);
}

void SimRig::command(std::optional<TableCommand> c, const Attitude& target,
                     const std::array<double, 3>& rates, double now) {
  update(now);
  using enum TableCommand;
  if (!c) {
    raise_fault(kFaultBadCommand, now);
  } else if (*c == kStop) {
    halt_all(now);
  } else if (*c == kReset) {
    if (mode_ == Mode::kFaulted) set_mode(Mode::kEnabled);
    if (mode_ == Mode::kEstopped) set_mode(Mode::kDisabled);
    fault_code_ = kFaultNone;
    limit_ = {};
    stuck_ = {};
  } else if (*c == kEnable) {
    if (mode_ == Mode::kDisabled) set_mode(Mode::kEnabled);
  } else if (*c == kDisable) {
    halt_all(now);
    if (mode_ == Mode::kEnabled) set_mode(Mode::kDisabled);
  } else {
    if (mode_ != Mode::kEnabled) {
      if (mode_ == Mode::kDisabled) raise_fault(kFaultNotEnabled, now);
      return;  // faulted or e-stopped: motion is ignored until reset
    }
    const bool homing = *c == kHome;
    if (!homing && !(homed_[0] && homed_[1] && homed_[2])) {
      raise_fault(kFaultNotHomed, now);
      return;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (!homing && !table_.limits[i].allows(target[i])) {
        limit_[i] = true;
        raise_fault(kFaultLimit, now);
        return;
      }
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const AxisLimits& l = table_.limits[i];
      // A real controller clamps the rate; so does the simulator.
      const double rate =
          homing ? 0.5 * l.max_rate_deg_s
                 : (rates[i] > 0.0 ? std::min(rates[i], l.max_rate_deg_s) : l.max_rate_deg_s);
      // A continuous axis homes the short way, to the nearest whole turn (issue 26: from
      // 1368 degrees, 72 back, not 1368), as a controller with an index mark does.
      const double here = axes_[i].position(now);
      double goal = homing ? (l.continuous ? here - std::remainder(here, 360.0) : 0.0) : target[i];
      if (homing) stuck_[i] = false;
      if (!homing && short_armed_[i]) {
        short_armed_[i] = false;
        goal -= std::copysign(kShortByDeg, goal - here);
      }
      if (!homing && stuck_armed_[i]) {
        stuck_armed_[i] = false;
        stuck_[i] = true;
      }
      axes_[i].start(goal, rate, l.max_acceleration_deg_s2, now);
      homing_[i] = homing;
      if (homing) homed_[i] = false;
      has_target_[i] = true;
    }
  }
}

void SimRig::update(double now) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (homing_[i] && !axes_[i].moving(now)) {
      homing_[i] = false;
      homed_[i] = true;
      // Home is the reference: the heading counts from 0 again (a whole turn away is the same
      // attitude), so turns do not pile up from run to run.
      if (table_.limits[i].continuous) axes_[i] = AxisMotion(0.0);
    }
  }
}

SimRig::State SimRig::state(double now) {
  update(now);
  State s;
  s.mode = mode_;
  s.fault_code = fault_code_;
  for (std::size_t i = 0; i < 3; ++i) {
    AxisState& a = s.axes[i];
    const double position = axes_[i].position(now);
    a.measured_deg = position + truth_.angle_noise_deg * unit_noise_(rng_);
    a.moving = axes_[i].moving(now) || stuck_[i];
    a.in_position = has_target_[i] && !a.moving &&
                    std::abs(position - axes_[i].target()) <= table_.limits[i].in_position_deg;
    a.homed = homed_[i];
    a.limit = limit_[i];
  }
  return s;
}

Attitude SimRig::true_attitude(double now) const {
  return {axes_[0].position(now), axes_[1].position(now), axes_[2].position(now)};
}

Attitude SimRig::sensed_attitude(const Attitude& table) const {
  const auto& d = truth_.attitude_offset_deg;
  return {table.phi_deg + d[0], table.gamma_deg + d[1], table.theta_deg + d[2]};
}

bool SimRig::any_moving(double now) const {
  for (std::size_t i = 0; i < 3; ++i) {
    if (axes_[i].moving(now) || stuck_[i]) return true;
  }
  return false;
}

Eigen::Vector3d SimRig::expected_field(const Attitude& attitude, bool carrier) const {
  return truth_.expected_field(attitude_rotation(chain_, sensed_attitude(attitude)) * mounting_,
                               carrier);
}

const SimRig::Sample& SimRig::sample(double now) {
  const auto counter = static_cast<std::uint64_t>(std::floor(now * truth_.sample_rate_hz));
  if (!sampled_ || counter != sample_.counter) {
    // The sensor sees the attitude the table is physically at, through the profile's chain.
    // At the sensor's own temperature (the truth's o(T), S(T)), in the lab field of the moment
    // (its drift added, through the same model: magnetic_truth.h).
    const double temperature = sensor_temperature(now);
    const Eigen::Matrix3d rotation =
        attitude_rotation(chain_, sensed_attitude(true_attitude(now))) * mounting_;
    Eigen::Vector3d field = truth_.expected_field(rotation, carrier_.at(now), temperature);
    if (drift_.any()) {
      MagneticTruth moved = truth_;
      moved.lab_field_nt += drift_.at(now);
      field = moved.expected_field(rotation, carrier_.at(now), temperature);
    }
    for (Eigen::Index k = 0; k < 3; ++k) field(k) += truth_.noise_nt * unit_noise_(rng_);
    sample_.counter = counter;
    sample_.field_nt = field;
    sample_.temperature_c = temperature + truth_.temperature_noise_c * unit_noise_(rng_);
    sampled_ = true;
  }
  return sample_;
}

void SimRig::set_noise(std::size_t slot, double noise_nt) {
  if (slot == 0)
    set_noise(noise_nt);
  else
    slots_.set_noise(slot, noise_nt);
}

const SimRig::Sample& SimRig::sample(std::size_t slot, double now) {
  if (slot == 0) return sample(now);
  // Every slot sees the one drift of the lab field (a batch on a drifting day, issues 28, 29).
  const Eigen::Vector3d drift = drift_.any() ? drift_.at(now) : Eigen::Vector3d::Zero();
  return slots_.sample(slot, attitude_rotation(chain_, sensed_attitude(true_attitude(now))),
                       carrier_.at(now), now, drift);
}

Eigen::Vector3d SimRig::expected_field(std::size_t slot, const Attitude& attitude,
                                       bool carrier) const {
  if (slot == 0) return expected_field(attitude, carrier);
  return slots_.expected_field(slot, attitude_rotation(chain_, sensed_attitude(attitude)), carrier);
}

}  // namespace rig::drivers::sim

#include <vector>

#include "modbus_connection.h"
#include "profile_keys.h"
#include "rig/drivers/chamber.h"
#include "rig/drivers/errors.h"

namespace rig::drivers {

ModbusChamber::ModbusChamber(const RigProfile& profile)
    : profile_(*profile.chamber),
      link_(std::make_unique<detail::ModbusConnection>("chamber", profile.connection,
                                                       profile_.unit_id)) {}

ModbusChamber::~ModbusChamber() = default;

void ModbusChamber::connect() { link_->connect(); }

void ModbusChamber::set_setpoint(double celsius) {
  if (!profile_.allows(celsius)) {
    throw LimitError("chamber setpoint " + detail::shown(celsius) + " C is outside the profile's " +
                     detail::shown(profile_.min_c) + " .. " + detail::shown(profile_.max_c) + " C");
  }
  link_->write_value(profile_.setpoint, celsius);
}

ChamberReading ModbusChamber::read() {
  const std::vector<const Register*> regs{&profile_.measured, &profile_.setpoint};
  const auto words = link_->read_many(regs);
  ChamberReading r;
  r.time = Clock::now();
  r.measured_c = decode(words[0], profile_.measured.format);
  r.setpoint_c = decode(words[1], profile_.setpoint.format);
  return r;
}

std::unique_ptr<Chamber> make_chamber(const RigProfile& profile) {
  if (!profile.chamber) return nullptr;
  return std::make_unique<ModbusChamber>(profile);
}

}  // namespace rig::drivers

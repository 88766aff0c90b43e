#include "modbus_connection.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"

namespace rig::drivers {

ModbusFixture::ModbusFixture(const RigProfile& profile)
    : profile_(profile.fixture),
      link_(std::make_unique<detail::ModbusConnection>("fixture", profile.connection)) {}

ModbusFixture::~ModbusFixture() = default;

void ModbusFixture::connect() { link_->connect(); }

std::vector<std::string> ModbusFixture::outputs() const {
  std::vector<std::string> names;
  for (const auto& [name, coil] : profile_.outputs) names.push_back(name);
  return names;
}

int ModbusFixture::coil(const std::string& output) const {
  const auto it = profile_.outputs.find(output);
  if (it == profile_.outputs.end()) {
    throw LimitError("fixture has no output '" + output + "'");
  }
  return it->second;
}

void ModbusFixture::set(const std::string& output, bool on) { link_->write_bit(coil(output), on); }

bool ModbusFixture::get(const std::string& output) {
  return link_->read_bits(Table::kCoil, coil(output), 1).front() != 0;
}

std::unique_ptr<Fixture> make_fixture(const RigProfile& profile) {
  return std::make_unique<ModbusFixture>(profile);
}

}  // namespace rig::drivers

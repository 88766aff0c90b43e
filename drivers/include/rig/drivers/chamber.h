// A thermal chamber around the sensor (issue 31): one interface, the Modbus driver behind it
// (STYLE.md rule 2), and the soak rule's judge. Not thread-safe, as every device object.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "rig/drivers/devices.h"
#include "rig/drivers/profile.h"

namespace rig::drivers {

namespace detail {
class ModbusConnection;
}

struct ChamberReading {
  Clock::time_point time;
  double measured_c = 0.0;  // the chamber's air
  double setpoint_c = 0.0;  // as the chamber holds it (read back)
};

class Chamber {
 public:
  virtual ~Chamber() = default;
  virtual void connect() = 0;
  // Refused with LimitError, before anything is written, outside the profile's min_C..max_C.
  virtual void set_setpoint(double celsius) = 0;
  virtual ChamberReading read() = 0;
};

class ModbusChamber final : public Chamber {
 public:
  explicit ModbusChamber(const RigProfile& profile);
  ~ModbusChamber() override;
  void connect() override;
  void set_setpoint(double celsius) override;
  ChamberReading read() override;

 private:
  ChamberProfile profile_;
  std::unique_ptr<detail::ModbusConnection> link_;
};

// The profile's chamber; none when the profile has no [chamber].
std::unique_ptr<Chamber> make_chamber(const RigProfile& profile);

}  // namespace rig::drivers

#include "turntable_text.h"

#include <iomanip>

#include "output.h"

namespace rig::cli {

void print_turntable(std::ostream& out, const drivers::TurntableStatus& status) {
  out << "turntable: " << (status.enabled ? "enabled" : "disabled")
      << (status.fault ? ", FAULT (code " + std::to_string(status.fault_code) + ")" : "")
      << (status.estop ? ", EMERGENCY STOP" : "") << '\n';
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& a = status.axes[i];
    out << "  " << std::left << std::setw(6) << drivers::kAxisNames[i] << std::right
        << std::setw(10) << fixed(a.position_deg, 3) << " deg" << (a.moving ? "  moving" : "")
        << (a.in_position ? "  in-position" : "") << (a.homed ? "  homed" : "  not-homed")
        << (a.limit ? "  LIMIT" : "") << '\n';
  }
}

}  // namespace rig::cli

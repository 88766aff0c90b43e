// The turntable's state for people: enabled, fault, e-stop, then one line per axis.
#pragma once

#include <ostream>

#include "rig/drivers/devices.h"

namespace rig::cli {

void print_turntable(std::ostream& out, const drivers::TurntableStatus& status);

}  // namespace rig::cli

// What every command that talks to a rig shares: the profile named by --rig (default: the
// shipped one) with --endpoint applied.
#pragma once

#include "command.h"
#include "rig/drivers/profile.h"

namespace rig::cli {

drivers::RigProfile load_rig_profile(const GlobalOptions& global);

}  // namespace rig::cli

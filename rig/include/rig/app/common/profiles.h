// The rig a command talks to: the profile named by the user (default: the shipped one) with an
// endpoint that overrides the profile's connection.
#pragma once

#include <string>

#include "rig/drivers/profile.h"

namespace rig::app {

struct RigChoice {
  std::string profile;   // a TOML file; empty: the shipped default profile
  std::string endpoint;  // HOST:PORT; empty: the profile's own
};

drivers::RigProfile load_rig_profile(const RigChoice& choice);

}  // namespace rig::app

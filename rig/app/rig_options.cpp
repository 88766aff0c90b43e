#include "rig/app/rig_options.h"

namespace rig::cli {

drivers::RigProfile load_rig_profile(const GlobalOptions& global) {
  drivers::RigProfile profile = global.rig_profile.empty()
                                    ? drivers::load_default_profile()
                                    : drivers::load_profile(global.rig_profile);
  if (!global.endpoint.empty()) drivers::apply_endpoint(profile, global.endpoint);
  return profile;
}

}  // namespace rig::cli

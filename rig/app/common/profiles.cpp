#include "rig/app/common/profiles.h"

namespace rig::app {

drivers::RigProfile load_rig_profile(const RigChoice& choice) {
  drivers::RigProfile profile = choice.profile.empty() ? drivers::load_default_profile()
                                                       : drivers::load_profile(choice.profile);
  if (!choice.endpoint.empty()) drivers::apply_endpoint(profile, choice.endpoint);
  return profile;
}

}  // namespace rig::app

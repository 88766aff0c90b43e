#include "rig/app/common/profiles.h"

#include "rig/app/common/shipped_files.h"

namespace rig::app {

drivers::RigProfile load_rig_profile(const RigChoice& choice) {
  drivers::RigProfile profile =
      choice.profile.empty()
          ? drivers::load_default_profile()
          : drivers::load_profile(find_named_file(ShippedKind::kProfile, choice.profile));
  if (!choice.endpoint.empty()) drivers::apply_endpoint(profile, choice.endpoint);
  return profile;
}

}  // namespace rig::app

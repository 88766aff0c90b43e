#include "fit/sensor_frame.h"

#include "rig/app/fit/session_fit.h"
#include "rig/drivers/magnetometer_slots.h"
#include "rig/drivers/profile.h"

namespace rig::app {

solver::Mat3 SensorFrame::rotation(const solver::Attitude& a) const {
  return drivers::attitude_rotation(chain, {a.phi_deg, a.gamma_deg, a.theta_deg}) * mounting;
}

std::string SensorFrame::text() const {
  return chain_text(chain) + (slot.empty() ? "" : ", mounted as " + slot + "'s mounting_deg");
}

SensorFrame sensor_frame(const db::Store& store, const db::SessionRecord& session,
                         const drivers::KinematicChain& chain) {
  SensorFrame frame{chain, solver::Mat3::Identity(), {}};
  if (!session.rig_profile) return frame;
  const drivers::RigProfile profile = drivers::parse_profile(
      *session.rig_profile, "session " + std::to_string(session.id) + " rig profile");
  std::optional<std::size_t> slot;
  if (const auto batch = store.batch_of(session.id)) {
    for (const db::BatchMember& m : store.batch(*batch).members) {
      if (m.session_id == session.id) slot = drivers::find_slot(profile, m.slot);
    }
  } else if (profile.magnetometers.size() == 1) {
    slot = 0;
  }
  if (!slot) return frame;
  const drivers::MagnetometerSlot& s = profile.magnetometers[*slot];
  if (s.mounting.isIdentity(1e-12)) return frame;
  frame.mounting = s.mounting;
  frame.slot = s.name;
  return frame;
}

}  // namespace rig::app

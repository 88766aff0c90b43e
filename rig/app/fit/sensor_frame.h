// How a session's sensor sat on the table (issue 29): the kinematic chain turns the table, and
// the mounting of the slot the sensor was in (its `mounting_deg`) turns the sensor on it. The
// models that use attitudes (attitude, the lab field estimate, a composition's sensor fit, the
// drift correction) rotate by both, so that a fit recovers the sensor's small installation
// error relative to its nominal mounting, not the whole mounting rotation.
#pragma once

#include <string>

#include "rig/db/store.h"
#include "rig/drivers/kinematics.h"
#include "rig/solver/fit.h"

namespace rig::app {

struct SensorFrame {
  drivers::KinematicChain chain;
  solver::Mat3 mounting = solver::Mat3::Identity();  // sensor -> table at the zero attitude
  std::string slot;  // the slot whose mounting it is; empty when there is none to apply

  // Sensor frame -> lab frame at attitude `a`: the mounting, then the chain.
  solver::Mat3 rotation(const solver::Attitude& a) const;
  // The chain as text, and the mounting when there is one ("+z,+x,+y, mounted as slot2").
  std::string text() const;
};

// The frame of `session`'s sensor: `chain`, and the mounting its stored rig profile gives the
// slot it ran in (its batch's, else the profile's only magnetometer). None but the chain for an
// import (no profile) or an identity mounting.
SensorFrame sensor_frame(const db::Store& store, const db::SessionRecord& session,
                         const drivers::KinematicChain& chain);

}  // namespace rig::app

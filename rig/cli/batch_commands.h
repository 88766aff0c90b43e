// What the batch's commands share with the session commands they extend (issue 29).
#pragma once

#include <cstdint>
#include <string>

#include "command.h"

namespace rig::cli {

// rig accept --batch ID: every candidate that passed its gates accepted, the rest listed.
int run_accept_batch(const GlobalOptions& global, int64_t batch_id, const std::string& by);

}  // namespace rig::cli

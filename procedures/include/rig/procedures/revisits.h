// Revisits of one attitude through each phase (`[drift] revisit_every`, issue 28): how the
// planner inserts them and how their steps are labelled, so that a fit takes them for what they
// are (repeats that measure the lab field's drift), never for attitudes of their own.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/procedures/procedure.h"

namespace rig::procedures {

// "s01~revisit3": the third revisit of s01 in its phase. A temperature point's suffix
// ("@20C", temperature_points.h) comes after it.
inline constexpr std::string_view kRevisitMark = "~revisit";
std::string revisit_label(std::string_view label, int k);

struct RevisitLabel {
  std::string of;  // the revisited attitude's label, with the step's suffix if any
  int k = 0;       // 1, 2, ...
};
// None for a label that is not a revisit's.
std::optional<RevisitLabel> parse_revisit_label(std::string_view label);

// `ordered` (one phase's run order) with `revisit` visited again every `every` steps, before
// the first step unless that is `revisit` itself, and after the last. The revisits are copies
// of `revisit` labelled revisit_label(revisit.label, k).
std::vector<PlannedAttitude> with_revisits(const std::vector<PlannedAttitude>& ordered,
                                           const PlannedAttitude& revisit, int every);

}  // namespace rig::procedures

// [acceptance]: the limits a fit must meet (procedure.h, Acceptance).
#include <cmath>

#include "parse_parts.h"

namespace rig::procedures::internal {

namespace {

// A positive, finite limit; the TOML reader already refused nan and inf.
void read_limit(Fields& fields, std::string_view key, std::optional<double>& target,
                double at_least, const char* bound_text) {
  if (auto value = fields.number(key)) {
    if (!(*value >= at_least))
      fields.error(key, std::string("must be ") + bound_text);
    else
      target = *value;
  }
}

}  // namespace

void read_acceptance(Fields& top, Procedure& procedure) {
  const toml::table* table = top.table("acceptance");
  if (!table) return;
  Fields fields(*table, "acceptance", top.problems());
  procedure.lines["acceptance"] = fields.line();
  Acceptance& a = procedure.acceptance;
  read_limit(fields, "max_after_rms_nT", a.max_after_rms_nT, 1e-12, "above 0 nT");
  read_limit(fields, "max_abs_error_nT", a.max_abs_error_nT, 1e-12, "above 0 nT");
  read_limit(fields, "max_condition", a.max_condition, 1.0, "at least 1");
  if (auto coverage = fields.number("min_coverage")) {
    if (!(*coverage > 0 && *coverage <= 1))
      fields.error("min_coverage", "must be above 0 and at most 1 (a share of the sphere)");
    else
      a.min_coverage = *coverage;
  }
  fields.finish();
}

}  // namespace rig::procedures::internal

// [drift]: revisits of a fixed attitude through each phase (procedure.h, Revisits; issue 28).
#include "parse_parts.h"
#include "rig/db/label_rule.h"

namespace rig::procedures::internal {

namespace {

constexpr std::int64_t kMaxRevisitEvery = 10000;

}  // namespace

void read_drift(Fields& top, Procedure& procedure) {
  const toml::table* table = top.table("drift");
  if (!table) return;
  Fields fields(*table, "drift", top.problems());
  Revisits r;
  r.line = fields.line();
  procedure.lines["drift"] = r.line;
  if (auto every = fields.integer("revisit_every", true)) {
    procedure.lines["drift.revisit_every"] = fields.key_line("revisit_every");
    if (*every < 1 || *every > kMaxRevisitEvery)
      fields.error("revisit_every", "must be a whole number of steps from 1 to 10000");
    else
      r.every = static_cast<int>(*every);
  }
  if (auto label = fields.string("revisit")) {
    procedure.lines["drift.revisit"] = fields.key_line("revisit");
    if (const auto problem = db::label_problem(*label))
      fields.error("revisit", *problem);
    else
      r.label = *label;
  }
  fields.finish();
  procedure.revisits = std::move(r);
}

}  // namespace rig::procedures::internal

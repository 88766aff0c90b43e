// A procedure file read for `rig validate`, which reports every problem at once (issue 26):
// problems of the content come back beside what did parse, instead of as an exception, so that
// the plan can be checked against the rig in the same pass.
#pragma once

#include <filesystem>
#include <vector>

#include "rig/procedures/procedure.h"

namespace rig::procedures {

struct ProcedureDraft {
  Procedure procedure;               // every value that parsed; the others at their defaults
  std::vector<Diagnostic> problems;  // empty: `procedure` is what load_procedure() returns
};

// As load_procedure(), except for the problems of the content. A file that cannot be read, or
// is not TOML at all, still throws ProcedureError: nothing of it can be checked further.
ProcedureDraft load_procedure_draft(const std::filesystem::path& path);

}  // namespace rig::procedures

// Shared by the procedures tests: the shipped examples and profile, and error matching.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "rig/drivers/profile.h"
#include "rig/procedures/procedure.h"

namespace rig::procedures::testing {

inline const std::string kExamples = RIG_PROCEDURE_EXAMPLES;

inline const drivers::RigProfile& default_profile() {
  static const drivers::RigProfile profile = drivers::load_profile(RIG_DEFAULT_PROFILE);
  return profile;
}

inline Procedure example(const std::string& name) { return load_procedure(kExamples + "/" + name); }

// Every problem of a ProcedureError thrown by `parse_procedure(text, "test.toml")`.
inline std::vector<Diagnostic> parse_problems(const std::string& text) {
  try {
    parse_procedure(text, "test.toml");
  } catch (const ProcedureError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "no ProcedureError for:\n" << text;
  return {};
}

// True when one of `problems` is at `line` of test.toml and its message contains `part`.
inline ::testing::AssertionResult has_problem(const std::vector<Diagnostic>& problems, int line,
                                              const std::string& part) {
  std::string all;
  for (const Diagnostic& d : problems) {
    if (d.file == "test.toml" && d.line == line && d.message.find(part) != std::string::npos)
      return ::testing::AssertionSuccess();
    all += "\n  " + d.to_string();
  }
  return ::testing::AssertionFailure()
         << "no problem at line " << line << " containing '" << part << "' among:" << all;
}

// A minimal valid procedure, to which a test appends what it checks.
inline const std::string kHeader =
    "name = \"t\"\n"           // 1
    "[[phase]]\n"              // 2
    "name = \"reference\"\n";  // 3

}  // namespace rig::procedures::testing

// Run progress on stderr: one line redrawn in place on a terminal, a plain line per stored
// step otherwise (logs, CI, pipes).
#pragma once

#include <cstdio>

#include "rig/procedures/run_engine.h"

namespace rig::cli {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(std::FILE* stream);
  void operator()(const procedures::Progress& progress);

 private:
  std::FILE* stream_;
  bool terminal_;
  bool line_open_ = false;
};

}  // namespace rig::cli

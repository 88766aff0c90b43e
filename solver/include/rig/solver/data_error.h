// The solver's one error type for data it cannot use.
#pragma once

#include <stdexcept>

namespace rig::solver {

// Raised when the data cannot determine the model (too few attitudes, coplanar references,
// single-plane rotations, ...). The message says which and why; the user can fix it.
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rig::solver

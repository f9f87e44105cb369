#pragma once
// Error types. The CLI maps InputError to exit code 2, SolverError to 3 and
// IoError to 4 (docs/errors.md).

#include <stdexcept>
#include <string>

namespace ilgap {

// Bad input: a file, field or value that does not describe a valid instance,
// dataset or configuration. The message names where and what.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A solver returned a non-optimal status or its solution failed certification.
struct SolverError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The input was fine but the system failed us: a full disk, a file that cannot
// be written or renamed, a plotting program that fails. The message names the path.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ilgap

#pragma once
// Errors that reach the user: one line, naming the option or file at fault.
#include <stdexcept>
#include <string>

namespace gransph {

/// Bad input (option, geometry, file). main() prints what() as one line and exits non-zero.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The simulation itself failed (blow-up, particle left the domain).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gransph

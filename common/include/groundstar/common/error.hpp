#pragma once
// Bad input is reported by exception; outcomes (no path, tipped, ...) are enums.

#include <stdexcept>
#include <string>

namespace groundstar {

/// Thrown for input a user must fix: a missing file, a wrong field, a start inside a wall.
/// The message is one line that names the file, the field and the value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace groundstar

// The error every command reports as bad input (exit code 1): the message names the file and the line
// or key, and what was expected.
#pragma once
#include <stdexcept>

namespace thicket {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace thicket

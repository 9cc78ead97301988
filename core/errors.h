// Errors a user can cause: bad files, bad configs, bad values. The message
// names the file, the key or the value and says what would be accepted.
#pragma once

#include <stdexcept>
#include <string>

namespace coverwalk {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message)
      : std::runtime_error(message) {}
};

}  // namespace coverwalk

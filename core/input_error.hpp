// InputError: bad input from a user (a setting, a file, an option). Its message
// is one line that names what is wrong and how to fix it; the CLI prints it and
// exits with status 2.
#pragma once

#include <stdexcept>

namespace deburr {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace deburr

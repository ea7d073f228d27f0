#pragma once
// The one exception type for bad input: files that cannot be read, scenes that cannot be solved,
// options out of range. Its message is a single line a user can act on: what went wrong, where,
// and what to do about it. The executables print it and exit with code 1.

#include <stdexcept>
#include <string>

namespace rad {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rad

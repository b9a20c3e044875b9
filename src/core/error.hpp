// One exception type for everything a user can get wrong (config, files,
// arguments). The message is what the user reads, so it must name the
// offending thing and where it came from.
#pragma once

#include <stdexcept>
#include <string>

namespace rockdem {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// The state went non-finite (a blow-up): the run cannot go on.
class NonFiniteState : public Error {
 public:
  using Error::Error;
};

}  // namespace rockdem

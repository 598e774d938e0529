#pragma once
#include <stdexcept>
#include <string>

namespace backsub {

// Invalid user input (scenario field, command-line argument). The CLI maps it to exit code 2.
// The message starts with the offending field path, e.g. "hinged_rigid_bodies[1].dcm_HB: ...".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace backsub

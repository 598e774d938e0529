#pragma once
// The error of a malformed command line or of a call's arguments that name files badly: like a bad
// scenario it exits with status 2 (an InputError), but it is the caller's, not the file's.

#include <backsub/errors.h>

namespace backsub::cli {

class UsageError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace backsub::cli

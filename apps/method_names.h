#pragma once
// The --method flag's value; the names themselves are the library's (backsub/methods.h).

#include <string>

#include <backsub/methods.h>

namespace backsub::cli {

// The method called `name`; throws InputError naming "--method" otherwise.
Method parseMethod(const std::string& name);

}  // namespace backsub::cli

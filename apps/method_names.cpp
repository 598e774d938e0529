#include "method_names.h"

#include <backsub/errors.h>

namespace backsub::cli {

Method parseMethod(const std::string& name) {
  Method method;
  if (!parseMethodName(name, &method)) {
    throw InputError("--method: unknown method '" + name + "' (expected " + methodChoices() + ")");
  }
  return method;
}

}  // namespace backsub::cli

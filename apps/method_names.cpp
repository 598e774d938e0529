#include "method_names.h"

#include <utility>

#include <backsub/errors.h>

namespace backsub::cli {
namespace {
const std::pair<const char*, Method> kMethods[] = {{"backsub", Method::kBackSubstitution},
                                                   {"householder-qr", Method::kHouseholderQR},
                                                   {"col-piv-qr", Method::kColPivHouseholderQR},
                                                   {"lu", Method::kPartialPivLU},
                                                   {"ldlt", Method::kLDLT}};
const Method kAll[] = {Method::kBackSubstitution, Method::kHouseholderQR,
                       Method::kColPivHouseholderQR, Method::kPartialPivLU, Method::kLDLT};
}  // namespace

Method parseMethod(const std::string& name) {
  for (const auto& [text, method] : kMethods) {
    if (name == text) return method;
  }
  throw InputError("--method: unknown method '" + name +
                   "' (expected backsub, householder-qr, col-piv-qr, lu or ldlt)");
}

const char* methodName(Method method) {
  for (const auto& [text, m] : kMethods) {
    if (m == method) return text;
  }
  return "unknown";
}

const Method* allMethods(std::size_t* count) {
  *count = sizeof kAll / sizeof kAll[0];
  return kAll;
}

}  // namespace backsub::cli

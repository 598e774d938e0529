#include <backsub/methods.h>

namespace backsub {

const char* methodName(Method method) {
  switch (method) {
    case Method::kBackSubstitution: return "backsub";
    case Method::kHouseholderQR: return "householder-qr";
    case Method::kColPivHouseholderQR: return "col-piv-qr";
    case Method::kPartialPivLU: return "lu";
    case Method::kLDLT: return "ldlt";
  }
  return "unknown";
}

bool parseMethodName(std::string_view name, Method* method) {
  for (const Method m : kAllMethods) {
    if (name == methodName(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

std::string methodChoices() {
  std::string out;
  for (std::size_t i = 0; i < kAllMethods.size(); ++i) {
    out += std::string(i == 0 ? "" : i + 1 == kAllMethods.size() ? " or " : ", ") + methodName(kAllMethods[i]);
  }
  return out;
}

}  // namespace backsub

#pragma once
// The names of the ways to solve for the accelerations (Method, evaluator.h): what --method,
// the Python module's `method` arguments and test messages say, the one list of them.

#include <array>
#include <string>
#include <string_view>

#include <backsub/evaluator.h>

namespace backsub {

// Every method, in the order below.
inline constexpr std::array<Method, 5> kAllMethods = {Method::kBackSubstitution, Method::kHouseholderQR,
                                                      Method::kColPivHouseholderQR, Method::kPartialPivLU,
                                                      Method::kLDLT};
// "backsub", "householder-qr", "col-piv-qr", "lu", "ldlt".
const char* methodName(Method method);
// False when no method is called `name`.
bool parseMethodName(std::string_view name, Method* method);
// "backsub, householder-qr, col-piv-qr, lu or ldlt", for messages that list the choices.
std::string methodChoices();

}  // namespace backsub

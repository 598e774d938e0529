#pragma once
// The --method values, the one list of them (the library names no command-line flag).

#include <string>

#include <backsub/evaluator.h>

namespace backsub::cli {

// "backsub", "householder-qr", "col-piv-qr", "lu", "ldlt"; throws InputError naming "--method".
Method parseMethod(const std::string& name);
const char* methodName(Method method);
// Every method, in the order above.
const Method* allMethods(std::size_t* count);

}  // namespace backsub::cli

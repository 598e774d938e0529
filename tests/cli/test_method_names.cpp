// The --method names (apps/method_names.h).
#include <gtest/gtest.h>

#include <string>

#include "method_names.h"

namespace backsub::cli {
namespace {

TEST(Method, NamesRoundTrip) {
  for (const Method m : {Method::kBackSubstitution, Method::kHouseholderQR,
                         Method::kColPivHouseholderQR, Method::kPartialPivLU, Method::kLDLT}) {
    EXPECT_EQ(parseMethod(methodName(m)), m);
  }
  EXPECT_EQ(parseMethod("backsub"), Method::kBackSubstitution);
  EXPECT_EQ(parseMethod("householder-qr"), Method::kHouseholderQR);
  EXPECT_EQ(parseMethod("col-piv-qr"), Method::kColPivHouseholderQR);
  EXPECT_EQ(parseMethod("lu"), Method::kPartialPivLU);
  EXPECT_EQ(parseMethod("ldlt"), Method::kLDLT);
}

TEST(Method, UnknownNameIsAnInputErrorNamingTheOption) {
  for (const char* bad : {"", "qr", "BACKSUB", "ldlt "}) {
    try {
      parseMethod(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--method: ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace backsub::cli

// The method names (backsub/methods.h); the --method flag's messages are tested with the CLI's
// bad input (tests/cli/test_cli_bad_input.cpp).
#include <gtest/gtest.h>

#include <string>

#include <backsub/methods.h>

namespace backsub {
namespace {

TEST(Method, NamesRoundTrip) {
  for (const Method m : kAllMethods) {
    Method parsed = Method::kLDLT;
    ASSERT_TRUE(parseMethodName(methodName(m), &parsed)) << methodName(m);
    EXPECT_EQ(parsed, m);
  }
  const std::pair<const char*, Method> spelt[] = {{"backsub", Method::kBackSubstitution},
                                                  {"householder-qr", Method::kHouseholderQR},
                                                  {"col-piv-qr", Method::kColPivHouseholderQR},
                                                  {"lu", Method::kPartialPivLU},
                                                  {"ldlt", Method::kLDLT}};
  for (const auto& [name, m] : spelt) EXPECT_STREQ(methodName(m), name);
  EXPECT_EQ(methodChoices(), "backsub, householder-qr, col-piv-qr, lu or ldlt");
}

TEST(Method, UnknownNameIsRefused) {
  for (const char* bad : {"", "qr", "BACKSUB", "ldlt "}) {
    Method m = Method::kBackSubstitution;
    EXPECT_FALSE(parseMethodName(bad, &m)) << "accepted '" << bad << "'";
  }
}

}  // namespace
}  // namespace backsub

#include <backsub/number_format.h>

#include <charconv>
#include <cstdio>

namespace backsub {

std::string formatRoundTrip(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

std::string format17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace backsub

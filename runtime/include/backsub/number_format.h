#pragma once
// How backsub prints doubles: every file it writes uses one of these two forms.

#include <string>

namespace backsub {

// Shortest decimal form that reads back to the same finite double ("0.1", "750", "1e-05"):
// scenario files, CSV histories and messages, so a run continued from a written state is exact.
std::string formatRoundTrip(double value);
// printf "%.17g": the fixed 17 significant digits of the `derivatives` output (docs/cli.md).
std::string format17(double value);

}  // namespace backsub

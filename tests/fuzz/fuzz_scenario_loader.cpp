// The scenario loader against arbitrary bytes. Any input must either load or be refused with an
// InputError, and whatever loads must write out and read back to the same text. Anything else
// (another exception, a sanitizer report, a crash) aborts: a finding. Built as a libFuzzer target
// with BACKSUB_FUZZ, and into fuzz_replay (every build) to replay corpus/ as a normal test.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include <backsub/scenario.h>

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario_loader: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  backsub::Scenario scenario;
  try {
    scenario = backsub::parseScenario(text, "fuzz");
  } catch (const backsub::InputError&) {
    return 0;  // refused with a message: the expected outcome for almost every input
  } catch (const std::exception& e) {
    finding("an exception that is not an InputError", e.what());
  }
  // A parser that stops at a NUL would have ignored whatever followed it.
  if (text.find('\0') != std::string_view::npos) finding("loaded despite a NUL byte", "");
  // The integrators count steps in integers; a loaded scenario's count must fit.
  const backsub::SimulationSettings& sim = scenario.simulation;
  if (!(sim.duration / sim.integrator.dt <= static_cast<double>(backsub::kMaxSteps))) {
    finding("loaded with more steps than kMaxSteps", std::to_string(sim.duration) + " / " +
                                                         std::to_string(sim.integrator.dt));
  }
  // Written numbers are exact (negative zero included), so the text is a fixed point.
  const std::string written = backsub::scenarioToJson(scenario);
  try {
    const std::string again = backsub::scenarioToJson(backsub::parseScenario(written, "written"));
    if (again != written) finding("written text does not read back to itself", written);
  } catch (const std::exception& e) {
    finding("a loaded scenario, once written, does not load", e.what());
  }
  return 0;
}

#pragma once
// parseScenario() of a document already parsed (by detail::parseDocument, or built from one by
// detail::applyOverrides): no text in between. For front ends that link nlohmann_json.

#include <nlohmann/json.hpp>

#include <string>

#include <backsub/scenario.h>

namespace backsub::detail {

// The same checks, and the same messages, as parseScenario(doc.dump(), source).
Scenario parseScenarioDocument(const nlohmann::json& doc, const std::string& source);

// `fields`, an object of one section's fields as a scenario file writes them ({"dt": 0.001}),
// read into that section of `s` by the file's own readers; the fields it leaves out keep their
// values. Throws InputError naming "<section>.<field>" (an unknown field too); the section's
// rules are the caller's to check (validateSimulationSettings, validateScenario).
void readSectionFields(const nlohmann::json& fields, const std::string& section, Scenario* s);

}  // namespace backsub::detail

#pragma once
// parseScenario() of a document already parsed (by detail::parseDocument, or built from one by
// detail::applyOverrides): no text in between. For front ends that link nlohmann_json.

#include <nlohmann/json.hpp>

#include <string>
#include <utility>

#include <backsub/model.h>
#include <backsub/scenario.h>

namespace backsub::detail {

// The same checks, and the same messages, as parseScenario(doc.dump(), source).
Scenario parseScenarioDocument(const nlohmann::json& doc, const std::string& source);
// The same, with the model of the scenario: the one its checks built (gravity's center of mass and
// the control section need it), so that a System costs one build.
std::pair<Scenario, Model> parseScenarioAndModel(const nlohmann::json& doc, const std::string& source);

// validateScenario's checks, returning the model they built, or buildModel(s) when none needed it.
Model validatedModel(const Scenario& s);

// The control section's rules and its check against `model` (the model of a scenario of the same
// structure: names and sizes are all the check reads of it), exactly as validateScenario applies
// them: a dispersed controller checked without building a System.
void validateControl(const Scenario& s, const Model& model);

// `fields`, an object of one section's fields as a scenario file writes them ({"dt": 0.001}),
// read into that section of `s` by the file's own readers; the fields it leaves out keep their
// values. Throws InputError naming "<section>.<field>" (an unknown field too); the section's
// rules are the caller's to check (validateSimulationSettings, validateScenario).
void readSectionFields(const nlohmann::json& fields, const std::string& section, Scenario* s);

}  // namespace backsub::detail

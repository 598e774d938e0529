#pragma once
// parseScenario() of a document already parsed (by detail::parseDocument, or built from one by
// detail::applyOverrides): no text in between. For front ends that link nlohmann_json.

#include <nlohmann/json.hpp>

#include <string>

#include <backsub/scenario.h>

namespace backsub::detail {

// The same checks, and the same messages, as parseScenario(doc.dump(), source).
Scenario parseScenarioDocument(const nlohmann::json& doc, const std::string& source);

}  // namespace backsub::detail

#pragma once
// Scenario paths (paths.h) applied to scenario documents: per-instance overrides of a nominal
// document (docs/batch.md), the values at a path, flattened, and a campaign's [*] expanded over
// the document's arrays. Shared by `backsub batch`, the Python module (System.with_overrides,
// campaigns) and the overrides fuzz target, so that all read one path syntax. Like
// json_document.h, for front ends that link nlohmann_json.

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace backsub::detail {

// "hinged_rigid_bodies[0].k" -> /hinged_rigid_bodies/0/k. Throws InputError starting with `where`.
nlohmann::json::json_pointer pointerOf(const std::string& path, const std::string& where);

// The nominal document with `overrides` (an object of field paths) applied. A path must lead into
// an existing object or array element; otherwise InputError starting with `where`.
nlohmann::json applyOverrides(const nlohmann::json& nominal, const nlohmann::json& overrides,
                              const std::string& where);

// The concrete paths `path` stands for in `doc`: each [*] expanded over the elements of the array
// it follows. InputError "<where>: '<path>': ..." when a step before a [*] is missing or not an
// array. The paths are not checked beyond the last [*].
std::vector<std::string> expandPath(const nlohmann::json& doc, const std::string& path, const std::string& where);

// Every number of `value`, named `path`, path[i], path[i][j] (elementPath) and path.<field> for an
// object's members, in document order.
std::vector<std::pair<std::string, double>> flattenNumbers(const nlohmann::json& value, const std::string& path);

}  // namespace backsub::detail

#include <backsub/detail/overrides.h>

#include <backsub/detail/json_document.h>
#include <backsub/errors.h>
#include <backsub/paths.h>

#include <algorithm>

namespace backsub::detail {

using Json = nlohmann::json;

// "hinged_rigid_bodies[0].k" -> /hinged_rigid_bodies/0/k, the scenario's own field paths.
Json::json_pointer pointerOf(const std::string& path, const std::string& where) {
  Json::json_pointer pointer;
  for (const PathStep& step : parsePath(path, where)) {
    if (step.kind == PathStep::Kind::kMember) {
      pointer /= step.member;
    } else {
      pointer /= step.index;
    }
  }
  return pointer;
}

namespace {
// Throws when `value` holds a number that was not finite in the text (detail::parseDocument).
void requireFinite(const Json& value, const std::string& where, const std::string& path) {
  if (isNonFiniteMarker(value)) {
    throw InputError(where + ": '" + path + "': must be a finite number");
  }
  if (value.is_structured()) {
    for (const Json& v : value) requireFinite(v, where, path);
  }
}
}  // namespace

// The nominal document with one instance's overrides applied.
Json applyOverrides(const Json& nominal, const Json& overrides, const std::string& where) {
  if (!overrides.is_object()) throw InputError(where + ": must be an object of field paths");
  Json doc = nominal;
  for (const auto& [path, value] : overrides.items()) {
    const Json::json_pointer p = pointerOf(path, where);
    requireFinite(value, where, path);
    bool exists = false;
    try {
      const Json::json_pointer parent = p.parent_pointer();
      exists = doc.contains(parent) &&
               (doc[parent].is_object() || (doc[parent].is_array() && doc.contains(p)));
    } catch (const Json::exception&) {  // a step nlohmann refuses to resolve: no such object either
      exists = false;
    }
    if (!exists) {
      throw InputError(where + ": '" + path + "': no such object in the scenario");
    }
    doc[p] = value;
  }
  return doc;
}

std::vector<std::string> expandPath(const Json& doc, const std::string& path, const std::string& where) {
  const std::vector<PathStep> steps = parsePath(path, where, true);
  const auto every = [](const PathStep& s) { return s.kind == PathStep::Kind::kEveryIndex; };
  if (std::none_of(steps.begin(), steps.end(), every)) return {path};  // as given, checked by the caller
  std::vector<std::string> out;
  // Depth first, so that the paths come in the arrays' order, the first [*] outermost.
  const auto expand = [&](const auto& self, std::vector<PathStep> head, std::size_t next, const Json* node) -> void {
    for (std::size_t k = next; k < steps.size(); ++k) {
      if (steps[k].kind == PathStep::Kind::kEveryIndex) {
        if (node == nullptr) throw InputError(where + ": '" + path + "': no such object in the scenario");
        if (!node->is_array()) throw InputError(where + ": '" + path + "': " + pathString(head) + " is not a list");
        for (std::size_t i = 0; i < node->size(); ++i) {
          std::vector<PathStep> element = head;
          element.push_back({PathStep::Kind::kIndex, {}, i});
          self(self, element, k + 1, &(*node)[i]);
        }
        return;
      }
      const PathStep& s = steps[k];
      if (node != nullptr && s.kind == PathStep::Kind::kMember && node->is_object() && node->contains(s.member)) {
        node = &(*node)[s.member];
      } else if (node != nullptr && s.kind == PathStep::Kind::kIndex && node->is_array() && s.index < node->size()) {
        node = &(*node)[s.index];
      } else {
        node = nullptr;  // an error only if a [*] follows
      }
      head.push_back(s);
    }
    out.push_back(pathString(head));
  };
  expand(expand, {}, 0, &doc);
  return out;
}

std::vector<std::pair<std::string, double>> flattenNumbers(const Json& value, const std::string& path) {
  std::vector<std::pair<std::string, double>> out;
  const auto flatten = [&](const auto& self, const Json& v, const std::string& at) -> void {
    if (v.is_number()) {
      out.emplace_back(at, v.get<double>());
    } else if (v.is_array()) {
      for (std::size_t i = 0; i < v.size(); ++i) self(self, v[i], elementPath(at, i));
    } else if (v.is_object()) {
      for (const auto& [key, member] : v.items()) self(self, member, memberPath(at, key));
    }
  };
  flatten(flatten, value, path);
  return out;
}

}  // namespace backsub::detail

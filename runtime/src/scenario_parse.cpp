// Scenario JSON -> Scenario: structure, field names, shapes and number types. The value rules
// (positive mass, rotations, ...) are in scenario_validate.cpp.

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <stdexcept>

#include <backsub/paths.h>
#include <backsub/scenario.h>

#include <backsub/detail/json_document.h>
#include <backsub/detail/scenario_document.h>

namespace backsub {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw InputError(path + ": " + why);
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

const char* kindOf(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    default: return "a number";
  }
}

// Reasons are phrased so that "path: reason" reads as one sentence.
std::string notANumber(const json& j) {
  if (j.is_string() && j.get_ref<const std::string&>() == detail::nonFiniteMarker()) {
    return "must be a finite number";
  }
  return std::string("must be a number, not ") + kindOf(j);
}

double readNumber(const json& j, const std::string& path) {
  if (!j.is_number()) fail(path, notANumber(j));
  const double value = j.get<double>();
  if (!std::isfinite(value)) fail(path, "must be a finite number");
  return value;
}

void read(const json& j, const std::string& path, double& out) { out = readNumber(j, path); }

void read(const json& j, const std::string& path, Vec3& out) {
  if (!j.is_array() || j.size() != 3) fail(path, "must be an array of 3 numbers");
  for (int i = 0; i < 3; ++i) {
    const json& e = j[static_cast<std::size_t>(i)];
    if (!e.is_number() || !std::isfinite(e.get<double>())) {
      fail(path, "element [" + std::to_string(i) + "] " + notANumber(e));
    }
    out(i) = e.get<double>();
  }
}

void read(const json& j, const std::string& path, Mat3& out) {
  const char* shape = "must be a 3x3 matrix: an array of 3 rows, each an array of 3 numbers";
  if (!j.is_array() || j.size() != 3) fail(path, shape);
  for (std::size_t r = 0; r < 3; ++r) {
    const json& row = j[r];
    if (!row.is_array() || row.size() != 3) fail(path, shape);
    for (std::size_t c = 0; c < 3; ++c) {
      const json& e = row[c];
      if (!e.is_number() || !std::isfinite(e.get<double>())) {
        fail(path, "element [" + std::to_string(r) + "][" + std::to_string(c) + "] " +
                       notANumber(e));
      }
      out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = e.get<double>();
    }
  }
}

// An object whose fields are all known in advance: unknown names are reported before missing
// ones, because a misspelt name produces both and the unknown one points at the typo.
class Fields {
 public:
  Fields(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) fail(path_.empty() ? "scenario" : path_,
                              std::string("must be an object, not ") + kindOf(j_));
  }
  void allow(const std::string& name) { known_.push_back(name); }
  void rejectUnknown() const {
    for (const auto& item : j_.items()) {
      if (std::find(known_.begin(), known_.end(), item.key()) == known_.end()) {
        std::string list;
        for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
        fail(join(path_, item.key()), "unknown field (expected one of: " + list + ")");
      }
    }
  }
  const json* find(const std::string& name) const {
    auto it = j_.find(name);
    return it == j_.end() ? nullptr : &*it;
  }
  const json& require(const std::string& name) const {
    const json* v = find(name);
    if (!v) fail(join(path_, name), "missing field");
    return *v;
  }
  std::string pathOf(const std::string& name) const { return join(path_, name); }

 private:
  const json& j_;
  std::string path_;
  std::vector<std::string> known_;
};

// Every parameter visitParams names is a required field.
template <typename Type, typename Params>
void declareParams(Fields& fields, Params& params) {
  Type::visitParams(params, [&](const char* name, gen::ParamRule, auto&) { fields.allow(name); });
}

template <typename Type, typename Params>
void readParams(const Fields& fields, Params& params) {
  Type::visitParams(params, [&](const char* name, gen::ParamRule, auto& member) {
    read(fields.require(name), fields.pathOf(name), member);
  });
}

void read(const json& j, const std::string& path, int& out) {
  const double n = readNumber(j, path);
  if (n != std::floor(n)) fail(path, "must be an integer >= 1");
  if (n > INT_MAX) fail(path, "must be at most " + std::to_string(INT_MAX));
  out = n < INT_MIN ? INT_MIN : static_cast<int>(n);  // the validator reports values below 1
}

void read(const json& j, const std::string& path, IntegratorSettings::Kind& out) {
  if (!j.is_string()) fail(path, std::string("must be \"rk4\" or \"rkf45\", not ") + kindOf(j));
  const std::string& name = j.get_ref<const std::string&>();
  if (!parseIntegratorName(name, &out)) {
    fail(path, "unknown integrator \"" + name + "\" (expected \"rk4\" or \"rkf45\")");
  }
}

void read(const json& j, const std::string& path, ControlSettings::Kind& out) {
  if (!j.is_string()) fail(path, std::string("must be \"linear_state_feedback\" or \"mrp_pd\", not ") + kindOf(j));
  const std::string& name = j.get_ref<const std::string&>();
  if (!parseControlTypeName(name, &out)) {
    fail(path, "unknown controller type \"" + name + "\" (expected \"linear_state_feedback\" or \"mrp_pd\")");
  }
}

void read(const json& j, const std::string& path, std::string& out) {
  if (!j.is_string()) fail(path, std::string("must be a string, not ") + kindOf(j));
  out = j.get<std::string>();
}

void read(const json& j, const std::string& path, std::vector<std::string>& out) {
  if (!j.is_array()) fail(path, std::string("must be an array of names, not ") + kindOf(j));
  out.clear();
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string()) fail(elementPath(path, i), std::string("must be a name, not ") + kindOf(j[i]));
    out.push_back(j[i].get<std::string>());
  }
}

void read(const json& j, const std::string& path, Eigen::VectorXd& out) {
  if (!j.is_array()) fail(path, std::string("must be an array of numbers, not ") + kindOf(j));
  out.resize(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    out(static_cast<Eigen::Index>(i)) = readNumber(j[i], elementPath(path, i));
  }
}

void read(const json& j, const std::string& path, Eigen::MatrixXd& out) {
  const char* shape = "must be a matrix: an array of rows, each an array of as many numbers";
  if (!j.is_array()) fail(path, shape);
  const std::size_t rows = j.size();
  const std::size_t cols = rows > 0 && j[0].is_array() ? j[0].size() : 0;
  out.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t r = 0; r < rows; ++r) {
    if (!j[r].is_array() || j[r].size() != cols) {
      fail(path, std::string(shape) + " (row " + std::to_string(r) + " has " +
                     (j[r].is_array() ? std::to_string(j[r].size()) : std::string("no")) + " entries, row 0 has " +
                     std::to_string(cols) + ")");
    }
    for (std::size_t c = 0; c < cols; ++c) {
      out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          readNumber(j[r][c], elementPath(elementPath(path, r), c));
    }
  }
}

// The declared fields of one object (FieldSpec visitors): required ones must be there, the
// others keep the values they were initialised with.
template <class Visit>
void declareFields(Fields& fields, Visit visit) {
  visit([&](const FieldSpec& spec, auto&...) { fields.allow(spec.name); });
}

template <class Visit>
void readFields(const Fields& fields, Visit visit) {
  visit([&](const FieldSpec& spec, auto& member, auto&...) {
    if (const json* j = spec.required ? &fields.require(spec.name) : fields.find(spec.name)) {
      read(*j, fields.pathOf(spec.name), member);
    }
  });
}

void readHub(const json& j, Scenario* s) {
  using Hub = gen::Hub<double>;
  Fields fields(j, "hub");
  const auto state = [&](auto&& f) { visitHubStateFields(s->hubState, f); };
  declareParams<Hub>(fields, s->hub);
  declareFields(fields, state);
  fields.rejectUnknown();
  readParams<Hub>(fields, s->hub);
  readFields(fields, state);
}

template <template <typename> class T>
void readEffectorList(const json& j, std::vector<EffectorState<T>>* list) {
  using Type = T<double>;
  const std::string listName = Type::kListName;
  if (!j.is_array()) fail(listName, std::string("must be an array of objects, not ") + kindOf(j));
  list->clear();
  for (std::size_t i = 0; i < j.size(); ++i) {
    EffectorState<T> e;
    Fields fields(j[i], elementPath(listName, i));
    declareParams<Type>(fields, e.params);
    for (const char* coord : Type::kCoordNames) {
      fields.allow(coord);
      fields.allow(std::string(coord) + "_dot");
    }
    fields.rejectUnknown();
    readParams<Type>(fields, e.params);
    for (int c = 0; c < Type::kNumCoords; ++c) {
      const std::string coord = Type::kCoordNames[static_cast<std::size_t>(c)];
      const std::string rate = coord + "_dot";
      e.q(c) = readNumber(fields.require(coord), fields.pathOf(coord));
      e.qDot(c) = readNumber(fields.require(rate), fields.pathOf(rate));
    }
    list->push_back(e);
  }
}

Scenario readScenario(const json& doc, const std::string& source) {
  if (!doc.is_object()) {
    fail(source, std::string("a scenario must be a JSON object, not ") + kindOf(doc));
  }
  Scenario s;
  Fields fields(doc, "");
  fields.allow("hub");
  for (const char* name : effectorListNames()) fields.allow(name);
  visitScenarioSections(s, [&](const SectionSpec& section, auto&&) { fields.allow(section.name); });
  fields.rejectUnknown();
  readHub(fields.require("hub"), &s);
  s.forEachList([&](auto& list) {
    using Entry = typename std::decay_t<decltype(list)>::value_type;
    if (const json* j = fields.find(Entry::Type::kListName)) readEffectorList(*j, &list);
  });
  visitScenarioSections(s, [&](const SectionSpec& section, auto&& visit) {
    if (const json* j = fields.find(section.name)) {
      Fields sectionFields(*j, section.name);
      declareFields(sectionFields, visit);
      sectionFields.rejectUnknown();
      readFields(sectionFields, visit);
    }
  });
  return s;
}

template <template <typename> class... Ts>
std::vector<const char*> listNames(gen::EffectorTypeList<Ts...>) {
  return {Ts<double>::kListName...};
}

}  // namespace

std::vector<const char*> effectorListNames() { return listNames(gen::EffectorTypes{}); }

std::size_t effectorCount(const Scenario& s, std::string_view listName) {
  std::size_t count = 0;
  s.forEachList([&](const auto& list) {
    using Entry = typename std::decay_t<decltype(list)>::value_type;
    if (listName == Entry::Type::kListName) count = list.size();
  });
  return count;
}

// control.K_file: K (and, when the file names them, the states and inputs) read from the file,
// relative to the scenario file's folder.
void loadGainFile(Scenario* s, const std::string& source) {
  ControlSettings& c = s->control;
  if (c.K_file.empty()) return;
  if (c.K.size() != 0) fail("control.K_file", "give K inline or K_file, not both");
  std::filesystem::path file(c.K_file);
  std::error_code ec;
  if (file.is_relative() && std::filesystem::is_regular_file(source, ec)) {
    file = std::filesystem::path(source).parent_path() / file;
  }
  GainFile gain = readGainFile(file.string(), "control.K_file");
  const auto agree = [&](const char* name, std::vector<std::string>* named, const std::vector<std::string>& fromFile) {
    if (fromFile.empty()) return;
    if (named->empty()) {
      *named = fromFile;
    } else if (*named != fromFile) {
      fail(std::string("control.") + name, std::string("differs from the ") + name + " the gain file '" +
                                               c.K_file + "' names");
    }
  };
  agree("states", &c.states, gain.states);
  agree("inputs", &c.inputs, gain.inputs);
  c.K = std::move(gain.K);
  c.K_source = file.string();
  c.K_file.clear();
}

Scenario parseScenario(std::string_view text, const std::string& source) {
  return detail::parseScenarioDocument(detail::parseDocument(text, source), source);
}

Scenario detail::parseScenarioDocument(const json& doc, const std::string& source) {
  Scenario s = readScenario(doc, source);
  loadGainFile(&s, source);
  validateScenario(s);
  return s;
}

std::pair<Scenario, Model> detail::parseScenarioAndModel(const json& doc, const std::string& source) {
  Scenario s = readScenario(doc, source);
  loadGainFile(&s, source);
  Model model = validatedModel(s);
  return {std::move(s), std::move(model)};
}

void detail::readSectionFields(const json& fields, const std::string& section, Scenario* s) {
  bool known = false;
  visitScenarioSections(*s, [&](const SectionSpec& spec, auto&& visit) {
    if (section != spec.name) return;
    known = true;
    Fields sectionFields(fields, spec.name);
    declareFields(sectionFields, visit);
    sectionFields.rejectUnknown();
    visit([&](const FieldSpec& field, auto& member, auto&...) {
      if (const json* j = sectionFields.find(field.name)) read(*j, sectionFields.pathOf(field.name), member);
    });
  });
  if (!known) throw std::invalid_argument("readSectionFields: no section '" + section + "'");
}

std::string readScenarioText(std::istream& in, const std::string& source, std::size_t maxBytes) {
  std::string text;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    const std::size_t got = static_cast<std::size_t>(in.gcount());
    if (const void* nul = std::memchr(chunk, '\0', got)) {
      fail(source, "contains a NUL byte at offset " +
                       std::to_string(text.size() + static_cast<std::size_t>(
                                                        static_cast<const char*>(nul) - chunk)) +
                       " (not a JSON text file)");
    }
    if (got > maxBytes - std::min(maxBytes, text.size())) {
      fail(source, "is larger than the limit of " + std::to_string(maxBytes) +
                       " bytes (the backsub command takes another from BACKSUB_MAX_SCENARIO_BYTES)");
    }
    text.append(chunk, got);
  }
  if (in.bad()) fail(source, "cannot read scenario file");
  return text;
}

namespace {
std::string readFileText(const std::string& path, std::size_t maxBytes, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, std::string("is a directory, not a ") + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open ") + what + ": " + std::strerror(errno));
  return readScenarioText(in, path, maxBytes);
}
}  // namespace

Scenario loadScenario(const std::string& path, std::size_t maxBytes) {
  return parseScenario(readFileText(path, maxBytes, "scenario file"), path);
}

std::string detail::readDocumentText(const std::string& path, std::size_t maxBytes) {
  return readFileText(path, maxBytes, "JSON file");
}

}  // namespace backsub

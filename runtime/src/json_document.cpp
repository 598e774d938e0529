#include <backsub/detail/json_document.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <utility>
#include <vector>

#include <backsub/errors.h>
#include <backsub/paths.h>
#include <backsub/scenario.h>

namespace backsub::detail {
namespace {

using nlohmann::json;

bool isTokenChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
}

bool isNonFiniteToken(const std::string& token) {
  static const std::set<std::string> words = {"NaN",  "-NaN",  "nan",  "-nan",  "Infinity",
                                              "-Infinity", "+Infinity", "inf", "-inf", "+inf"};
  if (words.count(token)) return true;
  const char first = token[0];
  if (!(std::isdigit(static_cast<unsigned char>(first)) || first == '-')) return false;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isinf(value);
}

// Replaces non-finite number tokens outside strings by the marker string, and "-0" by "-0.0"
// (the parser reads an integer -0 as +0). Returns false (and leaves *out alone) when there is
// neither, so parse errors keep the user's line and column.
bool markNonFinite(std::string_view text, std::string* out) {
  std::string result;
  result.reserve(text.size() + 32);
  bool changed = false;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '"') {  // copy a string literal verbatim, escapes included
      std::size_t j = i + 1;
      while (j < text.size() && text[j] != '"') j += (text[j] == '\\') ? 2 : 1;
      j = std::min(j + 1, text.size());
      result.append(text.substr(i, j - i));
      i = j;
    } else if (isTokenChar(c)) {
      std::size_t j = i;
      while (j < text.size() && isTokenChar(text[j])) ++j;
      const std::string token(text.substr(i, j - i));
      if (isNonFiniteToken(token)) {
        result += "\"\\u0001non-finite number\"";
        changed = true;
      } else if (token == "-0") {
        result += "-0.0";
        changed = true;
      } else {
        result += token;
      }
      i = j;
    } else {
      result += c;
      ++i;
    }
  }
  if (changed) *out = std::move(result);
  return changed;
}

// A first, SAX pass over the text that keeps no values: names the path of a duplicated key
// (which the DOM parser silently resolves) and bounds the nesting depth before a hostile
// document costs anything. nlohmann's callback parser would do both, but it rescans the parent
// array at every object's end: quadratic in the number of effectors.
class StructureCheck {
 public:
  explicit StructureCheck(std::string source) : source_(std::move(source)) {}

  bool null() { return valueDone(); }
  bool boolean(bool) { return valueDone(); }
  bool number_integer(json::number_integer_t) { return valueDone(); }
  bool number_unsigned(json::number_unsigned_t) { return valueDone(); }
  bool number_float(json::number_float_t, const json::string_t&) { return valueDone(); }
  bool string(json::string_t&) { return valueDone(); }
  bool binary(json::binary_t&) { return valueDone(); }
  bool start_object(std::size_t) { return open(true); }
  bool start_array(std::size_t) { return open(false); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(json::string_t& name) {
    Frame& top = frames_.back();
    top.key = name;
    if (!top.keys.insert(name).second) throw InputError(path() + ": duplicate field");
    return true;
  }
  [[noreturn]] bool parse_error(std::size_t, const std::string&, const json::exception& e) {
    throw e;  // reported by parseDocument like any parse error
  }

 private:
  struct Frame {
    bool isObject;
    std::set<std::string> keys;
    std::string key;        // current key (objects)
    std::size_t index = 0;  // current element (arrays)
  };

  bool open(bool isObject) {
    if (frames_.size() >= kMaxScenarioDepth) {
      // A field path when there is one ("hub.mass[0][0]..."), else the document's name.
      throw InputError((frames_.front().isObject ? "" : source_ + ": ") + path() +
                       ": nests objects and arrays more than " + std::to_string(kMaxScenarioDepth) +
                       " deep");
    }
    frames_.push_back(Frame{isObject, {}, {}, 0});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return valueDone();
  }
  bool valueDone() {
    if (!frames_.empty() && !frames_.back().isObject) ++frames_.back().index;
    return true;
  }

  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      p = f.isObject ? (p.empty() ? f.key : memberPath(p, f.key)) : elementPath(p, f.index);
    }
    return p;
  }

  std::string source_;
  std::vector<Frame> frames_;
};

std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

}  // namespace

json parseDocument(std::string_view text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    throw InputError(source + ": empty scenario file");
  }
  // The parser would stop at a NUL and ignore what follows; JSON text never contains one.
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    throw InputError(source + ": contains a NUL byte at offset " + std::to_string(nul) +
                     " (not a JSON text file)");
  }
  std::string marked;
  const std::string_view input = markNonFinite(text, &marked) ? std::string_view(marked) : text;
  try {
    StructureCheck check{source};
    json::sax_parse(input.begin(), input.end(), &check);
    return json::parse(input.begin(), input.end());
  } catch (const json::exception& e) {
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 3, ...".
    std::string what = e.what();
    const std::size_t bracket = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos) {
      what = what.substr(bracket + 2);
    }
    throw InputError(source + ": invalid JSON: " + oneLine(what));
  }
}

}  // namespace backsub::detail

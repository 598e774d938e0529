#include <backsub/paths.h>

#include <algorithm>
#include <limits>
#include <type_traits>

#include <backsub/errors.h>
#include <backsub/model.h>

namespace backsub {
std::vector<PathStep> parsePath(std::string_view path, const std::string& where, bool everyIndex) {
  const auto bad = [&]() {
    return InputError(where + ": '" + std::string(path) + "' is not a field path like hinged_rigid_bodies[0].k");
  };
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (true) {
    const std::size_t end = std::min(path.find_first_of(".[]", i), path.size());
    if (end == i) throw bad();
    steps.push_back({PathStep::Kind::kMember, std::string(path.substr(i, end - i)), 0});
    i = end;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos) throw bad();
      const std::string_view index = path.substr(i + 1, close - i - 1);
      if (index == "*" && everyIndex) {
        steps.push_back({PathStep::Kind::kEveryIndex, {}, 0});
      } else {
        // Digits only, no leading zero. An index past what size_t holds is kept as its largest
        // value: a well-formed path to an element no array has (no such object, not a bad path).
        if (index.empty() || index.find_first_not_of("0123456789") != std::string_view::npos ||
            (index.size() > 1 && index[0] == '0')) {
          throw bad();
        }
        constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max();
        std::size_t value = 0;
        for (const char d : index) {
          const auto digit = static_cast<std::size_t>(d - '0');
          value = value > (kMax - digit) / 10 ? kMax : value * 10 + digit;
        }
        steps.push_back({PathStep::Kind::kIndex, {}, value});
      }
      i = close + 1;
    }
    if (i == path.size()) return steps;
    if (path[i] != '.') throw bad();
    ++i;
  }
}

std::string pathString(const std::vector<PathStep>& steps) {
  std::string out;
  for (const PathStep& s : steps) {
    switch (s.kind) {
      case PathStep::Kind::kMember: out = out.empty() ? s.member : memberPath(out, s.member); break;
      case PathStep::Kind::kIndex: out = elementPath(out, s.index); break;
      case PathStep::Kind::kEveryIndex: out += "[*]"; break;
    }
  }
  return out;
}

std::string elementPath(std::string_view path, std::size_t index) {
  return std::string(path) + "[" + std::to_string(index) + "]";
}

std::string memberPath(std::string_view path, std::string_view member) {
  return std::string(path) + "." + std::string(member);
}

std::vector<std::string> entryPaths(std::string_view path, const std::vector<std::size_t>& shape) {
  std::vector<std::string> out{std::string(path)};
  for (const std::size_t n : shape) {
    std::vector<std::string> next;
    for (const std::string& p : out) {
      for (std::size_t i = 0; i < n; ++i) next.push_back(elementPath(p, i));
    }
    out = std::move(next);
  }
  return out;
}

std::vector<std::string> statePaths(const StateLayout& layout) {
  std::vector<std::string> out(static_cast<std::size_t>(layout.size()));
  for (const auto& [name, offset] : StateLayout::hubStates()) {
    const std::vector<std::string> entries = entryPaths(memberPath(kHubSection, name), {3});
    for (std::size_t i = 0; i < entries.size(); ++i) out[static_cast<std::size_t>(offset) + i] = entries[i];
  }
  for (const CoordinateSlot& s : layout.coordinateSlots()) {
    const std::string p = memberPath(elementPath(s.listName, s.index), s.name);
    out[static_cast<std::size_t>(s.offset)] = p;
    out[static_cast<std::size_t>(s.rateOffset)] = p + "_dot";
  }
  return out;
}

std::vector<std::string> inputPaths(const InputLayout& layout) { return layout.paths(); }

std::vector<std::string> parameterPaths(const Model& model) {
  std::vector<std::string> out;
  model.forEachStore([&](const auto& store) {
    using Type = typename std::decay_t<decltype(store)>::Type;
    for (std::size_t e = 0; e < store.params.size(); ++e) {
      const std::string prefix = std::is_same_v<Type, gen::Hub<double>> ? std::string(kHubSection)
                                                                        : elementPath(Type::kListName, e);
      Type::visitParams(store.params[e], [&](const char* name, gen::ParamRule, const auto& v) {
        using V = std::decay_t<decltype(v)>;
        const std::string path = memberPath(prefix, name);
        if constexpr (std::is_arithmetic_v<V>) {
          out.push_back(path);
        } else {
          for (int c = 0; c < V::ColsAtCompileTime; ++c) {  // column-major, as the rows
            for (int r = 0; r < V::RowsAtCompileTime; ++r) {
              const std::string entry = elementPath(path, static_cast<std::size_t>(r));
              out.push_back(V::ColsAtCompileTime == 1 ? entry : elementPath(entry, static_cast<std::size_t>(c)));
            }
          }
        }
      });
    }
  });
  const std::vector<std::string> inputs = inputPaths(model.inputs());
  out.insert(out.end(), inputs.begin(), inputs.begin() + InputLayout::kNumLoads);
  out.push_back(memberPath("gravity", "mu"));
  return out;
}

std::string stateColumnName(std::string_view statePath) {
  std::string_view p = statePath;
  const std::string hub = memberPath(kHubSection, "");
  if (p.substr(0, hub.size()) == hub) p.remove_prefix(hub.size());
  std::string out;
  for (const char c : p) {
    if (c == '.' || c == '[') {
      out += '_';
    } else if (c != ']') {
      out += c;
    }
  }
  return out;
}

std::string inputName(std::string_view inputPath) {
  const std::string loads = memberPath(kLoadsSection, "");
  return std::string(inputPath.substr(0, loads.size()) == loads ? inputPath.substr(loads.size()) : inputPath);
}

}  // namespace backsub

#include "view_page.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>

#include <backsub/diagnostics.h>
#include <backsub/errors.h>
#include <backsub/number_format.h>
#include <backsub/poses.h>

#include "output_file.h"

namespace backsub::cli {
namespace {

// Shortest form that reads back to the same double (JSON has no NaN or infinity; states are
// finite once checked).
void appendNumber(std::string* out, double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out->append(buf, end);
}

template <class Range>
void appendArray(std::string* out, const Range& values) {
  out->push_back('[');
  bool first = true;
  for (double v : values) {
    if (!first) out->push_back(',');
    first = false;
    appendNumber(out, v);
  }
  out->push_back(']');
}

void appendVec(std::string* out, const Vec3& v) { appendArray(out, std::vector<double>{v(0), v(1), v(2)}); }

void appendRowMajor(std::string* out, const Mat3& m) {
  appendArray(out, std::vector<double>{m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2),
                                       m(2, 0), m(2, 1), m(2, 2)});
}

void appendRows(std::string* out, const Mat3& m) {
  out->push_back('[');
  for (int i = 0; i < 3; ++i) {
    if (i) out->push_back(',');
    appendVec(out, m.row(i).transpose());
  }
  out->push_back(']');
}

// Names are model and list names ([A-Za-z0-9_[].]) and the u_* column headers, which a CSV may
// spell with anything: escape what JSON and an HTML script element must not see raw.
void appendString(std::string* out, const std::string& s) {
  out->push_back('"');
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(c);
    } else if (u < 0x20 || c == '<' || c == '>' || c == '&') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out->append(buf);
    } else {
      out->push_back(c);
    }
  }
  out->push_back('"');
}

std::vector<std::string> splitCommas(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.emplace_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool startsWithU(const std::string& name) { return name.size() > 2 && name.compare(0, 2, "u_") == 0; }

// The state with every sprung coordinate (a deflection held by a spring) times `factor`.
Eigen::VectorXd magnified(const Model& model, Eigen::VectorXd x, double factor) {
  forEachEffector(model, [&](auto tag, std::size_t, const auto&, Eigen::Index offset) {
    using Type = typename decltype(tag)::template Type<double>;
    for (int j = 0; j < Type::kNumCoords; ++j) {
      if (Type::kCoordSprung[static_cast<std::size_t>(j)]) x(offset + j) *= factor;
    }
  });
  return x;
}

// The uniform box with the body's principal moments: principal axes P (dcm_PX, rows are P's axes
// in X components, a right-handed set) and half side lengths; sides of a thin plate are 0.
void appendShape(std::string* out, const BodyPose& b) {
  if (b.pointMass) {
    *out += "\"shape\":{\"kind\":\"point\"}";
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(b.I_F);
  Mat3 V = eig.eigenvectors();  // columns: principal axes in X components
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  const Vec3 l = eig.eigenvalues();
  Vec3 half;
  for (int i = 0; i < 3; ++i) {
    const double sq = 6 * (l((i + 1) % 3) + l((i + 2) % 3) - l(i)) / b.mass;
    half(i) = sq > 0 ? std::sqrt(sq) / 2 : 0;
  }
  *out += "\"shape\":{\"kind\":\"box\",\"half_extents\":";
  appendVec(out, half);
  *out += ",\"dcm_PX\":";
  appendRowMajor(out, V.transpose());
  out->push_back('}');
}

}  // namespace

std::vector<std::size_t> thinnedFrames(std::size_t n, std::size_t budget) {
  std::vector<std::size_t> frames;
  if (n == 0) return frames;
  if (n <= budget || budget < 2) {
    for (std::size_t i = 0; i < n; ++i) frames.push_back(i);
    return frames;
  }
  for (std::size_t k = 0; k < budget; ++k) {
    // Rounded k (n - 1) / (budget - 1), in integers: 0 and n - 1 exactly, increasing (n > budget).
    frames.push_back((2 * k * (n - 1) + (budget - 1)) / (2 * (budget - 1)));
  }
  return frames;
}

void checkRunShape(const RunSeries& run, const Model& model, const std::string& source) {
  const Eigen::Index n = model.layout().size();
  if (run.t.empty()) throw InputError(source + ": has no time samples");
  if (run.states.rows() != static_cast<Eigen::Index>(run.t.size()) || run.states.cols() != n) {
    throw InputError(source + ": states are " + std::to_string(run.states.rows()) + " x " +
                     std::to_string(run.states.cols()) + ", the scenario needs " +
                     std::to_string(run.t.size()) + " x " + std::to_string(n));
  }
  for (const auto& [name, values] : run.inputs) {
    if (values.size() != run.t.size()) throw InputError(source + ": input " + name + " has the wrong length");
  }
  if (!run.states.allFinite()) throw InputError(source + ": holds a non-finite state");
  for (std::size_t i = 1; i < run.t.size(); ++i) {
    if (!(run.t[i] > run.t[i - 1])) {
      throw InputError(source + ": times do not increase at t = " + formatRoundTrip(run.t[i]) + " s");
    }
  }
}

void checkRunMatchesScenario(const RunSeries& run, const Model& model, const Scenario& scenario,
                             const std::string& source) {
  const Eigen::Index n = model.layout().size();
  if (run.t.front() != 0) {
    throw InputError(source + ": starts at t = " + formatRoundTrip(run.t.front()) +
                     " s, not at 0: not a whole run of the scenario");
  }
  const Eigen::VectorXd x0 = initialState(scenario, model);
  const std::vector<std::string> names = model.layout().stateNames();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double csv = run.states(0, i), expected = x0(i);
    if (std::abs(csv - expected) > 1e-12 * std::max(1.0, std::abs(expected))) {
      throw InputError(source + ": " + names[static_cast<std::size_t>(i)] + " starts at " +
                       formatRoundTrip(csv) + ", the scenario's initial state has " +
                       formatRoundTrip(expected) + " (a run of another scenario?)");
    }
  }
  const double duration = scenario.simulation.duration;
  if (std::abs(run.t.back() - duration) > 1e-9 * std::max(1.0, duration)) {
    throw InputError(source + ": ends at t = " + formatRoundTrip(run.t.back()) +
                     " s, the scenario runs to " + formatRoundTrip(duration) +
                     " s (truncated, or a run of another scenario)");
  }
}

RunSeries readRunCsv(const std::string& path, const Model& model, const Scenario& scenario) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the run (" + std::generic_category().message(errno) + ")");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.empty()) throw InputError(path + ": is empty (no header, no rows)");
  if (text.back() != '\n') {
    throw InputError(path + ": its last line is cut short (no line end): the file is truncated");
  }

  std::size_t pos = 0, lineNumber = 0;
  auto nextLine = [&](std::string_view* line) {
    if (pos >= text.size()) return false;
    const std::size_t end = text.find('\n', pos);
    *line = std::string_view(text).substr(pos, end - pos);
    pos = end + 1;
    ++lineNumber;
    return true;
  };

  std::string_view headerLine;
  nextLine(&headerLine);
  const std::vector<std::string> header = splitCommas(headerLine);
  std::vector<std::string> expected{"t"};
  for (const std::string& s : model.layout().stateNames()) expected.push_back(s);
  const auto& diag = diagnosticColumnNames();

  // Which header column holds each expected one; u_* columns are inputs, diagnostics are skipped.
  std::vector<std::size_t> stateColumn;
  RunSeries run;
  std::vector<std::size_t> inputColumn;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& name = header[c];
    if (startsWithU(name) && c > 0) {
      run.inputs.push_back({name, {}});
      inputColumn.push_back(c);
      continue;
    }
    if (stateColumn.size() < expected.size()) {
      if (name != expected[stateColumn.size()]) {
        throw InputError(path + ": column " + std::to_string(c + 1) + " is '" + name +
                         "' where the scenario's run has '" + expected[stateColumn.size()] +
                         "' (a run of another scenario?)");
      }
      stateColumn.push_back(c);
      continue;
    }
    if (std::find(diag.begin(), diag.end(), name) == diag.end()) {
      throw InputError(path + ": column " + std::to_string(c + 1) + " '" + name +
                       "' is neither a state of the scenario, a diagnostic nor an input (u_*)");
    }
  }
  if (stateColumn.size() < expected.size()) {
    throw InputError(path + ": has no column '" + expected[stateColumn.size()] +
                     "' (a run of another scenario?)");
  }

  std::vector<std::vector<double>> rows;
  std::string_view line;
  std::vector<double> values(header.size());
  while (nextLine(&line)) {
    std::size_t field = 0, start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      if (field < values.size()) {
        const char* first = line.data() + start;
        const char* last = line.data() + end;
        const auto [ptr, ec] = std::from_chars(first, last, values[field]);
        if (ec != std::errc() || ptr != last || first == last) {
          throw InputError(path + ": line " + std::to_string(lineNumber) + ", column '" +
                           header[field] + "': '" + std::string(first, last) + "' is not a number");
        }
      }
      ++field;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (field != header.size()) {
      throw InputError(path + ": line " + std::to_string(lineNumber) + " has " + std::to_string(field) +
                       " fields, the header " + std::to_string(header.size()) + " (truncated or damaged)");
    }
    rows.push_back(values);
  }
  if (rows.empty()) throw InputError(path + ": has a header but no rows: the file is truncated");

  const Eigen::Index n = model.layout().size();
  run.t.resize(rows.size());
  run.states.resize(static_cast<Eigen::Index>(rows.size()), n);
  for (auto& input : run.inputs) input.second.resize(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    run.t[r] = rows[r][stateColumn[0]];
    for (Eigen::Index i = 0; i < n; ++i) {
      run.states(static_cast<Eigen::Index>(r), i) = rows[r][stateColumn[static_cast<std::size_t>(i + 1)]];
    }
    for (std::size_t k = 0; k < inputColumn.size(); ++k) run.inputs[k].second[r] = rows[r][inputColumn[k]];
  }
  checkRunShape(run, model, path);
  checkRunMatchesScenario(run, model, scenario, path);
  return run;
}

std::string viewPage(const Model& model, const RunSeries& run, const ViewSettings& settings) {
  const std::vector<std::size_t> frames = thinnedFrames(run.t.size(), settings.frameBudget);
  const bool magnify = settings.magnify != 1;
  const std::size_t nb = numBodies(model);

  // Poses per frame, true and (when magnified) drawn.
  std::vector<std::vector<BodyPose>> poses, drawn;
  poses.reserve(frames.size());
  std::vector<double> energyDrift;
  double e0 = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Eigen::VectorXd x = run.states.row(static_cast<Eigen::Index>(frames[k])).transpose();
    poses.push_back(bodyPoses(model, x));
    if (magnify) drawn.push_back(bodyPoses(model, magnified(model, x, settings.magnify)));
    const double e = diagnostics(model, x).totalEnergy;
    if (k == 0) e0 = e;
    energyDrift.push_back(e0 != 0 ? (e - e0) / std::abs(e0) : e - e0);
  }

  std::string scene;
  scene.reserve(frames.size() * nb * 260 + 4096);
  scene += "{\"t\":";
  std::vector<double> times;
  for (std::size_t f : frames) times.push_back(run.t[f]);
  appendArray(&scene, times);
  scene += ",\"bodies\":[";
  for (std::size_t b = 0; b < nb; ++b) {
    const BodyPose& first = poses[0][b];
    if (b) scene.push_back(',');
    scene += "{\"effector\":";
    appendString(&scene, first.effector);
    scene += ",\"body\":";
    appendString(&scene, first.body);
    scene += ",\"mass\":";
    appendNumber(&scene, first.mass);
    scene += ",\"I_c\":";
    appendRows(&scene, first.I_F);
    scene.push_back(',');
    appendShape(&scene, first);
    if (!first.axis_B.isZero(0)) {
      // The hinge or spin axis is fixed in the body it turns: given once, in X, from the center.
      scene += ",\"axis_X\":";
      appendVec(&scene, first.dcm_FB * first.axis_B);
      scene += ",\"axisPoint_X\":";
      appendVec(&scene, first.dcm_FB * (first.axisPoint_B - first.r_B));
    }
    for (const auto* set : {&poses, &drawn}) {
      if (set->empty()) continue;
      const bool isDrawn = set == &drawn;
      scene += isDrawn ? ",\"drawn_r_cN_N\":[" : ",\"r_cN_N\":[";
      for (std::size_t k = 0; k < frames.size(); ++k) {
        if (k) scene.push_back(',');
        appendVec(&scene, (*set)[k][b].r_cN_N);
      }
      scene += isDrawn ? "],\"drawn_dcm_XN\":[" : "],\"dcm_XN\":[";
      for (std::size_t k = 0; k < frames.size(); ++k) {
        if (k) scene.push_back(',');
        appendRowMajor(&scene, (*set)[k][b].dcm_FN);
      }
      scene.push_back(']');
    }
    scene.push_back('}');
  }
  scene += "]}";

  // What the page says and plots beside the scene.
  std::string view = "{\"title\":";
  appendString(&view, settings.title);
  view += ",\"frames\":{\"shown\":" + std::to_string(frames.size()) +
          ",\"of\":" + std::to_string(run.t.size()) + ",\"budget\":" + std::to_string(settings.frameBudget) + "}";
  view += ",\"magnify\":";
  appendNumber(&view, settings.magnify);
  view += ",\"plots\":[";
  auto series = [&](const std::string& name, auto&& value) {
    view += "{\"name\":";
    appendString(&view, name);
    view += ",\"values\":[";
    for (std::size_t k = 0; k < frames.size(); ++k) {
      if (k) view.push_back(',');
      appendNumber(&view, value(k));
    }
    view += "]}";
  };
  auto stateSeries = [&](const std::string& name, Eigen::Index column) {
    series(name, [&](std::size_t k) { return run.states(static_cast<Eigen::Index>(frames[k]), column); });
  };
  view += "{\"title\":\"attitude sigma_BN (MRP)\",\"series\":[";
  for (int i = 0; i < 3; ++i) {
    if (i) view.push_back(',');
    stateSeries("sigma_BN_" + std::to_string(i), StateLayout::kAttitude + i);
  }
  view += "]},{\"title\":\"hub rate omega_BN_B, rad/s\",\"series\":[";
  for (int i = 0; i < 3; ++i) {
    if (i) view.push_back(',');
    stateSeries("omega_BN_B_" + std::to_string(i), StateLayout::kRate + i);
  }
  view += "]},{\"title\":\"relative energy drift (E - E0) / |E0|\",\"series\":[";
  series("energy drift", [&](std::size_t k) { return energyDrift[k]; });
  view += "]}";
  if (!run.inputs.empty()) {
    view += ",{\"title\":\"inputs u\",\"series\":[";
    for (std::size_t i = 0; i < run.inputs.size(); ++i) {
      if (i) view.push_back(',');
      series(run.inputs[i].first, [&](std::size_t k) { return run.inputs[i].second[frames[k]]; });
    }
    view += "]}";
  }
  view += "]}";

  std::string page;
  const std::string& script = viewerScript();
  page.reserve(scene.size() + view.size() + script.size() + 1024);
  page += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>backsub view: ";
  for (const char c : settings.title) {
    if (c == '<') page += "&lt;";
    else if (c == '&') page += "&amp;";
    else page.push_back(c);
  }
  page += "</title>\n</head>\n<body>\n<script type=\"application/json\" id=\"backsub-scene\">";
  page += scene;
  page += "</script>\n<script type=\"application/json\" id=\"backsub-view\">";
  page += view;
  page += "</script>\n<script>\n";
  page += script;
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

std::size_t writeViewPage(const std::string& outPath, const std::vector<std::string>& inputs,
                          const Model& model, const RunSeries& run, const ViewSettings& settings) {
  for (const std::string& input : inputs) {
    if (input == outPath || sameFile(input, outPath)) {  // links and hard links included
      throw InputError(outPath + ": is an input of this page ('" + input + "'); name another file");
    }
  }
  checkRunShape(run, model, "the run");
  const std::string page = viewPage(model, run, settings);
  AtomicOutputFile file(outPath);
  file.write(page);
  AtomicOutputFile::commitAll({&file});
  return page.size();
}

}  // namespace backsub::cli

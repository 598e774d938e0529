#pragma once
// `backsub view` (docs/viewer.md): a run read back and turned into one self-contained HTML page
// that draws every body of the model (runtime's bodyPoses, from the generated code) in 3D.
// Shared by the command and the Python package (Result.view()).

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include <backsub/model.h>
#include <backsub/scenario.h>

namespace backsub::cli {

// A run's time history: what the page needs of `simulate --out`'s CSV or of a Python result.
struct RunSeries {
  std::vector<double> t;
  Eigen::MatrixXd states;  // one row per time, the model's state layout
  std::vector<std::pair<std::string, std::vector<double>>> inputs;  // the u_* columns, as named
};

struct ViewSettings {
  std::string title;            // the scenario's name on the page
  std::size_t frameBudget = 2000;  // at most this many frames on the page (first and last kept)
  double magnify = 1;           // sprung coordinates (deflections) drawn this many times larger
};

// Reads a CSV written by `backsub simulate SCENARIO --out PATH`. Its columns must be t, the
// model's state names in order and the diagnostic columns; u_* columns (closed loop) may stand
// anywhere after t. The first row must be the scenario's initial state at t = 0, the last row
// the end of the run (t = duration), every row complete. Throws InputError naming PATH and the
// column, row or time that does not match.
RunSeries readRunCsv(const std::string& path, const Model& model, const Scenario& scenario);

// What every run must be: one state of the model's size per time, finite, times increasing.
void checkRunShape(const RunSeries& run, const Model& model, const std::string& source);
// That it is a whole run of `scenario`: the initial state at t = 0, the end at its duration.
void checkRunMatchesScenario(const RunSeries& run, const Model& model, const Scenario& scenario,
                             const std::string& source);

// Indices of the frames kept for a run of n samples under `budget`: all when n <= budget, else
// `budget` indices spread evenly, the first and the last included.
std::vector<std::size_t> thinnedFrames(std::size_t n, std::size_t budget);

// The page (docs/viewer.md, SPEC section 8): the scene JSON, the plots and the viewer script.
std::string viewPage(const Model& model, const RunSeries& run, const ViewSettings& settings);

// Writes the page to outPath (a temporary file renamed when complete, frontend/output_file.h), after
// refusing an outPath that names one of `inputs` (the scenario, the run). Returns its size.
std::size_t writeViewPage(const std::string& outPath, const std::vector<std::string>& inputs,
                          const Model& model, const RunSeries& run, const ViewSettings& settings);

// The viewer script embedded in every page (viewer/dist/viewer.js, built from viewer/src).
const std::string& viewerScript();

}  // namespace backsub::cli

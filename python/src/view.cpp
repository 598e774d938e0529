// The viewer page from Python (docs/viewer.md): Result.view() and `python3 -m backsub view`,
// through the same page writer as `backsub view` (viewer/view_page.h).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "core.h"
#include "view_page.h"

namespace backsub::python {

void bindView(py::module_& m) {
  m.def(
      "view_csv",
      [](const std::string& scenarioPath, const std::string& runPath, const std::string& outPath,
         std::size_t frames, double magnify) {
        const Scenario scenario = loadScenario(scenarioPath);
        const Model model = buildModel(scenario);
        const cli::RunSeries run = cli::readRunCsv(runPath, model, scenario);
        cli::ViewSettings settings;
        settings.title = scenarioPath;
        settings.frameBudget = frames;
        settings.magnify = magnify;
        return cli::writeViewPage(outPath, {scenarioPath, runPath}, model, run, settings);
      },
      py::arg("scenario"), py::arg("run"), py::arg("out"), py::arg("frames") = 2000,
      py::arg("magnify") = 1.0,
      "Writes the viewer page of a `backsub simulate --out` CSV (the checks of `backsub view`); "
      "returns the page's size in bytes.");
  m.def(
      "view_run",
      [](const System& system, const std::vector<double>& t, const Eigen::MatrixXd& states,
         const std::string& outPath, const std::string& title, std::size_t frames, double magnify) {
        cli::RunSeries run;
        run.t = t;
        run.states = states;
        cli::ViewSettings settings;
        settings.title = title;
        settings.frameBudget = frames;
        settings.magnify = magnify;
        return cli::writeViewPage(outPath, {}, *system.model, run, settings);
      },
      py::arg("system"), py::arg("t"), py::arg("states"), py::arg("out"), py::arg("title"),
      py::arg("frames") = 2000, py::arg("magnify") = 1.0,
      "Writes the viewer page of a run of `system` (times and states); returns its size in bytes.");
}

}  // namespace backsub::python

#include "batch_file.h"

#include <netcdf.h>
#include <netcdf_mem.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include <backsub/detail/rk4.h>

namespace backsub::cli {
namespace {

void check(int status, const char* what) {
  if (status != NC_NOERR) {
    throw std::runtime_error(std::string("writing the batch file: ") + what + ": " + nc_strerror(status));
  }
}

// What the columns of diagnosticColumnNames() measure.
const char* diagnosticUnits(const std::string& name) {
  return name.find("energy") != std::string::npos ? "J" : "kg m2 s-1";
}

// Units of every state entry: the hub's are fixed; an effector coordinate's depend on its type
// (an angle in rad, a displacement in m: docs/effector-types.md).
std::vector<std::string> stateUnits(const StateLayout& layout) {
  std::vector<std::string> units(static_cast<std::size_t>(layout.size()), "");
  const char* hub[] = {"m", "m s-1", "1", "rad s-1"};
  for (int i = 0; i < StateLayout::kHubSize; ++i) units[static_cast<std::size_t>(i)] = hub[i / 3];
  for (const CoordinateSlot& s : layout.coordinateSlots()) {
    units[static_cast<std::size_t>(s.offset)] = "rad or m (docs/effector-types.md)";
    units[static_cast<std::size_t>(s.rateOffset)] = "rad s-1 or m s-1 (docs/effector-types.md)";
  }
  return units;
}

class Writer {
 public:
  Writer() { check(nc_create_mem("batch.nc", NC_NETCDF4, 1 << 20, &id_), "nc_create_mem"); }
  ~Writer() {
    if (open_) {
      NC_memio memio{};
      if (nc_close_memio(id_, &memio) == NC_NOERR) std::free(memio.memory);
    }
  }
  int dim(const char* name, std::size_t size) {
    int d;
    check(nc_def_dim(id_, name, size, &d), name);
    return d;
  }
  int var(const char* name, nc_type type, std::initializer_list<int> dims, const char* units,
          const char* longName) {
    int v;
    const std::vector<int> ds(dims);
    check(nc_def_var(id_, name, type, static_cast<int>(ds.size()), ds.data(), &v), name);
    if (ds.size() >= 2) check(nc_def_var_deflate(id_, v, 1, 1, 1), name);  // shuffle, level 1
    if (units) text(v, "units", units);
    if (longName) text(v, "long_name", longName);
    if (type == NC_DOUBLE) {
      const double fill = std::numeric_limits<double>::quiet_NaN();
      check(nc_def_var_fill(id_, v, NC_FILL, &fill), name);
    }
    return v;
  }
  void text(int v, const char* name, const std::string& value) {
    check(nc_put_att_text(id_, v, name, value.size(), value.c_str()), name);
  }
  void number(int v, const char* name, double value) {
    check(nc_put_att_double(id_, v, name, NC_DOUBLE, 1, &value), name);
  }
  void endDefinitions() { check(nc_enddef(id_), "nc_enddef"); }
  void put(int v, const double* data) { check(nc_put_var_double(id_, v, data), "nc_put_var_double"); }
  void put(int v, const long long* data) { check(nc_put_var_longlong(id_, v, data), "nc_put_var_longlong"); }
  void put(int v, const std::vector<std::string>& strings) {
    std::vector<const char*> p;
    for (const std::string& s : strings) p.push_back(s.c_str());
    check(nc_put_var_string(id_, v, p.data()), "nc_put_var_string");
  }
  void putStrided(int v, const double* data, std::size_t rows, std::size_t stride) {
    // One column of a (rows, stride) array: a (instance, output) slice of the diagnostics.
    std::vector<double> column(rows);
    for (std::size_t r = 0; r < rows; ++r) column[r] = data[r * stride];
    put(v, column.data());
  }
  std::string close() {
    NC_memio memio{};
    open_ = false;
    check(nc_close_memio(id_, &memio), "nc_close_memio");
    std::string bytes(static_cast<const char*>(memio.memory), memio.size);
    std::free(memio.memory);
    return bytes;
  }

 private:
  int id_ = -1;
  bool open_ = true;
};

}  // namespace

std::string batchFileBytes(const BatchFileContents& c) {
  const BatchModel& model = *c.model;
  const StateLayout& layout = model.layout();
  const std::size_t instances = model.size(), outputs = c.times.size();
  const std::size_t states = static_cast<std::size_t>(layout.size());
  const auto& diagNames = diagnosticColumnNames();

  Writer w;
  const int dInstance = w.dim("instance", instances);
  // Named "time", as the time variable: xarray indexes and selects by it (ds.sel(time=5.0)).
  const int dOutput = w.dim("time", outputs);
  const int dState = w.dim("state", states);
  const InputLayout& inputLayout = model.instance(0).inputs();
  const std::size_t inputs = static_cast<std::size_t>(inputLayout.size());  // >= 6: the loads
  const int dInput = w.dim("input", inputs);
  // NetCDF reads a dimension of length 0 as unlimited: without varied fields there is none.
  const bool haveParameters = !c.parameterNames.empty();
  const int dParameter = haveParameters ? w.dim("parameter", c.parameterNames.size()) : -1;
  const int vInstance = w.var("instance", NC_INT64, {dInstance}, nullptr, "instance index");
  const int vTime = w.var("time", NC_DOUBLE, {dOutput}, "s", "time of the output");
  const int vStateName = w.var("state", NC_STRING, {dState}, nullptr, "state entry (docs/runtime.md: StateLayout)");
  const int vStateUnits = w.var("state_units", NC_STRING, {dState}, nullptr, "units of each state entry");
  const int vInputName = w.var("input", NC_STRING, {dInput}, nullptr, "input entry (docs/control.md: InputLayout)");
  const int vInputUnits = w.var("input_units", NC_STRING, {dInput}, nullptr, "units of each input entry");
  const int vParamName = haveParameters ? w.var("parameter", NC_STRING, {dParameter}, nullptr, "scenario field") : -1;
  const int vStates = w.var("states", NC_DOUBLE, {dInstance, dOutput, dState}, nullptr,
                            "state at each output; NaN once the instance failed");
  w.text(vStates, "units_variable", "state_units");
  w.text(vStates, "coordinates", "time");
  const int vInputs = w.var("inputs", NC_DOUBLE, {dInstance, dOutput, dInput}, nullptr,
                            "inputs u held from each output's time on (a sample then comes first: the u_ CSV "
                            "columns); the scenario's values for an instance without a controller; NaN once "
                            "the instance failed");
  w.text(vInputs, "units_variable", "input_units");
  w.text(vInputs, "coordinates", "time");
  const int vSaturated = w.var("saturated_time", NC_DOUBLE, {dInstance, dInput}, "s",
                               "time each input spent clipped to its control.limits");
  const int vFinal = w.var("final_state", NC_DOUBLE, {dInstance, dState}, nullptr,
                           "state at the end, or the last finite state of a failed instance");
  w.text(vFinal, "units_variable", "state_units");
  std::vector<int> vDiag;
  for (const char* name : diagNames) {
    vDiag.push_back(w.var(name, NC_DOUBLE, {dInstance, dOutput}, diagnosticUnits(name),
                          "conserved quantity (backsub simulate --out column)"));
    w.text(vDiag.back(), "coordinates", "time");
  }
  const int vFailedStep = w.var("failed_step", NC_INT64, {dInstance}, nullptr,
                                "0, or the RK4 step whose state became non-finite, or at whose end the "
                                "controller set a non-finite input");
  const int vFailureTime = w.var("failure_time", NC_DOUBLE, {dInstance}, "s",
                                 "end time of the failed step; NaN when the instance did not fail");
  const int vParams = haveParameters ? w.var("parameters", NC_DOUBLE, {dInstance, dParameter}, nullptr,
                                             "value of each varied scenario field (units: docs/effector-types.md)")
                                     : -1;
  w.text(NC_GLOBAL, "title", "backsub batch rollout");
  w.text(NC_GLOBAL, "format", "backsub-batch 1 (docs/batch-file.md)");
  w.text(NC_GLOBAL, "integrator", "rk4");
  w.text(NC_GLOBAL, "simd", simdTargetName(c.stats.simd));
  w.number(NC_GLOBAL, "threads", c.stats.threads);
  const SimulationSettings& sim = c.settings.simulation;
  w.number(NC_GLOBAL, "dt", sim.integrator.dt);
  w.number(NC_GLOBAL, "duration", sim.duration);
  w.number(NC_GLOBAL, "output_every", sim.outputEvery);
  for (const auto& [name, value] : c.attributes) w.text(NC_GLOBAL, name.c_str(), value);
  w.endDefinitions();

  std::vector<long long> index(instances), failed(instances);
  std::vector<double> failureTime(instances, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < instances; ++i) {
    index[i] = static_cast<long long>(i);
    failed[i] = (*c.failedStep)[i];
    if (failed[i] != 0) {
      failureTime[i] = detail::rk4StepEndTime(failed[i], c.stats.steps, sim.integrator.dt, sim.duration);
    }
  }
  w.put(vInstance, index.data());
  w.put(vTime, c.times.data());
  w.put(vStateName, layout.stateNames());
  w.put(vStateUnits, stateUnits(layout));
  w.put(vInputName, inputLayout.names());
  w.put(vInputUnits, inputLayout.units());
  if (haveParameters) w.put(vParamName, c.parameterNames);
  w.put(vInputs, c.inputs->data());
  w.put(vSaturated, c.saturatedTime->data());
  w.put(vStates, c.states->data());
  w.put(vFinal, c.finalStates->data());
  for (std::size_t k = 0; k < vDiag.size(); ++k) {
    w.putStrided(vDiag[k], c.diagnostics->data() + k, instances * outputs, BatchShape::kDiagnostics);
  }
  w.put(vFailedStep, failed.data());
  w.put(vFailureTime, failureTime.data());
  if (haveParameters) w.put(vParams, c.parameters.data());
  return w.close();
}

}  // namespace backsub::cli

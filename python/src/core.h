#pragma once
// The backsub._core extension: a parsed scenario with its const model (System), simulation
// histories whose arrays are views of C++ buffers (History), batch rollouts of many Systems, and
// the registry as data.

#include <pybind11/pybind11.h>

#include <memory>

#include <nlohmann/json_fwd.hpp>

#include <backsub/model.h>
#include <backsub/scenario.h>
#include <backsub/simd.h>

namespace backsub::python {
namespace py = pybind11;

// A validated scenario and the model built from it, shared read-only (also while the GIL is
// released).
struct System {
  Scenario scenario;
  std::shared_ptr<const Model> model;
  // The scenario as a JSON document, made by the first with_overrides() or
  // check_control_overrides() of this System (nominalDocument in batch.cpp, the GIL held: nothing
  // else writes it; each reads it through its own shared_ptr copy) and kept for the next: a
  // campaign derives every run from one base System.
  mutable std::shared_ptr<const nlohmann::json> document;

  explicit System(Scenario s) : scenario(std::move(s)), model(std::make_shared<Model>(buildModel(scenario))) {}
  System(Scenario s, Model m) : scenario(std::move(s)), model(std::make_shared<Model>(std::move(m))) {}
};

// The SIMD target of back-substitution and of batch_rollout() without simd=: the environment's
// BACKSUB_SIMD (the module is an edge; the library reads no environment), else the widest this
// CPU runs. `kernelsOnly` for the batch. Throws InputError naming BACKSUB_SIMD.
SimdTarget environmentSimdTarget(bool kernelsOnly = false);

void bindRegistry(py::module_& m);
void bindSystem(py::module_& m);
void bindBatch(py::module_& m);  // after bindSystem
void bindLinear(py::module_& m);  // after bindSystem
void bindView(py::module_& m);   // after bindSystem

}  // namespace backsub::python

#pragma once
// Everything a simulation needs: the model, the derivative path, diagnostics, integrators.
// Start reading at dynamics.h.

#include <backsub/diagnostics.h>
#include <backsub/dynamics.h>
#include <backsub/evaluator.h>
#include <backsub/integrators.h>
#include <backsub/methods.h>
#include <backsub/model.h>
#include <backsub/poses.h>
#include <backsub/state_layout.h>

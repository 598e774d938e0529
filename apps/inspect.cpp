// `backsub derivatives` and `backsub validate`: look at a scenario without integrating it.

#include <cmath>
#include <iostream>
#include <stdexcept>

#include "cli.h"
#include "input.h"
#include "json_text.h"
#include "runnable.h"

namespace backsub::cli {

int runDerivatives(const Options& o) {
  const Input input = loadInput(o.scenarioPath);
  const Model model = buildModel(input.scenario);
  const Eigen::VectorXd x = initialState(input.scenario, model);
  Eigen::VectorXd xDot(x.size());
  Evaluator(model, o.method, simdTarget(o)).derivatives(x, &xDot);
  if (!xDot.allFinite()) {
    throw std::runtime_error(input.name + ": the state derivative is not finite (singular system?)");
  }

  Json out = Json::object();
  out["hub"] = Json{{"rDDot_BN_N", toJson(xDot.segment<3>(StateLayout::kVelocity))},
                    {"omegaDot_BN_B", toJson(xDot.segment<3>(StateLayout::kRate))}};
  for (const char* list : effectorListNames()) {
    out[list] = Json::array();
    const std::size_t count = effectorCount(input.scenario, list);
    for (std::size_t i = 0; i < count; ++i) out[list].push_back(Json::object());
  }
  // Coordinate slots come in state order; a second derivative sits at the rate's index in xDot.
  for (const CoordinateSlot& slot : model.layout().coordinateSlots()) {
    out[slot.listName][slot.index][std::string(slot.name) + "_ddot"] =
        xDot(static_cast<Eigen::Index>(slot.rateOffset));
  }
  std::cout << toJsonText(out, NumberFormat::kSeventeenDigits);
  return 0;
}

int runValidate(const Options& o) {
  const Input input = loadInput(o.scenarioPath);
  // The model checks its parameters too; one derivative and the diagnostics show that the
  // numbers fit in double precision.
  const Model model = buildModel(input.scenario);
  requireRunnable(input.name, input.scenario, model);
  if (const std::string warning = stepSizeWarning(input.scenario, model); !warning.empty()) {
    std::cerr << "backsub: " << warning << std::endl;
  }
  std::cout << "ok\n";
  return 0;
}

}  // namespace backsub::cli

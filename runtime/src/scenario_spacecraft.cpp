// Scenario <-> Model and its state vector. Kept apart from parsing so that tools which only
// read and write scenario files do not pull in the dynamics.

#include <backsub/dynamics.h>
#include <backsub/scenario.h>

namespace backsub {

Model buildModel(const Scenario& s) {
  Model model(s.hub);
  s.forEachList([&](const auto& list) {
    for (const auto& e : list) model.add(typename std::decay_t<decltype(e)>::Tag{}, e.params);
  });
  model.setExternalLoads(s.force_B, s.torque_B);
  model.setGravity(s.mu);
  return model;
}

Eigen::VectorXd initialState(const Scenario& s, const Model& model) {
  const StateLayout& L = model.layout();
  Eigen::VectorXd x = L.pack(s.hubState);
  s.forEachList([&](const auto& list) {
    using E = std::decay_t<decltype(list[0])>;
    constexpr int n = E::Type::kNumCoords;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Eigen::Index offset = L.coordinates(typename E::Tag{}, i);
      x.segment<n>(offset) = list[i].q;
      x.segment<n>(offset + n) = list[i].qDot;
    }
  });
  return x;
}

void setInitialState(Scenario* s, const Model& model, const Eigen::VectorXd& x) {
  const StateLayout& L = model.layout();
  s->hubState = L.unpackHub(x);
  s->forEachList([&](auto& list) {
    using E = std::decay_t<decltype(list[0])>;
    constexpr int n = E::Type::kNumCoords;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Eigen::Index offset = L.coordinates(typename E::Tag{}, i);
      list[i].q = x.segment<n>(offset);
      list[i].qDot = x.segment<n>(offset + n);
    }
  });
}

}  // namespace backsub

// Scenario <-> Spacecraft and its state vector. Kept apart from parsing so that tools which only
// read and write scenario files do not pull in the dynamics.

#include <algorithm>

#include <backsub/scenario.h>

namespace backsub {
namespace {

template <template <typename> class T>
void addAll(const std::vector<EffectorState<T>>& list, Spacecraft* sc) {
  for (const EffectorState<T>& e : list) sc->add<T>(e.params);
}

template <template <typename> class T>
void pack(const std::vector<EffectorState<T>>& list, const Spacecraft& sc, Eigen::VectorXd* x) {
  constexpr int n = T<double>::kNumCoords;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto offset = static_cast<Eigen::Index>(sc.stateOffset<T>(i));
    x->segment<n>(offset) = list[i].q;
    x->segment<n>(offset + n) = list[i].qDot;
  }
}

template <template <typename> class T>
void unpack(std::vector<EffectorState<T>>* list, const Spacecraft& sc, const Eigen::VectorXd& x) {
  constexpr int n = T<double>::kNumCoords;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const auto offset = static_cast<Eigen::Index>(sc.stateOffset<T>(i));
    (*list)[i].q = x.segment<n>(offset);
    (*list)[i].qDot = x.segment<n>(offset + n);
  }
}

template <template <typename> class T>
void slots(const std::vector<EffectorState<T>>& list, const Spacecraft& sc,
           std::vector<CoordinateSlot>* out) {
  using Type = T<double>;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::size_t offset = sc.stateOffset<T>(i);
    for (std::size_t c = 0; c < static_cast<std::size_t>(Type::kNumCoords); ++c) {
      out->push_back(CoordinateSlot{Type::kListName, i, Type::kCoordNames[c], offset + c,
                                    offset + Type::kNumCoords + c});
    }
  }
}

}  // namespace

std::unique_ptr<Spacecraft> buildSpacecraft(const Scenario& s) {
  auto sc = std::make_unique<Spacecraft>(s.hub);
  s.forEachList([&](const auto& list) { addAll(list, sc.get()); });
  sc->setExternalLoads(s.force_B, s.torque_B);
  sc->setGravity(s.mu);
  return sc;
}

Eigen::VectorXd initialState(const Scenario& s, const Spacecraft& sc) {
  Eigen::VectorXd x = sc.packHubState(s.hubState);
  s.forEachList([&](const auto& list) { pack(list, sc, &x); });
  return x;
}

void setInitialState(Scenario* s, const Spacecraft& sc, const Eigen::VectorXd& x) {
  s->hubState = sc.unpackHubState(x);
  s->forEachList([&](auto& list) { unpack(&list, sc, x); });
}

std::vector<CoordinateSlot> coordinateSlots(const Scenario& s, const Spacecraft& sc) {
  std::vector<CoordinateSlot> out;
  s.forEachList([&](const auto& list) { slots(list, sc, &out); });
  std::sort(out.begin(), out.end(), [](const CoordinateSlot& a, const CoordinateSlot& b) {
    return a.offset < b.offset;
  });
  return out;
}

}  // namespace backsub

#include "measure/impact_classes.hpp"

#include <algorithm>
#include <numeric>

namespace millfire {

const char* impact_class_name(ImpactClass c) {
  static constexpr const char* names[impact_class_count] = {"crossing", "repeat", "side", "cushioned", "between_balls"};
  return names[static_cast<int>(c)];
}

ImpactClass ImpactClassifier::next(const ImpactEvent& e) {
  if (e.between_balls()) return ImpactClass::between_balls;
  if (static_cast<int>(last_base_.size()) <= e.ball) last_base_.resize(e.ball + 1, -1);
  int& last_base = last_base_[e.ball];
  const bool on_base = e.wall != static_cast<int>(Wall::side);
  const ImpactClass c = e.powder_dissipated >= cushion_fraction * e.dissipated  // false where not accounted (NaN)
                            ? ImpactClass::cushioned
                            : !on_base              ? ImpactClass::side
                              : last_base == e.wall ? ImpactClass::repeat
                                                    : ImpactClass::crossing;
  if (on_base) last_base = e.wall;
  return c;
}

std::vector<ImpactClass> impact_classes(const std::vector<ImpactEvent>& events) {
  // In the order the impacts opened (ties in the events' order): the same as their closing
  // order for a ball's base impacts, whatever order the list has.
  std::vector<size_t> order(events.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return events[a].time_in < events[b].time_in; });
  std::vector<ImpactClass> classes(events.size());
  ImpactClassifier classifier;
  for (size_t i : order) classes[i] = classifier.next(events[i]);
  return classes;
}

ImpactClassFigures impact_figures(const std::vector<const ImpactEvent*>& impacts) {
  ImpactClassFigures f;
  f.impacts = static_cast<long>(impacts.size());
  if (impacts.empty()) return f;
  auto restitution = [](const ImpactEvent& e) { return e.normal_speed_out / e.normal_speed_in; };
  double speed = 0, restitutions = 0, dissipated = 0, tangential = 0, powder = 0, trapped = 0;
  for (const ImpactEvent* e : impacts) {
    speed += e->normal_speed_in;
    restitutions += restitution(*e);
    dissipated += e->dissipated;
    tangential += e->tangential_dissipated;
    powder += e->powder_dissipated;
    trapped += e->trapped_grains >= 0 ? e->trapped_grains : NAN;
  }
  const double n = static_cast<double>(impacts.size());
  f.mean_speed = speed / n, f.mean_restitution = restitutions / n;
  f.mean_dissipated = dissipated / n, f.mean_tangential_dissipated = tangential / n;
  f.mean_powder_dissipated = powder / n, f.mean_trapped_grains = trapped / n;
  double squares_v = 0, squares_e = 0;
  for (const ImpactEvent* e : impacts) {
    squares_v += (e->normal_speed_in - f.mean_speed) * (e->normal_speed_in - f.mean_speed);
    squares_e += (restitution(*e) - f.mean_restitution) * (restitution(*e) - f.mean_restitution);
  }
  f.speed_spread = std::sqrt(squares_v / n);
  f.restitution_spread = std::sqrt(squares_e / n);
  return f;
}

ImpactClassTable impact_class_figures(const std::vector<ImpactEvent>& events, double from_time,
                                      double speed_threshold) {
  const std::vector<ImpactClass> classes = impact_classes(events);
  std::array<std::vector<const ImpactEvent*>, impact_class_count> counted;
  for (size_t i = 0; i < events.size(); ++i)
    if (events[i].time_in >= from_time && events[i].normal_speed_in >= speed_threshold)
      counted[static_cast<int>(classes[i])].push_back(&events[i]);
  ImpactClassTable table;
  for (int c = 0; c < impact_class_count; ++c) table[c] = impact_figures(counted[c]);
  return table;
}

}  // namespace millfire

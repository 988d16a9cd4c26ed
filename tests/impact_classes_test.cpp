// The ball's impacts by class (core/measure/impact_classes.hpp): crossing and repeat base
// impacts by the ball's previous base impact, side contacts, cushioned impacts by the
// powder's share of the energy, impacts between balls; in any order of the list.
#include "measure/impact_classes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace millfire::test {
namespace {

ImpactEvent impact(int ball, double time_in, Wall wall, double speed, double energy = 0.04, double powder = 0) {
  ImpactEvent e;
  e.ball = ball;
  e.time_in = time_in, e.time_out = time_in + 1e-4;
  e.wall = static_cast<int>(wall);
  e.normal_speed_in = speed, e.normal_speed_out = 0.5 * speed;
  e.dissipated = energy, e.powder_dissipated = powder;
  return e;
}

using C = ImpactClass;

TEST(ImpactClasses, TellCrossingFromRepeatBaseImpactsByTheBallsLastBase) {
  const std::vector<ImpactEvent> events = {
      impact(0, 0.10, Wall::base_plus_x, 3.8),               // the first: crossing
      impact(0, 0.12, Wall::base_plus_x, 1.2),               // the same base again: repeat
      impact(0, 0.13, Wall::side, 0.9),                      // a side contact between does not count as a base
      impact(0, 0.15, Wall::base_minus_x, 4.0),              // the other base: crossing
      impact(0, 0.16, Wall::base_minus_x, 0.3),              // repeat (too slow to be counted)
      impact(0, 0.18, Wall::base_minus_x, 0.8),              // repeat: after the uncounted one too
      impact(0, 0.20, Wall::base_plus_x, 3.0, 0.04, 0.004),  // the powder took 10 %: cushioned
      impact(0, 0.22, Wall::base_plus_x, 2.0),               // a repeat of the cushioned one's base
  };
  const std::vector<C> expected = {C::crossing, C::repeat, C::side,      C::crossing,
                                   C::repeat,   C::repeat, C::cushioned, C::repeat};
  EXPECT_EQ(impact_classes(events), expected);

  // The same impacts in another order (as a drain may give them, several balls mixed) get
  // the same classes; a second ball's bases are its own.
  std::vector<ImpactEvent> mixed = events;
  mixed.push_back(impact(1, 0.11, Wall::base_plus_x, 2.5));
  mixed.push_back(impact(1, 0.19, Wall::base_plus_x, 2.5));
  std::vector<size_t> order(mixed.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = order.size() - 1 - i;
  std::vector<ImpactEvent> reversed;
  for (size_t i : order) reversed.push_back(mixed[i]);
  const std::vector<C> classes = impact_classes(reversed);
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t i = order[k];
    const C want = i < expected.size() ? expected[i] : (i == expected.size() ? C::crossing : C::repeat);
    EXPECT_EQ(classes[k], want) << "impact " << i;
  }
}

TEST(ImpactClasses, NeedTheAccountingToCallAnImpactCushioned) {
  ImpactEvent e = impact(0, 0.1, Wall::base_minus_x, 3.0, std::nan(""), std::nan(""));
  EXPECT_EQ(impact_classes({e}), std::vector<C>{C::crossing});
  e.dissipated = 0.04, e.powder_dissipated = 0.0039;  // just under a tenth
  EXPECT_EQ(impact_classes({e}), std::vector<C>{C::crossing});
  e.powder_dissipated = 0.5;  // the powder took more than the wall contact
  EXPECT_EQ(impact_classes({e}), std::vector<C>{C::cushioned});
  ImpactEvent between = e;
  between.other_ball = 1;
  EXPECT_EQ(impact_classes({between}), std::vector<C>{C::between_balls});
}

TEST(ImpactClasses, FiguresCountEachClassesImpactsFromTheStartAtTheThresholdSpeed) {
  const std::vector<ImpactEvent> events = {
      impact(0, 0.05, Wall::base_plus_x, 4.0),         // before the start: classed, not counted
      impact(0, 0.10, Wall::base_minus_x, 3.0, 0.03),  // crossing
      impact(0, 0.12, Wall::base_minus_x, 1.0, 0.01),  // repeat
      impact(0, 0.14, Wall::base_plus_x, 5.0, 0.05),   // crossing
      impact(0, 0.15, Wall::side, 0.4),                // too slow
  };
  const ImpactClassTable t = impact_class_figures(events, 0.1, 0.5);
  const ImpactClassFigures& crossing = t[static_cast<int>(C::crossing)];
  EXPECT_EQ(crossing.impacts, 2);
  EXPECT_DOUBLE_EQ(crossing.mean_speed, 4.0);
  EXPECT_DOUBLE_EQ(crossing.speed_spread, 1.0);
  EXPECT_DOUBLE_EQ(crossing.mean_restitution, 0.5);
  EXPECT_DOUBLE_EQ(crossing.mean_dissipated, 0.04);
  EXPECT_EQ(t[static_cast<int>(C::repeat)].impacts, 1);
  EXPECT_DOUBLE_EQ(t[static_cast<int>(C::repeat)].mean_speed, 1.0);
  EXPECT_EQ(t[static_cast<int>(C::side)].impacts, 0);
  EXPECT_TRUE(std::isnan(t[static_cast<int>(C::side)].mean_speed));
}

}  // namespace
}  // namespace millfire::test

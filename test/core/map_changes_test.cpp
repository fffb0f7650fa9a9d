// Map changes (thesis 5.3): persistent unexplained edges become candidates, promoted after
// enough cycles; withChanges() adds them to a copy of the map.
#include <gtest/gtest.h>

#include "edgeloc/core/map_changes.h"

using namespace edgeloc;

TEST(MapChanges, PromotedAfterSeveralCycles) {
  GlobalMap g;
  MapEdge e;
  e.p = {2.0, 0.0};
  g.edges.push_back(e);
  MapChangeOptions o;  // promote after 3
  MapChangeDetector d(g, o);
  const Pose2 pose(1.0, 0.0, kPi / 2);  // base x = map y
  FloorPoint known, fresh, once;
  known.p = pose.inverse() * Eigen::Vector2d(2.05, 0.0);  // explained (5 cm from an edge)
  fresh.p = pose.inverse() * Eigen::Vector2d(1.0, 2.0);   // a new cabinet corner
  once.p = pose.inverse() * Eigen::Vector2d(0.0, 3.0);
  known.observations = fresh.observations = once.observations = 3;
  d.update({known, fresh, once}, pose);
  EXPECT_EQ(d.candidates().size(), 2u);
  EXPECT_TRUE(d.promoted().empty());
  d.update({known, fresh}, pose);
  EXPECT_TRUE(d.promoted().empty());
  FloorPoint fresh2 = fresh;
  fresh2.p += Eigen::Vector2d(0.02, 0.0);
  d.update({known, fresh2}, pose);
  ASSERT_EQ(d.promoted().size(), 1u);
  EXPECT_NEAR(d.promoted()[0].p.x(), 1.0, 0.02);
  EXPECT_NEAR(d.promoted()[0].p.y(), 2.0, 0.02);
  const GlobalMap changed = d.withChanges();
  EXPECT_EQ(changed.edges.size(), 2u);
  EXPECT_EQ(changed.edges.back().source, "detected_change");
  EXPECT_EQ(g.edges.size(), 1u);
  // The sighting seen once is forgotten after forget_after cycles.
  for (unsigned i = 0; i < o.forget_after; ++i) d.update({}, pose);
  EXPECT_EQ(d.candidates().size(), 1u);
  // Points fused from a single local map are not trusted.
  MapChangeDetector d2(g, o);
  FloorPoint single = fresh;
  single.observations = 1;
  for (int i = 0; i < 5; ++i) d2.update({single}, pose);
  EXPECT_TRUE(d2.candidates().empty());
}

TEST(MapChanges, ValidateNamesField) {
  MapChangeOptions o;
  o.promote_after = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("promote_after"), std::string::npos);
  }
}

// Float score grid -> OccupancyGrid keeps geometry and scales values.
#include <gtest/gtest.h>

#include "edgeloc/ros/float_grid_msgs.h"

using namespace edgeloc;

TEST(FloatGridMsgs, GeometryAndValues) {
  FloatGrid g(-1.0, 2.0, 0.5, 1.5, 0.1);
  g.fill(0.0f);
  *g.cellByPos(0.25, 0.75) = 10.0f;
  *g.cellByPos(-0.95, 0.55) = 5.0f;
  const auto m = ros_conv::toOccupancyGrid(g, 10.0, "base_link", ros::Time(5.0));
  EXPECT_EQ(m.header.frame_id, "base_link");
  EXPECT_EQ(m.info.width, g.getSizeX());
  EXPECT_EQ(m.info.height, g.getSizeY());
  EXPECT_NEAR(m.info.resolution, 0.1, 1e-6);
  EXPECT_DOUBLE_EQ(m.info.origin.position.x, g.getXMin());
  EXPECT_DOUBLE_EQ(m.info.origin.position.y, g.getYMin());
  const int cx = g.x2idx(0.25), cy = g.y2idx(0.75);
  EXPECT_EQ(m.data[cy * m.info.width + cx], 100);
  EXPECT_EQ(m.data[g.y2idx(0.55) * m.info.width + g.x2idx(-0.95)], 50);
  int nonzero = 0;
  for (auto v : m.data) nonzero += v != 0;
  EXPECT_EQ(nonzero, 2);
}

// Round trip MRPT occupancy grid <-> nav_msgs/OccupancyGrid for the wall grid of a global map.
#include <gtest/gtest.h>

#include "edgeloc/core/wall_grid.h"
#include "edgeloc/ros/grid_conversions.h"

using namespace edgeloc;

namespace {
GlobalMap square() {
  GlobalMap m;
  m.name = "square";
  const std::vector<Eigen::Vector2d> c = {{0, 0}, {3, 0}, {3, 2}, {0, 2}};
  for (int i = 0; i < 4; ++i) m.walls.push_back({c[i], c[(i + 1) % 4]});
  m.walls.push_back({{1.0, 0.5}, {2.2, 1.7}});  // a diagonal one
  return m;
}
}  // namespace

TEST(GridConversions, WallGridRoundTrip) {
  WallGridOptions opt;
  opt.resolution = 0.05;
  opt.margin = 0.25;
  const auto grid = makeWallGrid(square(), opt);
  const nav_msgs::OccupancyGrid msg = ros_conv::toOccupancyGrid(grid, "map", ros::Time(12.5));
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(msg.header.stamp.toSec(), 12.5);
  EXPECT_EQ(msg.info.width, grid.getSizeX());
  EXPECT_EQ(msg.info.height, grid.getSizeY());
  EXPECT_NEAR(msg.info.resolution, 0.05, 1e-6);
  EXPECT_NEAR(msg.info.origin.position.x, grid.getXMin(), 1e-6);
  EXPECT_NEAR(msg.info.origin.position.y, grid.getYMin(), 1e-6);
  ASSERT_EQ(msg.data.size(), static_cast<std::size_t>(msg.info.width) * msg.info.height);

  // Occupied cells on the walls are 100, free ones 0, in row-major order from the origin.
  std::size_t occupied = 0;
  for (unsigned y = 0; y < grid.getSizeY(); ++y)
    for (unsigned x = 0; x < grid.getSizeX(); ++x) {
      const int8_t v = msg.data[y * msg.info.width + x];
      const bool occ = grid.getCell(static_cast<int>(x), static_cast<int>(y)) < 0.5f;
      EXPECT_EQ(v, occ ? 100 : 0) << "cell " << x << ", " << y;
      occupied += occ;
    }
  EXPECT_EQ(occupied, countOccupiedCells(grid));
  EXPECT_GT(occupied, 150u);
  // The south wall y = 0 lies on a cell boundary: one of the cells either side is occupied; a
  // point on the diagonal wall is occupied; (1.51, 0.41) is free.
  const auto cell = [&](double px, double py) {
    const int cx = static_cast<int>((px - msg.info.origin.position.x) / msg.info.resolution);
    const int cy = static_cast<int>((py - msg.info.origin.position.y) / msg.info.resolution);
    return msg.data[cy * msg.info.width + cx];
  };
  EXPECT_TRUE(cell(1.51, 0.01) == 100 || cell(1.51, -0.01) == 100);
  EXPECT_EQ(cell(1.62, 1.12), 100);
  EXPECT_EQ(cell(1.51, 0.41), 0);

  const auto back = ros_conv::fromOccupancyGrid(msg);
  ASSERT_EQ(back.getSizeX(), grid.getSizeX());
  ASSERT_EQ(back.getSizeY(), grid.getSizeY());
  EXPECT_NEAR(back.getXMin(), grid.getXMin(), 1e-4);
  EXPECT_NEAR(back.getYMin(), grid.getYMin(), 1e-4);
  EXPECT_NEAR(back.getResolution(), grid.getResolution(), 1e-6);
  EXPECT_EQ(countOccupiedCells(back), occupied);
  for (unsigned y = 0; y < grid.getSizeY(); ++y)
    for (unsigned x = 0; x < grid.getSizeX(); ++x)
      EXPECT_EQ(back.getCell(x, y) < 0.5f, grid.getCell(x, y) < 0.5f);
}

TEST(GridConversions, RejectsInconsistentMessages) {
  nav_msgs::OccupancyGrid msg;
  EXPECT_THROW(ros_conv::fromOccupancyGrid(msg), std::runtime_error);  // empty
  msg.info.width = 4;
  msg.info.height = 3;
  msg.info.resolution = 0.1f;
  msg.info.origin.orientation.w = 1.0;
  msg.data.assign(11, 0);
  EXPECT_THROW(ros_conv::fromOccupancyGrid(msg), std::runtime_error);  // size mismatch
  msg.data.assign(12, 0);
  EXPECT_NO_THROW(ros_conv::fromOccupancyGrid(msg));
  msg.info.resolution = 0.0f;
  EXPECT_THROW(ros_conv::fromOccupancyGrid(msg), std::runtime_error);
}

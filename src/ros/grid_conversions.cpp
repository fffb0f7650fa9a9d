// MRPT occupancy grid <-> nav_msgs/OccupancyGrid, through mrpt::ros1bridge.
#include "edgeloc/ros/grid_conversions.h"

#include <mrpt/ros1bridge/map.h>

#include <cmath>
#include <stdexcept>

namespace edgeloc {
namespace ros_conv {

nav_msgs::OccupancyGrid toOccupancyGrid(const mrpt::maps::COccupancyGridMap2D& grid,
                                        const std::string& frame_id, const ros::Time& stamp) {
  nav_msgs::OccupancyGrid msg;
  std_msgs::Header header;
  header.frame_id = frame_id;
  header.stamp = stamp;
  if (!mrpt::ros1bridge::toROS(grid, msg, header))
    throw std::runtime_error("toOccupancyGrid: mrpt::ros1bridge::toROS failed");
  msg.info.map_load_time = stamp;
  return msg;
}

mrpt::maps::COccupancyGridMap2D fromOccupancyGrid(const nav_msgs::OccupancyGrid& msg) {
  const auto& info = msg.info;
  if (info.width == 0 || info.height == 0)
    throw std::runtime_error("fromOccupancyGrid: empty grid (width or height is 0)");
  if (msg.data.size() != static_cast<std::size_t>(info.width) * info.height)
    throw std::runtime_error("fromOccupancyGrid: data has " + std::to_string(msg.data.size()) +
                             " cells, expected width x height = " +
                             std::to_string(static_cast<std::size_t>(info.width) * info.height));
  if (!(info.resolution > 0.0f))
    throw std::runtime_error("fromOccupancyGrid: resolution must be > 0");
  const auto& q = info.origin.orientation;
  if (std::abs(q.x) > 1e-6 || std::abs(q.y) > 1e-6 || std::abs(q.z) > 1e-6)
    throw std::runtime_error("fromOccupancyGrid: rotated grid origins are not supported");
  mrpt::maps::COccupancyGridMap2D grid;
  if (!mrpt::ros1bridge::fromROS(msg, grid))
    throw std::runtime_error("fromOccupancyGrid: mrpt::ros1bridge::fromROS failed");
  return grid;
}

}  // namespace ros_conv
}  // namespace edgeloc

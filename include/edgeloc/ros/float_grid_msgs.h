// Float score grids (MRPT CDynamicGrid<float>, edgeloc/core/score_grid.h) to nav_msgs/OccupancyGrid
// for rviz: a value v in [0, max_value] becomes round(100 v / max_value); the grid's origin and
// resolution carry over. Tested in test/ros/float_grid_msgs_test.cpp.
#pragma once

#include <nav_msgs/OccupancyGrid.h>

#include "edgeloc/core/score_grid.h"

namespace edgeloc {
namespace ros_conv {

nav_msgs::OccupancyGrid toOccupancyGrid(const FloatGrid& grid, double max_value,
                                        const std::string& frame_id, const ros::Time& stamp);

}  // namespace ros_conv
}  // namespace edgeloc

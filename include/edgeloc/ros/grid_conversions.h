// The one seam between the core's MRPT occupancy grids (wall_grid.h) and nav_msgs/OccupancyGrid
// (published latched as the global map, as map_server does). Round-trip tested in
// test/ros/grid_conversions_test.cpp.
#pragma once

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>

#include <string>

namespace edgeloc {
namespace ros_conv {

/// MRPT grid -> nav_msgs/OccupancyGrid (occupied 100, free 0, unknown -1), origin at the grid's
/// (x_min, y_min) with identity orientation, header frame_id and stamp as given.
/// Throws std::runtime_error if the conversion fails.
nav_msgs::OccupancyGrid toOccupancyGrid(const mrpt::maps::COccupancyGridMap2D& grid,
                                        const std::string& frame_id, const ros::Time& stamp);

/// nav_msgs/OccupancyGrid -> MRPT grid. Throws std::runtime_error naming what is wrong (empty,
/// data size not width x height, non-positive resolution, rotated origin).
mrpt::maps::COccupancyGridMap2D fromOccupancyGrid(const nav_msgs::OccupancyGrid& msg);

}  // namespace ros_conv
}  // namespace edgeloc

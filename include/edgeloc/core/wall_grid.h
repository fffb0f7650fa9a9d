// The walls of a global map as an MRPT occupancy grid: occupied cells on the wall segments, free
// elsewhere inside the bounds (plus a margin). Converted to nav_msgs/OccupancyGrid at one seam in
// edgeloc_ros (grid_conversions.h). ROS-free.
#pragma once

#include <mrpt/maps/COccupancyGridMap2D.h>

#include "edgeloc/core/global_map.h"

namespace edgeloc {

struct WallGridOptions {
  double resolution = 0.05;  ///< cell size [m]
  double margin = 0.5;       ///< free border added around the map's bounds [m]
  void validate() const;     ///< throws std::invalid_argument naming the bad field
};

/// Rasterises the walls of `map` (every cell a wall segment passes through is occupied, value 0;
/// all other cells free, value 1). The grid covers map.bounds() grown by options.margin.
mrpt::maps::COccupancyGridMap2D makeWallGrid(const GlobalMap& map,
                                             const WallGridOptions& options = {});

/// Number of occupied cells (value < 0.5) of a grid.
std::size_t countOccupiedCells(const mrpt::maps::COccupancyGridMap2D& grid);

}  // namespace edgeloc

// Walls rasterised into an MRPT occupancy grid.
#include "edgeloc/core/wall_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace edgeloc {

void WallGridOptions::validate() const {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument("WallGridOptions.resolution must be > 0 [m]");
  if (!(margin >= 0.0) || !std::isfinite(margin))
    throw std::invalid_argument("WallGridOptions.margin must be >= 0 [m]");
}

mrpt::maps::COccupancyGridMap2D makeWallGrid(const GlobalMap& map, const WallGridOptions& options) {
  options.validate();
  if (map.walls.empty() && map.edges.empty())
    throw std::invalid_argument("makeWallGrid: the global map '" + map.name + "' is empty");
  const Eigen::Vector4d b = map.bounds();
  const double r = options.resolution;
  // Align the grid origin to a multiple of the resolution so cells do not depend on the margin.
  const double x0 = std::floor((b[0] - options.margin) / r) * r;
  const double y0 = std::floor((b[1] - options.margin) / r) * r;
  const double x1 = std::ceil((b[2] + options.margin) / r) * r;
  const double y1 = std::ceil((b[3] + options.margin) / r) * r;
  mrpt::maps::COccupancyGridMap2D grid(static_cast<float>(x0), static_cast<float>(x1),
                                       static_cast<float>(y0), static_cast<float>(y1),
                                       static_cast<float>(r));
  grid.fill(1.0f);  // free
  const int sx = static_cast<int>(grid.getSizeX()), sy = static_cast<int>(grid.getSizeY());
  for (const MapWall& w : map.walls) {
    // Walk the segment in steps of a quarter cell: every cell it passes through is marked.
    const double L = (w.b - w.a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(L / (0.25 * r))));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = w.a + (w.b - w.a) * (static_cast<double>(k) / n);
      const int cx = grid.x2idx(p.x()), cy = grid.y2idx(p.y());
      if (cx >= 0 && cy >= 0 && cx < sx && cy < sy) grid.setCell(cx, cy, 0.0f);
    }
  }
  return grid;
}

std::size_t countOccupiedCells(const mrpt::maps::COccupancyGridMap2D& grid) {
  std::size_t n = 0;
  for (unsigned y = 0; y < grid.getSizeY(); ++y)
    for (unsigned x = 0; x < grid.getSizeX(); ++x)
      if (grid.getCell(static_cast<int>(x), static_cast<int>(y)) < 0.5f) ++n;
  return n;
}

}  // namespace edgeloc

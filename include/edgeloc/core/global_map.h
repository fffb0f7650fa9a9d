// The thesis' 2D global map: vertical edges as floor points and walls as segments, in the map
// frame [m]. Derived from a world description (world.h) or written by hand as maps/<site>/map.yaml.
// ROS-free.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace edgeloc {

/// A vertical edge of the building (wall corner, door frame edge, pillar or furniture corner),
/// as the point where it meets the floor [m, map frame].
struct MapEdge {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  std::string source;  ///< what produced it (e.g. "door_frame", "pillar", "wall_end"), for display
};

/// A wall face as a segment on the floor [m, map frame]; the robot cannot cross it.
struct MapWall {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
};

struct GlobalMap {
  std::string name;
  std::vector<MapEdge> edges;
  std::vector<MapWall> walls;

  /// Axis-aligned bounds of edges and walls [m]: (min x, min y, max x, max y).
  Eigen::Vector4d bounds() const;
  /// True when the segment a-b crosses a wall.
  bool crossesWall(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
};

/// Loads maps/<site>/map.yaml. Throws std::runtime_error naming the file, the key and what is
/// wrong; nothing is half-loaded.
GlobalMap loadGlobalMapYaml(const std::string& path);
void saveGlobalMapYaml(const std::string& path, const GlobalMap& map);

}  // namespace edgeloc

// The thesis' 2D global map: vertical edges as floor points and walls as segments, in the map
// frame [m]. Derived from a world description (world.h) or written by hand as maps/<site>/map.yaml.
// ROS-free.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace edgeloc {

/// Default bound on a building's size [m]: the longer side of its bounding box (maps, worlds,
/// the localizer's score grids). Beyond it a file is refused naming the stray coordinate: one
/// wrong coordinate (a unit error, a typo) would otherwise make every grid span it.
constexpr double kDefaultMaxBuildingSize = 500.0;

/// A coordinate of a loaded building, named by its key in the file (for messages).
struct NamedPoint {
  std::string key;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
};

/// Throws std::runtime_error when the points span more than max_size [m] in x or y, naming
/// `where` (the file), the point farthest from the median of all points (the stray one), its key
/// and coordinate, the size and the limit, and `how_to_raise` (the option that sets the limit).
void checkBuildingSize(const std::vector<NamedPoint>& points, double max_size,
                       const std::string& where, const std::string& how_to_raise);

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
  std::string source_path;  ///< the file it was loaded from, "" if built in code
  std::vector<MapEdge> edges;
  std::vector<MapWall> walls;

  /// Axis-aligned bounds of edges and walls [m]: (min x, min y, max x, max y).
  Eigen::Vector4d bounds() const;
  /// True when the segment a-b crosses a wall.
  bool crossesWall(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
};

/// checkBuildingSize() over the map's edges and wall ends, named as in map.yaml (edges[i].p,
/// walls[i].a, walls[i].b); `where` is the map's source_path or its name.
void checkBuildingSize(const GlobalMap& map, double max_size, const std::string& how_to_raise);

/// Loads maps/<site>/map.yaml. Throws std::runtime_error naming the file, the key and what is
/// wrong (a duplicate key, a building larger than max_building_size [m]); nothing is
/// half-loaded.
GlobalMap loadGlobalMapYaml(const std::string& path,
                            double max_building_size = kDefaultMaxBuildingSize);
/// The same from YAML text; `source_name` is used in messages and as source_path.
GlobalMap parseGlobalMapYaml(const std::string& text, const std::string& source_name,
                             double max_building_size = kDefaultMaxBuildingSize);
void saveGlobalMapYaml(const std::string& path, const GlobalMap& map);

}  // namespace edgeloc

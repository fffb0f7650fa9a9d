// Map changes (thesis 5.3): after each registration, the persistent vertical edges of the
// mature local map that the global map does not explain (farther than a gate from every map
// edge) are candidates for new objects; a candidate seen on enough cycles is promoted. The list
// is retrievable, and withChanges() gives the global map with the promoted edges added (the
// nodelet saves it next to the original map, never over it). ROS-free.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/local_map.h"

namespace edgeloc {

struct MapChangeOptions {
  double unexplained_gate = 0.3;  ///< farther than this from every map edge: unexplained [m]
  double association_gate = 0.2;  ///< a new sighting joins a candidate within this [m]
  unsigned min_observations = 2;  ///< only points fused from this many local maps count
  unsigned promote_after = 3;     ///< cycles a candidate must be seen on to be promoted
  unsigned forget_after = 10;     ///< cycles without a sighting before an unpromoted one goes
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

struct MapChange {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  ///< running mean position [m, map]
  unsigned sightings = 0;                       ///< cycles it was seen on
  unsigned last_cycle = 0;
  bool promoted = false;
};

class MapChangeDetector {
 public:
  explicit MapChangeDetector(const GlobalMap& map,
                             const MapChangeOptions& opt = MapChangeOptions());
  /// One registration: the mature map's points and the pose found for its stamp.
  void update(const std::vector<FloorPoint>& points, const Pose2& map_T_base);
  const std::vector<MapChange>& candidates() const { return changes_; }
  std::vector<MapChange> promoted() const;
  /// The global map with the promoted edges added (source "detected_change").
  GlobalMap withChanges() const;
  void reset();

 private:
  double distanceToMap(const Eigen::Vector2d& p) const;
  GlobalMap map_;
  MapChangeOptions opt_;
  std::vector<MapChange> changes_;
  unsigned cycle_ = 0;
};

}  // namespace edgeloc

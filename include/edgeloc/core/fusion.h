// Mature local map (thesis step 5): the last few local maps fused with odometry. Older points
// are moved into the newest base_link frame with the odom -> base_link poses the caller gives at
// each local map's stamp; points inside each other's uncertainty region (Mahalanobis gate on the
// summed covariances) are paired and averaged (covariance-weighted); unpaired points are added;
// points seen in fewer than min_observations local maps are dropped before publishing. ROS-free:
// the MapFusion nodelet owns one MapFuser and converts messages and tf at its edge.
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/local_map.h"
#include "edgeloc/core/score_grid.h"

namespace edgeloc {

struct MapFuserOptions {
  std::size_t max_maps = 3;         ///< local maps kept (thesis: 3)
  double max_travel = 0.5;          ///< path length [m] the kept maps may span (thesis: 0.5)
  double gate_mahalanobis = 3.0;    ///< pairing gate on the Mahalanobis distance [-]
  double gate_euclidean_max = 0.3;  ///< hard limit on a pairing distance [m]
  unsigned min_observations = 2;    ///< drop points seen in fewer maps (capped at maps held)
  double odom_noise_per_m = 0.02;   ///< std [m] added per metre travelled to moved points
  double heading_max_age = 1.0;     ///< a heading farther than this from the stamp is unused [s]
  /// Wall segments (issue 17): a segment is kept when segments of at least this many of the
  /// fused maps (its own included, capped at maps held) agree with it: the same group, within
  /// wall_gate_angle of its direction, their middles within wall_gate_sigma combined stds of each
  /// other's line along the normal, overlapping along it. A line seen once (a shadow, a person's
  /// foot, a detector's mistake) stays out; WallSegment::observations counts the maps.
  unsigned wall_min_observations = 2;
  double wall_gate_angle = 0.05;  ///< [rad], in (0, pi/4)
  double wall_gate_sigma = 3.0;   ///< [-], > 0
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

class MapFuser {
 public:
  explicit MapFuser(const MapFuserOptions& opt = MapFuserOptions());

  /// Adds a local map with the odom -> base_link pose at its stamp. Maps older than the newest
  /// are rejected (std::invalid_argument); older kept maps beyond max_maps / max_travel are
  /// forgotten.
  void addLocalMap(const LocalMap& map, const Pose2& odom_T_base);
  /// Stores a heading observation; the mature map carries the valid one closest to its stamp.
  void addHeading(const HeadingObs& h);
  /// The fused map in base_link at the newest stamp (empty with maps_merged = 0 before the first).
  MatureMap mature() const;
  /// The mature map's score grid in base_link (display).
  FloatGrid scoreGrid(const ScoreGridOptions& opt = ScoreGridOptions()) const;

  std::size_t mapsHeld() const { return maps_.size(); }
  void reset();
  const MapFuserOptions& options() const { return opt_; }
  /// New options for the next addLocalMap (live tuning); the maps held are kept. Throws
  /// std::invalid_argument (validate()) and keeps the old options.
  void setOptions(const MapFuserOptions& opt);

 private:
  struct Entry {
    LocalMap map;
    Pose2 odom_T_base;
    double travel_from_prev = 0.0;
  };
  MapFuserOptions opt_;
  std::deque<Entry> maps_;
  std::deque<HeadingObs> headings_;
};

/// Fuses point sets given in one frame (oldest first), exposed for tests and tools: each set is
/// paired one-to-one with the running fused set (nearest within the gates) and averaged.
std::vector<FloorPoint> fusePointSets(const std::vector<std::vector<FloorPoint>>& sets,
                                      const MapFuserOptions& opt);

}  // namespace edgeloc

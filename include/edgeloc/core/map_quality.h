// Map quality (issue 16 item 3): a learned map's vertical edges (build_map, or any map.yaml)
// scored against the world's true edges. Learned and true edges are matched one to one, greedily
// by distance within a gate; precision is over all learned edges, recall over the true edges the
// robot could have seen: inside one of the views it had (map-frame view cones), within a range
// band of the camera, not hidden by a wall of the truth. Without views every true edge counts as
// seen. The tool is src/tools/map_quality.cpp; docs/mapping.md. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/local_map.h"

namespace edgeloc {

struct MapQualityOptions {
  double match_gate = 0.10;  ///< a learned and a true edge match within this distance [m]
  double min_range = 1.0;    ///< a true edge is seen from at least this far from the camera [m]
  double max_range = 4.0;    ///< ... and at most this far [m]
  /// The sight line camera -> true edge stops this much short of the edge before it is tested
  /// against the walls (an edge at a wall's end or on its face is not hidden by that wall) [m].
  double sight_margin = 0.03;
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// A learned edge matched to a true edge (a true positive).
struct MapQualityMatch {
  std::size_t learned = 0;  ///< index into the learned map's edges
  std::size_t truth = 0;    ///< index into the truth's edges
  double error = 0.0;       ///< |learned - true| [m]
  bool truth_seen = true;   ///< the true edge counts as seen (only seen ones enter the recall)
};

/// A learned edge without a match (a false positive).
struct MapQualityFalsePositive {
  std::size_t learned = 0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  ///< [m, map]
  /// The nearest true edge (matched or not) and its distance [m]; -1 and NaN without any.
  long nearest_truth = -1;
  double nearest_truth_distance = 0.0;
};

/// A seen true edge without a match (a miss).
struct MapQualityMiss {
  std::size_t truth = 0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  ///< [m, map]
  /// The nearest learned edge (matched or not) and its distance [m]; -1 and NaN without any.
  long nearest_learned = -1;
  double nearest_learned_distance = 0.0;
};

struct MapQualityReport {
  std::size_t learned_edges = 0;  ///< edges of the learned map
  std::size_t truth_edges = 0;    ///< edges of the truth
  bool views_given = false;       ///< false: every true edge counts as seen
  std::size_t views = 0;          ///< valid view cones used
  std::size_t seen_truth_edges = 0;
  std::size_t matched = 0;       ///< true positives (matches to seen and unseen true edges)
  std::size_t matched_seen = 0;  ///< matches whose true edge was seen (the recall's numerator)
  double precision = 0.0;        ///< matched / learned_edges; NaN without learned edges
  double recall = 0.0;           ///< matched_seen / seen_truth_edges; NaN when none was seen
  /// Position error of the matches [m]: median, mean, largest and 90th percentile (percentiles
  /// interpolate linearly between the sorted errors, as numpy's default); NaN without a match.
  double error_median = 0.0;
  double error_mean = 0.0;
  double error_max = 0.0;
  double error_p90 = 0.0;
  std::vector<char> truth_seen;                          ///< per true edge: counts as seen
  std::vector<MapQualityMatch> matches;                  ///< by increasing error
  std::vector<MapQualityFalsePositive> false_positives;  ///< by learned index
  std::vector<MapQualityMiss> missed;                    ///< by truth index
};

/// A view cone of base_link moved into the map frame with the pose map -> base_link.
ViewCone viewInMap(const ViewCone& base_view, const Pose2& map_T_base);

/// Per true edge of `truth`: whether some valid view of `views` (map frame) saw it under the
/// rule of MapQualityOptions (inside the cone, camera distance in [min_range, max_range], the
/// shortened sight line crosses none of truth's walls).
std::vector<char> seenTrueEdges(const GlobalMap& truth, const std::vector<ViewCone>& views,
                                const MapQualityOptions& options = {});

/// Scores `learned` against `truth` with every true edge counted as seen.
MapQualityReport evaluateMapQuality(const GlobalMap& learned, const GlobalMap& truth,
                                    const MapQualityOptions& options = {});
/// The same with the views the robot had (map frame; invalid cones are skipped). An empty list
/// means nothing was seen: the recall is NaN, the precision as usual.
MapQualityReport evaluateMapQuality(const GlobalMap& learned, const GlobalMap& truth,
                                    const std::vector<ViewCone>& views,
                                    const MapQualityOptions& options = {});

}  // namespace edgeloc

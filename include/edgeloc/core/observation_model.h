// The observation model of the Localizer: how likely a mature local map is at a pose of the
// global map, with the map's own errors. ROS-free.
//
// Each map edge that the stereo pair could see (inside a view cone, not hidden by a wall from
// the camera) is detected with probability p_d = detection_probability * (1 -
// spurious_probability); a detection lands on the floor with the point's stereo covariance plus
// position_sigma (survey error, range bias); everything else the stereo reports is clutter, a
// Poisson process of clutter_density per square metre. The log-likelihood ratio of a view
// against "everything is clutter" is then (the standard multi-target likelihood, one-to-one
// association, greedy on the term; S_j also carries the pose's own uncertainty):
//   sum over matched (point j, edge e):  min(log(p_d N(T q_j - e; S_j) / clutter_density),
//                                            log(1 / missing_probability))
//   sum over expected, unmatched edges:  log(1 - p_d)              (negative evidence)
//   per point behind a wall:             log(behind_wall_clutter_ratio)
//   the vanishing-point heading:         log((1 - e) N(nu; sigma) pi / 2 + e)
//   per map wall seen as floor-wall junctions (issue 17): min(log(wall_detection_probability
//                                        N(r; v) / wall_clutter_density), wall_max_gain)
//   per junction behind a wall from the camera: log(behind_wall_clutter_ratio)
// where r is the distance of the junctions from the wall's face along its normal (their
// sightings taken as one: one mature map sees a wall in up to three local maps with the same
// camera height and tilt error) and v its variance (the lines', the plan's wall_position_sigma,
// the pose's). A junction no wall face explains is clutter (floor tiles, furniture).
// An observed point that would lie behind a wall from the camera, and a map edge hidden by a
// wall, are never matched. A pose inside a wall slab (closer than robot_radius to a wall face)
// or outside the building (cells reached from the map's border without crossing a wall, door
// gaps closed) is impossible. The free-space grid is an MRPT occupancy grid.
#pragma once

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/local_map.h"

namespace edgeloc {

struct ObservationModelOptions {
  /// Probability that a visible map edge is in the mature map (the detector's recall of the
  /// edges in view; measured 55-72 % on the simulated runs, docs/benchmarks.md) (0, 1).
  double detection_probability = 0.5;
  /// Probability that a map edge does not exist in the building (a surveyed plan's spurious
  /// edges) [0, 1).
  double spurious_probability = 0.05;
  /// Probability that a real vertical edge of the building is missing from the plan [0, 1):
  /// a point that no map edge explains may be one, so a match can weigh at most
  /// log(1 / missing_probability) against that explanation (3 nats at 5 %). Twin places whose
  /// plans differ only by such omissions then stay alike. 0: no cap.
  double missing_probability = 0.05;
  /// Density of unexplained edges in the view (people, furniture, stereo mistakes, edges missing
  /// from the plan) [1/m^2], > 0. About two per view of 8 m^2 at 88-93 % precision.
  double clutter_density = 0.25;
  /// Std added to each point's covariance: survey error of the map and the stereo range bias
  /// the point covariance does not carry [m], > 0.
  double position_sigma = 0.03;
  double max_match_distance = 0.3;  ///< no match farther than this [m], > 0
  double view_margin_angle =
      deg2rad(2.0);                 ///< edges this close to the view border: not expected [rad]
  double view_margin_depth = 0.15;  ///< the same at the depth limits [m]
  /// A map edge is expected when it is inside this many of the views (capped at the number of
  /// views): a mature map keeps points seen in two local maps.
  unsigned min_views_expected = 2;
  /// Free space: a pose closer than this to a wall face is inside a wall slab [m], >= 0. Below
  /// the B21's 0.26 m radius so that an estimate a few cm off near a wall is not refused.
  double robot_radius = 0.2;
  /// Door gaps up to twice this wide are closed when the outside of the building is flooded
  /// from the map border [m], >= 0; 0 disables the outside test.
  double door_close_radius = 0.5;
  double free_space_resolution = 0.05;  ///< [m], > 0
  /// Clutter behind a wall (seen through it from the camera: a stereo mistake) is this much
  /// rarer than clutter in plain view [factor], (0, 1]: each such point costs log(this).
  double behind_wall_clutter_ratio = 0.1;
  /// The vanishing-point heading: Gaussian about the pose's heading (nearest Manhattan axis,
  /// std floored by min_heading_std), mixed with this probability of a wrong frame (clutter at
  /// another angle), uniform over the quarter turn [0, 1).
  double heading_outlier_probability = 0.05;
  double min_heading_std = deg2rad(0.5);  ///< [rad], > 0 (the Localizer sets its own)
  double map_axis_offset = 0.0;           ///< map Manhattan axes [rad] (the Localizer sets its own)
  /// Wall segments (floor-wall junctions, issue 17) in the likelihood and in the tracker's
  /// update (Localizer). false: they are ignored.
  bool use_walls = true;
  /// Probability that a wall face in view is seen as a junction line (0, 1].
  double wall_detection_probability = 0.5;
  /// Junction lines no wall explains (floor tiles, furniture, people's feet), per metre of
  /// offset along a wall's normal [1/m], > 0: about two such lines within the 4 m of the view.
  double wall_clutter_density = 0.5;
  /// Std of a wall face of the plan along its normal [m], > 0 (survey error; and the camera
  /// height's and tilt's bias, which every line of a view shares).
  double wall_position_sigma = 0.02;
  double wall_max_angle = 0.14;    ///< line vs wall direction at the pose, at most [rad] (8 deg)
  double wall_max_distance = 0.3;  ///< |offset from the face| at most [m], > 0
  /// The line must overlap the wall face along it by this much, or half its own length when
  /// shorter [m], >= 0.
  double wall_min_overlap = 0.2;
  /// Cap of one wall's term [nats], > 0: a wall the plan has but the building does not (a
  /// partition moved) costs at most this against the view that saw it elsewhere.
  double wall_max_gain = 3.0;
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// The sightings of one wall face of the map in a view (ObservationModel::matchWalls): a
/// scalar measurement of the pose along the face's normal.
struct WallMatch {
  int wall = -1;      ///< index into GlobalMap::walls
  int sightings = 0;  ///< wall segments of the view explained by it
  /// Signed distance of the sightings (their middle points, inverse-variance mean) from the
  /// face along its normal, positive behind the face as seen from the camera [m].
  double residual = 0.0;
  /// Variance of `residual` from the lines and the plan's wall_position_sigma, without the
  /// pose's [m^2].
  double variance = 0.0;
  /// d residual / d(x, y, theta) of the pose (map -> base_link).
  Eigen::RowVector3d jacobian = Eigen::RowVector3d::Zero();
  double gain = 0.0;  ///< its term of the log-likelihood [nats], > 0
};

struct ViewEvaluation {
  bool possible = true;  ///< false: the pose is inside a wall or outside the building
  /// Log-likelihood ratio against "all clutter" (untempered); -inf when impossible.
  double log_likelihood = 0.0;
  int points = 0;              ///< observed points
  int matched = 0;             ///< points explained by a map edge
  int expected = 0;            ///< map edges that should have been seen
  int missed = 0;              ///< expected map edges not matched
  int behind_wall = 0;         ///< observed points that would be behind a wall from the camera
  double heading_error = 0.0;  ///< vanishing-point heading minus the pose's (resolved) [rad]
  /// Per observed point: the index of the map edge it was matched to (-1: not explained) and
  /// the term it added to log_likelihood [nats] (a match's gain, log(behind_wall_clutter_ratio)
  /// behind a wall, 0 as clutter). The hypothesis layer keeps them per map edge: which single
  /// map error could explain a place's lead (HypothesisBank::robustPosterior).
  std::vector<int> point_edge;
  std::vector<double> point_gain;
  /// Per observed point: the variance of its own position per axis [m^2] (stereo, the pose's
  /// uncertainty), without the map's position_sigma; and that position_sigma^2 [m^2]. A map
  /// edge's survey error is one error however often the edge is seen: repeated sightings
  /// average the point's own noise against it, so the evidence of where an edge lies saturates
  /// at about 1 + point_var / position_var sightings (HypothesisBank::recordEvidence).
  std::vector<double> point_var;
  double position_var = 0.0;
  /// Indices of the expected map edges that were not matched. Every expected edge adds
  /// miss_term to log_likelihood and a match of one takes it back in its gain, so
  /// log_likelihood = sum(point_gain) + expected * miss_term (+ the heading term).
  std::vector<int> missed_edges;
  double miss_term = 0.0;  ///< that log(1 - p_d) [nats]
  /// Wall segments (issue 17): seen in the view, explained by a wall face, behind a wall from
  /// the camera; the faces that explain them (matchWalls); the walls' share of log_likelihood
  /// [nats].
  int wall_segments = 0;
  int walls_matched = 0;
  int walls_behind = 0;
  std::vector<WallMatch> wall_matches;
  double wall_log_likelihood = 0.0;
  /// matched / points (1 when there are no points).
  double explainedFraction() const { return points > 0 ? double(matched) / points : 1.0; }
};

class ObservationModel {
 public:
  ObservationModel(std::shared_ptr<const GlobalMap> map,
                   const ObservationModelOptions& opt = ObservationModelOptions());

  /// The view (points and view cones in base_link) at map -> base_link `pose`.
  /// `pose_cov` (x, y, theta): the pose's own uncertainty, propagated into each point's
  /// covariance (the predictive likelihood of a hypothesis whose pose is not known exactly; a
  /// pose fitted to this very view would explain it too well).
  /// `walls`: the view's wall segments (base_link), none when null.
  ViewEvaluation evaluate(const std::vector<FloorPoint>& points, const std::vector<ViewCone>& views,
                          const Pose2& pose, const HeadingObs& heading = HeadingObs(),
                          const Eigen::Matrix3d& pose_cov = Eigen::Matrix3d::Zero(),
                          const std::vector<WallSegment>* walls = nullptr) const;
  ViewEvaluation evaluate(const MatureMap& m, const Pose2& pose,
                          const Eigen::Matrix3d& pose_cov = Eigen::Matrix3d::Zero()) const {
    return evaluate(m.points, m.views, pose, m.heading, pose_cov, &m.walls);
  }
  /// The wall faces of the map that explain the wall segments `segs` (base_link) seen from
  /// camera position `cam` (base_link) at `pose` with covariance `pose_cov`: per segment the
  /// face of the nearest (Mahalanobis) wall that runs within wall_max_angle of it, lies within
  /// wall_max_distance along its normal, overlaps it along the wall and can be seen from the
  /// camera; the segments of one face that agree with its nearest one combined into one
  /// WallMatch, kept when its gain is > 0 (the face explains them better than clutter: the
  /// association window grows with the pose's uncertainty). `behind`
  /// (optional): segments no face explains that lie behind a wall from the camera. Empty when
  /// use_walls is false.
  std::vector<WallMatch> matchWalls(const std::vector<WallSegment>& segs,
                                    const Eigen::Vector2d& cam, const Pose2& pose,
                                    const Eigen::Matrix3d& pose_cov = Eigen::Matrix3d::Zero(),
                                    int* behind = nullptr) const;
  /// False inside a wall slab, outside the building or outside the grid.
  bool isFree(const Eigen::Vector2d& p) const;
  /// True when the straight motion a -> b stays in free space and crosses no wall.
  bool motionAllowed(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// True when the segment a-b crosses a wall (only walls near the segment are tested).
  bool occluded(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// Free (1), wall slab or outside (0) as an MRPT grid (display, tests).
  const mrpt::maps::COccupancyGridMap2D& freeSpace() const { return free_; }
  /// False when the map's walls do not close the building (the outside test is then off).
  bool outsideKnown() const { return outside_known_; }
  const ObservationModelOptions& options() const { return opt_; }
  /// Live tuning (Localizer::setOptions): the options evaluate() reads, validated, from the
  /// next evaluation. The free-space grid keeps the robot_radius, door_close_radius and
  /// free_space_resolution it was built with (Localizer::setOptions refuses changes of those).
  void setOptions(ObservationModelOptions o) {
    o.robot_radius = opt_.robot_radius;
    o.door_close_radius = opt_.door_close_radius;
    o.free_space_resolution = opt_.free_space_resolution;
    o.validate();
    opt_ = o;
  }

 private:
  void indexCandidates(const Eigen::Vector2d& center, double radius, std::vector<int>* edges,
                       std::vector<int>* walls) const;
  bool crosses(const std::vector<int>& walls, const Eigen::Vector2d& a,
               const Eigen::Vector2d& b) const;
  /// True when the map edge at `e` can be seen from `from` past `walls`, or could be were it
  /// 2.5 position_sigma to either side (a thick ray: its survey error).
  bool inSight(const std::vector<int>& walls, const Eigen::Vector2d& from,
               const Eigen::Vector2d& e) const;
  /// matchWalls with the candidate walls and the camera already in the map frame.
  std::vector<WallMatch> matchWallsIn(const std::vector<WallSegment>& segs,
                                      const std::vector<int>& walls, const Eigen::Vector2d& cam,
                                      const Pose2& pose, const Eigen::Matrix3d& pose_cov,
                                      int* behind) const;

  std::shared_ptr<const GlobalMap> map_;
  ObservationModelOptions opt_;
  mrpt::maps::COccupancyGridMap2D free_;
  bool outside_known_ = false;
  // Buckets of edge and wall indices on a coarse grid.
  double cell_ = 1.0, x0_ = 0.0, y0_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> edge_cells_, wall_cells_;
};

}  // namespace edgeloc

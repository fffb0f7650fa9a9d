// Mapping run (issue 16): the robot's path and the vertical edges of a building estimated
// together from one drive, given the building's walls (a floor plan) and a known start. ROS-free.
//
// Each stereo pair's local map (its floor points in base_link) arrives with the odometry pose at
// its stamp and the vanishing-point heading. A pair that moved the robot by keyframe_distance or
// turned it by keyframe_angle since the last keyframe becomes one: its pose is predicted from the
// odometry, aligned to the edges learned so far, to the vanishing-point heading (resolved against
// the plan's Manhattan axes) and to the plan's wall faces (ObservationModel::matchWalls, the
// localizer's wall model), and its points are associated with the learned edges (nearest within a
// Euclidean and a Mahalanobis gate, one point per edge and keyframe) or start new ones.
//
// Every optimise_every keyframes, and in finish(), the whole problem is solved as one sparse
// least-squares problem (Gauss-Newton with Huber weights, Eigen's SimplicialLDLT): keyframe poses
// (x, y, theta) and edge positions (x, y) as the unknowns; the start prior, the odometry between
// consecutive keyframes, the headings, the wall faces (scalar along the face's normal) and every
// sighting of an edge (its floor point in base_link with its stereo covariance) as the factors.
// Sightings farther than the chi-square gate from their edge after a solve are dropped.
//
// Why not MRPT's graph SLAM (mrpt::graphs::CNetworkOfPoses + optimize_graph_spa_levmarq, in
// Debian's libmrpt-graphslam-dev): it optimises pose-to-pose constraints only, with no landmark
// nodes and no unary factors (heading, walls). Turning the edge sightings into pose-to-pose
// constraints would need a scan matcher between sparse sets of 10-30 points and would drop the
// correlation between the views of one edge; the joint problem here is small (a 23 m drive:
// about 300 keyframes and 150 edges) and Eigen's sparse Cholesky solves it in milliseconds.
//
// An edge enters the map (finish()) after min_sightings consistent sightings from camera
// positions at least min_baseline apart, with a position std given the path below max_sigma
// (its marginal, from the solved information matrix, is reported too), seen in enough of the
// views that held it, tall enough, and not within min_separation of a stronger one. A person
// walking is seen at a new place at each keyframe and so never collects the sightings; clutter
// seen once stays out.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/local_map.h"
#include "edgeloc/core/observation_model.h"

namespace edgeloc {

struct MapperOptions {
  // Keyframes.
  double keyframe_distance = 0.15;  ///< travel since the last keyframe that makes one [m], > 0
  double keyframe_angle = 0.10;     ///< turn since the last keyframe that makes one [rad], > 0
  // Odometry between keyframes (std of the increment): sqrt(a_rw^2 d + (a_lin d)^2) in x and y,
  // sqrt(b_rw^2 d + (b_lin d)^2 + (c |dtheta|)^2) in theta, d the distance [m].
  double odom_xy_random_walk = 0.015;   ///< a_rw [m/sqrt(m)]
  double odom_xy_per_m = 0.02;          ///< a_lin [m/m]
  double odom_yaw_random_walk = 0.005;  ///< b_rw [rad/sqrt(m)]
  double odom_yaw_per_m = 0.005;        ///< b_lin [rad/m]
  double odom_yaw_per_rad = 0.02;       ///< c [rad/rad]
  double odom_xy_min = 0.001;           ///< floor of the xy std [m]
  double odom_yaw_min = 0.0005;         ///< floor of the yaw std [rad]
  /// Std of the prior on the odometry's distance scale [-] (estimated with the path: a wheel
  /// radius error is systematic, not the random walk above); 0 holds it at 1.
  double odom_scale_sigma = 0.05;
  // Vanishing-point heading.
  bool use_heading = true;
  double heading_sigma_min = 0.004;  ///< floor of its std [rad]
  double heading_gate = 0.1;         ///< ignored farther than this from the prediction [rad]
  double map_axis_offset = 0.0;      ///< the plan's Manhattan axes relative to its x axis [rad]
  // Wall faces of the plan (the model's wall_* options decide what matches).
  bool use_walls = true;
  double wall_sigma_min = 0.01;  ///< floor of a face measurement's std [m]
  // Edge sightings.
  double min_range = 0.3;          ///< points nearer to the camera are not used [m]
  double max_range = 4.0;          ///< points farther from the camera are not used [m]
  double point_sigma_min = 0.01;   ///< added to each point's std in quadrature [m]
  double association_gate = 0.15;  ///< a sighting joins an edge within this [m]
  double association_sigma = 3.0;  ///< ... and within this Mahalanobis distance [-]
  double outlier_chi2 = 9.21;      ///< a sighting beyond this chi-square (2 dof) is dropped
  double huber_sigma = 2.0;        ///< Huber threshold of every factor [std]
  unsigned iterations = 6;         ///< Gauss-Newton iterations per solve, >= 1
  unsigned optimise_every = 10;    ///< keyframes between solves of the whole problem, >= 1
  // Acceptance of an edge into the map.
  unsigned min_sightings = 3;  ///< distinct keyframes, >= 2
  double min_baseline = 0.4;   ///< spread of the camera positions of the sightings [m]
  /// Largest std of the position given the path (the sightings' own precision) [m]. The
  /// marginal (LearnedEdge::cov) also holds the path's drift since the start.
  double max_sigma = 0.05;
  /// Sightings over the keyframes whose view had the edge in it (inside the stereo view cone,
  /// within min_range..max_range, not behind a plan wall), at least [-]: a static edge is seen
  /// in most views that hold it; a person who comes back to the same spot, or a reflection, in
  /// few of them.
  double min_detection_ratio = 0.4;
  /// Two edges nearer than this that were never seen in one keyframe are one edge [m].
  double merge_distance = 0.05;
  /// Of two accepted edges nearer than this, only the one seen more often is kept: the stereo
  /// cannot resolve them (one edge detected twice, a texture line beside a frame) [m].
  double min_separation = 0.03;
  /// An edge whose tallest sighting spans less than this is clutter (chairs, tables, boxes):
  /// the building's door frames, corners and pillars are taller [m]; 0 keeps everything.
  double min_height_span = 0.55;
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// A vertical edge learned by the mapping run, in the map frame.
struct LearnedEdge {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  ///< [m]
  /// Marginal covariance [m^2]: the sightings and the path's uncertainty since the start.
  Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e-4;
  double local_sigma = 0.0;  ///< largest std given the path (the max_sigma rule) [m]
  unsigned sightings = 0;    ///< keyframes that saw it
  double baseline = 0.0;     ///< spread of the camera positions that saw it [m]
  double rms_sigma = 0.0;    ///< rms Mahalanobis distance of its sightings [-]
  unsigned expected = 0;     ///< keyframes whose view held it (min_detection_ratio)
  double height_span = 0.0;  ///< the tallest vertical extent of its sightings [m]
  bool accepted = false;     ///< passed the acceptance rules
  /// The rules it failed ("sightings", "baseline", "sigma", "detection_ratio", "height",
  /// "separation"), comma-separated; empty when accepted.
  std::string rejected_by;
};

struct MapperStats {
  std::size_t local_maps = 0;  ///< local maps given
  std::size_t keyframes = 0;
  std::size_t sightings = 0;  ///< point-edge associations kept
  std::size_t outliers = 0;   ///< sightings dropped by the chi-square gate
  std::size_t headings_used = 0;
  std::size_t wall_factors = 0;
  std::size_t solves = 0;
  std::size_t candidates = 0;  ///< edges seen in two keyframes or more
  std::size_t accepted = 0;
  double final_cost = 0.0;  ///< sum of squared whitened residuals after the last solve
  double odom_scale = 1.0;  ///< estimated odometry distance scale [-]
};

class Mapper {
 public:
  /// `plan`: the building's walls (edges, if any, are ignored: the map is learned). `model`: the
  /// wall-matching options of the localizer's observation model. Throws std::invalid_argument on
  /// invalid options or a plan without walls.
  Mapper(const GlobalMap& plan, const MapperOptions& opt = MapperOptions(),
         const ObservationModelOptions& model = ObservationModelOptions());

  /// Empty when `start` [m, m, rad] can begin a run in `plan`; otherwise why not, beginning
  /// with what is wrong ("yaw 90 is outside [-2 pi, 2 pi]: radians, not degrees", "(500, 1) is
  /// more than 5 m outside the plan ..."; non-finite). The shells check it before the drive is
  /// read; setStart refuses the same.
  static std::string startProblem(const GlobalMap& plan, const Pose2& start);
  /// The known start: map -> base_link pose `start` with covariance `cov` (x, y, theta) at the
  /// time the odometry read `odom_T_base`. Must be called before the first addLocalMap. Throws
  /// std::invalid_argument with startProblem(), or on a non-finite covariance or odometry.
  void setStart(const Pose2& start, const Eigen::Matrix3d& cov, const Pose2& odom_T_base);
  /// One stereo pair: its local map (base_link), the odom -> base_link pose at its stamp and the
  /// vanishing-point heading of the pair (valid = false when none). True when it became a
  /// keyframe. Throws std::logic_error before setStart, std::invalid_argument on a stamp older
  /// than the last keyframe's or a non-finite pose.
  bool addLocalMap(const LocalMap& local, const Pose2& odom_T_base,
                   const HeadingObs& heading = HeadingObs());
  /// Solves the whole problem, drops outliers, merges duplicates and decides which edges enter
  /// the map. May be called more than once.
  void finish();

  /// All edges seen in two keyframes or more (accepted or not), after finish().
  const std::vector<LearnedEdge>& edges() const { return learned_; }
  /// The plan's walls with the accepted edges (source "learned"), after finish().
  GlobalMap map() const;
  /// The estimated keyframe poses (map -> base_link) with their stamps.
  std::vector<std::pair<double, Pose2>> path() const;
  /// The current pose estimate of the newest keyframe.
  Pose2 pose() const;
  const MapperStats& stats() const { return stats_; }
  const MapperOptions& options() const { return opt_; }

 private:
  struct Keyframe {
    double stamp = 0.0;
    Pose2 odom;
    Pose2 pose;                                     ///< estimate, map -> base_link
    Eigen::Vector2d cam = Eigen::Vector2d::Zero();  ///< camera on the floor, base_link
    std::vector<ViewCone> views;                    ///< the pair's stereo view, base_link
    bool heading_valid = false;
    double heading = 0.0;  ///< resolved absolute heading [rad]
    double heading_var = 0.0;
    std::vector<WallMatch> walls;  ///< linearised at wall_pose
    Pose2 wall_pose;
    Eigen::Vector3d odom_sigma =
        Eigen::Vector3d::Zero();  ///< std of the increment from the previous
    Pose2 odom_increment;         ///< previous keyframe -> this one, from odometry
  };
  struct Sighting {
    int keyframe = -1;
    int edge = -1;
    Eigen::Vector2d z = Eigen::Vector2d::Zero();  ///< base_link [m]
    Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();
    float height_span = 0.0f;  ///< FloorPoint::height_span [m]
    bool inlier = true;
  };
  struct Edge {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();
    std::vector<int> sightings;
    int merged_into = -1;
  };

  class EdgeHash;  ///< learned edges by position (mapper.cpp)
  void alignKeyframe(Keyframe& kf, const std::vector<FloorPoint>& points,
                     const std::vector<WallSegment>& walls, const Eigen::Matrix3d& prior_cov,
                     const EdgeHash& hash);
  void associate(int kf_index, const std::vector<FloorPoint>& points, const EdgeHash& hash);
  void refreshEdge(int e);
  int inlierCount(int e) const;
  void solve(unsigned iterations, bool marginals);
  void rejectOutliers();
  void mergeDuplicates();
  Eigen::Matrix2d worldCov(const Sighting& s, const Pose2& pose) const;

  MapperOptions opt_;
  ObservationModelOptions model_opt_;
  GlobalMap plan_;
  std::unique_ptr<ObservationModel> model_;
  bool started_ = false;
  Pose2 start_pose_, start_odom_;
  Eigen::Matrix3d start_cov_ = Eigen::Matrix3d::Identity();
  std::vector<Keyframe> keyframes_;
  std::vector<Sighting> sightings_;
  std::vector<Edge> edges_;
  std::vector<LearnedEdge> learned_;
  std::vector<Eigen::Matrix2d> marginal_;  ///< per edge after a solve with marginals
  MapperStats stats_;
  double scale_ = 1.0;  ///< odometry distance scale (an unknown of the solve)
};

}  // namespace edgeloc

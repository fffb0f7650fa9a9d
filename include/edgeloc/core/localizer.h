// The Localizer: the state machine of continuous localization (waiting for an initial pose /
// global search / tracking / lost) around registration, global search, the retroactive
// correction and map-change detection. One update per mature local map; everything is plain
// data, times in seconds, poses map -> base_link. ROS-free: the Localization nodelet owns one
// Localizer, feeds it mature maps and odometry, and publishes what update() returns.
//
// Also here: synthetic scenes (Manhattan and corridor maps, views of them with noise, drop-outs
// and clutter) shared by the tests and bench_localization.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/global_search.h"
#include "edgeloc/core/local_map.h"
#include "edgeloc/core/map_changes.h"
#include "edgeloc/core/registration.h"
#include "edgeloc/core/retroactive.h"
#include "edgeloc/core/score_grid.h"

namespace edgeloc {

struct LocalizerOptions {
  ScoreGridOptions score;
  RegistrationOptions registration;
  GlobalSearchOptions global;
  MapChangeOptions changes;
  double map_axis_offset = 0.0;           ///< map Manhattan axes = map x/y axes + this [rad]
  bool global_on_start = true;            ///< no initial pose: search globally on first update
  unsigned min_points = 3;                ///< fewer points: heading-only correction or odometry
  double max_heading_jump = deg2rad(20);  ///< resolved heading vs prediction, at most [rad]
  /// While tracking, a vanishing-point heading whose squared innovation against the odometry
  /// prediction (variance: predicted + observation, floored) exceeds this is not used: a wrong
  /// frame (clutter at another angle filling the view) would pull the registration off. chi2,
  /// 1 dof: 10.83 = 99.9 %. The predicted variance grows while headings are refused, so a
  /// drifted filter accepts them again.
  double heading_gate = 10.83;
  double min_heading_std = deg2rad(0.5);   ///< floor of the heading observation's std [rad]
  double lost_score = 0.3;                 ///< a cycle scoring below is bad [0..1]
  double lost_sharpness = 0.15;            ///< a cycle whose peak is flatter is bad [0..1]
  unsigned lost_after = 3;                 ///< bad cycles in a row before the robot is lost
  double lost_search_radius = 1.0;         ///< widened search half-width when lost [m]
  double lost_search_angle = deg2rad(15);  ///< widened search half-width in theta [rad]
  double recover_score = 0.5;              ///< a widened-search pose needs at least this
  bool global_when_lost = true;            ///< a failed widened search goes global
  double initial_pose_search_std = 0.3;    ///< an initial pose vaguer than this is searched [m]
  double odom_noise_xy = 0.05;             ///< std added per metre when dead reckoning [m/m]
  double odom_noise_theta = 0.05;          ///< std added per radian turned [rad/rad]
  double odom_noise_theta_per_m = 0.02;    ///< heading std added per metre travelled [rad/m]
  /// Fuse each registration with the odometry prediction (an extended Kalman update on x, y,
  /// theta) instead of taking it as it is; gross outliers are gated out.
  bool fuse_odometry = true;
  /// The registration's x, y covariance is inflated by this before the update: consecutive
  /// mature maps share most of their points, so their errors are far from independent [factor].
  double measurement_correlation = 3.0;
  /// Std [m] added in quadrature to x and y of the published covariance: the systematic part of
  /// the error (stereo range bias of about 2 cm at 2 m, the same edges every cycle) that the
  /// filter cannot average away. Chosen so that every pose of the simulated runs lies within
  /// 3 sigma (docs/benchmarks.md); not used inside the filter.
  double covariance_floor_xy = 0.025;
  /// The same for the heading [rad]: the vanishing point's bias (a slightly tilted head, edges
  /// of one door frame) persists over cycles while its noise averages out.
  double covariance_floor_theta = deg2rad(0.5);
  double innovation_gate = 16.27;    ///< squared Mahalanobis innovation (chi2, 3 dof, 99.9 %)
  unsigned max_outliers_in_row = 5;  ///< gated registrations in a row before the robot is lost
  /// While hypotheses are held, a mature map this many times larger (in edges) than the one
  /// they came from (a head sweep at a standstill widening the view) is searched afresh.
  double research_growth = 1.5;
  /// Global search at a standstill (odometry moved less than sweep_max_travel and
  /// sweep_max_turn): successive mature maps are fused into one view, so a head sweep gives
  /// the search all around the robot.
  bool sweep_merge = true;
  double sweep_max_travel = 0.01;        ///< [m]
  double sweep_max_turn = deg2rad(0.5);  ///< [rad]
  /// A fresh global search commits only on a mature map of at least this many edges; from
  /// fewer (one narrow view), its hypotheses are kept and evidence gathered over cycles.
  unsigned global_commit_points = 12;
  /// A unique global result commits after repeating at the same place on this many cycles.
  unsigned global_confirm_cycles = 3;
  /// Kidnap check while tracking: a global search of the mature map every
  /// `global_check_period` cycles, and at once when the score falls below `kidnap_drop_ratio`
  /// times its running mean. A distinct pose scoring clearly better (by global.ambiguity_ratio)
  /// becomes a challenger; it is moved with odometry and registered beside the tracked pose,
  /// and replaces it (a lost event and a recovery) when it has led by the ambiguity ratio on
  /// `challenge_cycles` cycles in a row and, over the last `challenge_cycles` cycles, scored on
  /// average at least `challenge_min_level` times the normal score level.
  bool kidnap_check = true;
  unsigned global_check_period = 10;  ///< [cycles]
  double kidnap_drop_ratio = 0.7;     ///< [fraction of the running mean score]
  unsigned challenge_cycles = 5;      ///< [cycles] the challenger must lead on each of them
  unsigned challenge_min_points = 5;  ///< fewer mature-map edges: no check, the cycle not counted
  /// A carried robot sees an ordinary view of another place: at the right pose the map explains
  /// it about as well as it explains the views of normal tracking. A challenger that leads but
  /// explains the view clearly worse than that is the best of poor explanations of a poor view
  /// (false texture edges matching map edges elsewhere by chance) and is not adopted; it is
  /// followed while it keeps leading (adopted once its recent mean reaches the level) and
  /// dropped when it stops. A real kidnap into such a view leaves the tracked pose scoring
  /// badly too, which the lost detection handles. The default is global.ambiguity_ratio's: the
  /// challenger must score alike to normal tracking in the sense the search uses. A false switch
  /// ruins the run while a held real one is only followed longer, so the test errs strict.
  /// 0 disables it [fraction of the normal score level].
  double challenge_min_level = 0.85;
  /// The normal score level: running mean of the tracked cycles' scores (those that were not a
  /// drop, as for kidnap_drop_ratio) over about this many cycles, long against a stretch of
  /// weak views [cycles].
  unsigned score_level_cycles = 100;
  /// The tracked pose must have failed too: its mean score over the same cycles must be below
  /// this fraction of the normal level. When the robot is carried the map no longer explains
  /// the view at the old pose (a quarter of the level on the kidnap bags); a look-alike place
  /// that merely explains a good view a little better (an L corridor's other leg, 11 m away
  /// and turned 90 deg, at 1.2 times the tracked pose's score) is no kidnap. 1 disables it
  /// [fraction of the normal score level].
  double challenge_max_incumbent_level = 0.7;
  bool detect_changes = true;     ///< run map-change detection after good cycles
  double change_min_score = 0.5;  ///< only registrations this good feed map changes
  /// Throws std::invalid_argument naming the offending field (also of the nested options).
  void validate() const;
};

enum class LocalizerState { WaitingForInitialPose, GlobalSearch, Tracking, Lost };
const char* toString(LocalizerState s);

struct LocalizationResult {
  double stamp = 0.0;  ///< stamp of the mature local map [s]
  LocalizerState state = LocalizerState::WaitingForInitialPose;
  bool pose_valid = false;  ///< false: do not publish pose or map -> odom
  Pose2 pose;               ///< map -> base_link at `stamp`
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< x, y, theta
  double score = 0.0;                                        ///< normalised fast score 0..1
  double peak_sharpness = 0.0;                               ///< 0 flat .. 1 sharp
  Pose2 map_to_odom;             ///< the retroactive correction (valid with pose_valid)
  bool ambiguous = false;        ///< symmetric hypotheses: evidence is being gathered
  int hypotheses = 0;            ///< hypotheses held during a global search
  int iterations = 0;            ///< hill-climbing moves
  bool heading_used = false;     ///< the vanishing-point heading fixed theta (2D search)
  bool heading_only = false;     ///< no usable edges: heading alone corrected (thesis Fig. 17)
  bool outlier = false;          ///< the registration was gated out against the prediction
  bool kidnap_detected = false;  ///< a challenger replaced the tracked pose this cycle
  double innovation = 0.0;       ///< squared Mahalanobis distance registration vs prediction
  bool global_search_run = false;
  bool recovered = false;  ///< this cycle ended a lost / global-search episode
  std::string message;     ///< what happened, for logs and diagnostics
};

struct LocalizerDiagnostics {
  std::uint64_t cycles = 0, tracked = 0, bad_cycles = 0, heading_only = 0, dead_reckoning = 0,
                global_searches = 0, widened_searches = 0, lost_events = 0, recoveries = 0,
                ambiguous_cycles = 0, wall_rejections = 0, outliers = 0, kidnap_checks = 0,
                challengers = 0, kidnaps = 0,
                held_challengers = 0;  ///< led challenge_cycles but below challenge_min_level
  std::uint64_t headings_refused = 0;  ///< vanishing-point headings outside heading_gate
};

class Localizer {
 public:
  explicit Localizer(const GlobalMap& map, const LocalizerOptions& opt = LocalizerOptions());

  /// An initial pose (rviz "2D Pose Estimate"), valid at the next update's stamp.
  void setInitialPose(const Pose2& map_T_base, const Eigen::Matrix3d& cov);
  /// The same, with the odometry at the time the pose holds (moved to the next stamp).
  void setInitialPose(const Pose2& map_T_base, const Eigen::Matrix3d& cov,
                      const Pose2& odom_T_base);
  /// Forget the pose and search the whole map on the next update.
  void requestGlobalLocalization();
  /// One localization cycle.
  LocalizationResult update(const MatureMap& map, const Pose2& odom_T_base_at_stamp);

  LocalizerState state() const { return state_; }
  const LocalizerDiagnostics& diagnostics() const { return diag_; }
  const MapChangeDetector& mapChanges() const { return changes_; }
  GlobalMap withChanges() const { return changes_.withChanges(); }
  const RetroactiveCorrection& correction() const { return correction_; }
  const GlobalMap& map() const { return *map_; }
  const FastScorer& scorer() const { return *scorer_; }
  const Registrar& registrar() const { return *registrar_; }
  const GlobalSearcher& globalSearcher() const { return *global_; }
  const LocalizerOptions& options() const { return opt_; }
  /// The normal score level the kidnap check compares a challenger with (0: none yet).
  double scoreLevel() const { return score_level_; }
  /// Global search of the whole map (with the Manhattan headings when `heading` is valid).
  GlobalSearchResult globalLocalize(const std::vector<FloorPoint>& points,
                                    const HeadingObs& heading) const;

 private:
  struct Track {
    Pose2 pose, odom;
    double evidence = 0.0;
  };
  /// The vanishing-point heading resolved near `predicted`, if within max_heading_jump and,
  /// when predicted_var >= 0 [rad^2], within heading_gate of the prediction.
  bool headingUsable(const HeadingObs& h, double predicted, double* resolved,
                     double predicted_var = -1.0) const;
  /// Local registration around `predicted`: 2D with the vanishing-point heading when it is
  /// usable there (variance floored by min_heading_std; gated when predicted_var >= 0), else 3D.
  RegistrationResult registerNear(const MatureMap& m, const Pose2& predicted,
                                  double predicted_var = -1.0) const;
  void accept(LocalizationResult& r, const Pose2& odom);
  bool runGlobal(const MatureMap& m, const Pose2& odom, LocalizationResult& r);
  void deadReckon(const Pose2& predicted, const Pose2& odom, LocalizationResult& r);
  /// Kidnap check after a tracked cycle whose (incumbent) registration scored `score`; true
  /// when a challenger took over (r then holds its pose and is accepted).
  bool challengeTracking(const MatureMap& m, const Pose2& odom, double score,
                         LocalizationResult& r);
  /// cov_ moved with the odometry increment from odom_ to `odom` (motion noise added).
  Eigen::Matrix3d predictCovariance(const Pose2& odom) const;

  LocalizerOptions opt_;
  std::shared_ptr<const GlobalMap> map_;
  std::shared_ptr<const FastScorer> scorer_;
  std::shared_ptr<const Registrar> registrar_;
  std::shared_ptr<const GlobalSearcher> global_;
  MapChangeDetector changes_;
  RetroactiveCorrection correction_;
  LocalizerState state_ = LocalizerState::WaitingForInitialPose;
  LocalizerDiagnostics diag_;
  bool have_pose_ = false, initial_pending_ = false, initial_has_odom_ = false;
  Pose2 pose_, odom_, initial_odom_;
  Eigen::Matrix3d cov_ = Eigen::Matrix3d::Identity();
  unsigned bad_in_row_ = 0, outliers_in_row_ = 0;
  std::vector<Track> tracks_;  ///< hypotheses of an ambiguous global search
  bool has_challenger_ = false;
  Track challenger_;
  double incumbent_evidence_ = 0.0, score_mean_ = 0.0;
  std::vector<double> challenge_scores_;  ///< the challenger's score on each counted cycle
  std::vector<double> incumbent_scores_;  ///< the tracked pose's score on the same cycles
  double score_level_ = 0.0;              ///< slow running mean: see score_level_cycles
  unsigned score_level_n_ = 0;
  unsigned challenge_done_ = 0, since_check_ = 0;
  Pose2 confirm_pose_, confirm_odom_;
  unsigned confirm_count_ = 0;
  std::size_t searched_points_ = 0;  ///< mature-map edges of the search the tracks came from
  bool sweep_valid_ = false;
  Pose2 sweep_odom_;
  std::vector<FloorPoint> sweep_points_;  ///< the merged view of a standstill global search
};

// ----------------------------------------------------------------------------------------------
// Synthetic scenes for tests and benchmarks.
namespace synthetic {

/// A straight corridor along x from 0 to `length`, walls at y = 0 and y = width, with end walls;
/// door frames (pairs of edges 0.9 m apart) at random places on both walls and a few pillars.
/// `point_symmetric`: the edges are mirrored through the centre (a 180 deg turn maps the map
/// onto itself), the symmetric case global localization must flag.
GlobalMap corridor(double length, double width, unsigned seed, bool point_symmetric = false);
/// A Manhattan floor of width x height [m]: 8 m blocks of rooms between 2 m corridors, walls with
/// door gaps (edges at every wall end), random pillars.
GlobalMap manhattan(double width, double height, unsigned seed);

struct ViewOptions {
  double min_range = 1.0, max_range = 4.0;  ///< [m]
  double fov = deg2rad(60.0);               ///< full field of view [rad]
  double noise = 0.015;                     ///< std of the point position [m]
  double dropout = 0.1;                     ///< probability a visible edge is missed
  int clutter = 2;                          ///< points that are not on the map, in view
  double score_min = 6.0, score_max = 10.0;
};
/// The map's edges visible from `map_T_base` (range, field of view, no wall in between), in
/// base_link, with noise, drop-outs and clutter.
std::vector<FloorPoint> view(const GlobalMap& map, const Pose2& map_T_base, const ViewOptions& opt,
                             std::mt19937& rng);
/// A random pose inside the corridors of `map` from which at least `min_points` edges are
/// visible; false when none was found in `tries`.
bool randomPose(const GlobalMap& map, const ViewOptions& opt, std::mt19937& rng, int min_points,
                Pose2* pose, int tries = 2000);

}  // namespace synthetic
}  // namespace edgeloc

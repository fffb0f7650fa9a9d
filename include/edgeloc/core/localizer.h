// The Localizer: the state machine of continuous localization around three pieces with their
// own tests: the ObservationModel (how likely a view is at a pose, with the map's own errors and
// negative evidence), the HypothesisBank (the places the robot may be, each a PoseTracker EKF
// moved by odometry and weighted by the accumulated log-likelihood of the views) and the fine
// registration (hill climbing), the measurement of each tracker. One update per mature local
// map; plain data, times in seconds, poses map -> base_link. ROS-free: the Localization nodelet
// owns one Localizer, feeds it mature maps and odometry, and publishes what update() returns.
//
// States: WaitingForInitialPose; GlobalSearch (no pose published: hypotheses from the global
// search gather evidence until one is clearly the most likely); Tracking (the committed
// hypothesis is published with its EKF covariance); Ambiguous (a rival place is plausible too:
// the committed pose is still followed but published with a covariance that covers the rivals,
// and map -> odom is not jumped); Lost (the committed hypothesis no longer explains the views:
// nothing published until a hypothesis is clearly the most likely and explains the view).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/global_search.h"
#include "edgeloc/core/heading_offset.h"
#include "edgeloc/core/hypotheses.h"
#include "edgeloc/core/local_map.h"
#include "edgeloc/core/map_changes.h"
#include "edgeloc/core/observation_model.h"
#include "edgeloc/core/odometry_scale.h"
#include "edgeloc/core/pose_tracker.h"
#include "edgeloc/core/registration.h"
#include "edgeloc/core/retroactive.h"
#include "edgeloc/core/score_grid.h"

namespace edgeloc {

struct LocalizerOptions {
  ScoreGridOptions score;
  RegistrationOptions registration;
  GlobalSearchOptions global;
  MapChangeOptions changes;
  ObservationModelOptions model;
  PoseTrackerOptions tracker;
  HypothesisBankOptions hypotheses;
  OdometryScaleOptions odometry_scale;    ///< the online odometry scale (odometry_scale.h)
  HeadingOffsetOptions heading_offset;    ///< the published heading's offset (heading_offset.h)
  double map_axis_offset = 0.0;           ///< map Manhattan axes = map x/y axes + this [rad]
  bool global_on_start = true;            ///< no initial pose: search globally on first update
  unsigned min_points = 3;                ///< fewer points: heading-only correction or odometry
  double max_heading_jump = deg2rad(20);  ///< resolved heading vs prediction, at most [rad]
  double min_heading_std = deg2rad(0.5);  ///< floor of the heading observation's std [rad]
  double lost_score = 0.3;                ///< a registration scoring below is bad [0..1]
  double lost_sharpness = 0.15;           ///< a registration whose peak is flatter is bad [0..1]
  /// Bad cycles in a row (bad registrations, or gated ones) before the committed hypothesis
  /// counts as lost [cycles].
  unsigned lost_after = 3;
  unsigned max_outliers_in_row = 5;  ///< registrations gated out in a row: lost [cycles]
  /// An odometry fault the motion noise does not cover (a bump turning the base, a wheel
  /// slipping on a turn) leaves the tracker's heading off by more than its covariance says, so
  /// the gate refuses every vanishing-point heading after it and the registrations pull the
  /// heading back by a fraction of a degree a cycle while the view is explained badly. After
  /// this many refusals in a row that agree with each other (within heading_reset_spread) and
  /// with a registration whose heading is free (within 3 sigma of both), the tracker's heading
  /// variance is widened to cover the disagreement and the heading is used [cycles]; 0: never.
  /// The registration's agreement is what keeps a consistently wrong vanishing point (clutter
  /// at another angle, a wall off the Manhattan axes) from being taken.
  unsigned heading_reset_after = 3;
  double heading_reset_spread = 0.0262;    ///< refused innovations' max - min (1.5 deg) [rad], > 0
  double lost_search_radius = 1.0;         ///< widened search half-width when lost [m]
  double lost_search_angle = deg2rad(15);  ///< widened search half-width in theta [rad]
  bool global_when_lost = true;            ///< when lost, search the whole map too
  double initial_pose_search_std = 0.3;    ///< an initial pose vaguer than this is searched [m]
  /// Fuse each registration with the tracker's prediction (EKF update) instead of taking it as
  /// it is.
  bool fuse_odometry = true;
  /// Std [m] added in quadrature to x and y of the published covariance: the systematic part of
  /// the error (stereo range bias of about 2 cm at 2 m, the same edges every cycle) that the
  /// filter cannot average away; not used inside the filter.
  double covariance_floor_xy = 0.025;
  /// The same for the heading [rad]: the vanishing point's bias persists over cycles.
  double covariance_floor_theta = deg2rad(0.5);
  /// While hypotheses are searched, a mature map this many times larger (in edges) than the one
  /// they came from (a head sweep widening the view) is searched afresh.
  double research_growth = 1.5;
  /// Global search at a standstill (odometry moved less than sweep_max_travel and
  /// sweep_max_turn): successive mature maps are fused into one view, so a head sweep gives the
  /// search all around the robot.
  bool sweep_merge = true;
  double sweep_max_travel = 0.01;        ///< [m]
  double sweep_max_turn = deg2rad(0.5);  ///< [rad]
  /// A search commits only when its most likely hypothesis has explained at least this many
  /// points over the cycles it was followed, each view's count weighted by its evidence weight
  /// (HypothesisBankOptions::evidence_distance; a merged standstill view counts as it is): one
  /// narrow view of a few edges, seen again and again, is not enough.
  unsigned global_commit_points = 12;
  /// ... and was the most likely place on this many cycles in a row [cycles].
  unsigned global_confirm_cycles = 3;
  /// Kidnap check while tracking: the mature map is searched globally every
  /// global_check_period cycles (and when the tracked place registers badly or explains less
  /// than min_explained_fraction of the view); the distinct places found enter the
  /// hypothesis bank under the kidnap prior and compete with the tracked one over the views.
  bool kidnap_check = true;
  unsigned global_check_period = 10;  ///< [cycles]
  /// A rival place at least this probable (posterior) makes the state Ambiguous [0, 1).
  double ambiguous_posterior = 0.001;
  /// A rival replaces the tracked place at this posterior (0, 1], and only once the tracked
  /// place explains less than min_explained_fraction of the views (running mean): leaving a
  /// place that still explains them needs more than likelihood (until then: Ambiguous).
  double switch_posterior = 0.999;
  /// A search (global, lost, vague initial pose) commits to its most likely place at this
  /// posterior (0, 1].
  double commit_posterior = 0.999;
  /// A pose committed or switched to must explain at least this fraction of the view's points
  /// (model check: with 10-25 % clutter the right place explains most) [0, 1].
  double min_explained_fraction = 0.5;
  /// Before a search commits, or a kidnap check switches, to a place for the first time, the
  /// map is asked where else the view fits: a wide global search (GlobalSearchOptions::
  /// lookalike_candidate_ratio, lookalike_max_hypotheses) of the view. The places it finds that
  /// the bank does not hold enter it as likely as the place itself, and the commit waits until
  /// the views tell them apart: the posterior is over the places proposed, and a place the
  /// narrow search missed (a few of its edges missing from the plan) would otherwise never be
  /// weighed.
  bool lookalike_check = true;
  /// A place found late (a look-alike, or a place a later search finds while none is
  /// committed) is weighed against the best held on this many past views besides the current
  /// one, each taken after evidence_distance of travel or evidence_turn of turn, both places
  /// moved back along the odometry [views], <= 64: the views the best's lead was built on.
  /// Views older than 4 * lookalike_history * evidence_distance of travel are not used (the
  /// odometry's drift); a place whose path back runs through a wall is not added.
  unsigned lookalike_history = 8;
  /// A view that changes while the odometry stands still is new evidence as well (the robot
  /// was carried, or the head turned): the evidence weight of a view at a standstill
  /// (sweep_max_travel, sweep_max_turn) is at least the fraction of its points that are new
  /// structure: explained by a map edge at some held place, and farther than
  /// view_change_radius from every point of the views of the last view_change_memory seconds
  /// (in the odometry frame). A view with at least view_change_check of its points new runs
  /// the kidnap check at once. Odometry alone says nothing of a carry.
  bool view_change_evidence = true;
  double view_change_radius = 0.15;  ///< [m] > 0: a point this close to a remembered one is seen
  double view_change_memory = 1.0;   ///< [s] > 0
  double view_change_check = 0.25;   ///< fraction of the view's points, (0, 1]
  bool detect_changes = true;        ///< run map-change detection after good tracked cycles
  double change_min_score = 0.5;     ///< only registrations this good feed map changes
  /// Throws std::invalid_argument naming the offending field (also of the nested options).
  void validate() const;
};

enum class LocalizerState { WaitingForInitialPose, GlobalSearch, Tracking, Ambiguous, Lost };
const char* toString(LocalizerState s);

struct LocalizationResult {
  double stamp = 0.0;  ///< stamp of the mature local map [s]
  LocalizerState state = LocalizerState::WaitingForInitialPose;
  bool pose_valid = false;  ///< false: do not publish pose or map -> odom
  Pose2 pose;               ///< map -> base_link at `stamp`
  /// x, y, theta; in Ambiguous it covers the plausible rivals (HypothesisBank::rivalry).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  double score = 0.0;            ///< normalised fast score 0..1 of the committed registration
  double peak_sharpness = 0.0;   ///< 0 flat .. 1 sharp
  Pose2 map_to_odom;             ///< the retroactive correction (valid with pose_valid)
  bool ambiguous = false;        ///< more than one place is plausible
  int hypotheses = 0;            ///< places held
  double posterior = 0.0;        ///< of the published (or best) hypothesis
  double rival_posterior = 0.0;  ///< of the most probable other place
  double rival_distance = 0.0;   ///< its distance from the published pose [m]
  double odometry_scale = 1.0;   ///< true metres per odometry metre the prediction uses
  double heading_offset = 0.0;   ///< removed from the tracked heading to publish it [rad]
  ViewEvaluation view;           ///< the observation model at the published pose
  int iterations = 0;            ///< hill-climbing moves
  bool heading_used = false;     ///< the vanishing-point heading fixed theta (2D search)
  bool heading_only = false;     ///< no usable edges: heading alone corrected (thesis Fig. 17)
  bool outlier = false;          ///< the registration was gated out against the prediction
  bool kidnap_detected = false;  ///< another place replaced the tracked one this cycle
  double innovation = 0.0;       ///< squared Mahalanobis distance registration vs prediction
  int walls_used = 0;            ///< wall faces that corrected the pose this cycle (issue 17)
  bool global_search_run = false;
  bool recovered = false;  ///< this cycle ended a lost / global-search episode
  std::string message;     ///< what happened, for logs and diagnostics
};

struct LocalizerDiagnostics {
  std::uint64_t cycles = 0, tracked = 0, bad_cycles = 0, heading_only = 0, dead_reckoning = 0,
                global_searches = 0, widened_searches = 0, lost_events = 0, recoveries = 0,
                ambiguous_cycles = 0, wall_rejections = 0, outliers = 0, kidnap_checks = 0,
                kidnaps = 0;
  std::uint64_t headings_refused = 0;    ///< vanishing-point headings outside heading_gate
  std::uint64_t heading_resets = 0;      ///< tracker headings widened (heading_reset_after)
  std::uint64_t places_added = 0;        ///< hypotheses that entered the bank
  std::uint64_t impossible = 0;          ///< hypotheses dropped in a wall or outside the building
  std::uint64_t commits_refused = 0;     ///< most likely pose did not explain enough of the view
  std::uint64_t lookalike_searches = 0;  ///< wide searches before a commit or switch
  std::uint64_t lookalikes_added = 0;    ///< places they added to the bank
  std::uint64_t view_changes = 0;        ///< views that changed at a standstill (view_change_check)
  /// Cycles refused (non-finite odometry or stamp) or cleaned (non-finite points or heading).
  std::uint64_t refused_inputs = 0;
};

class Localizer {
 public:
  explicit Localizer(const GlobalMap& map, const LocalizerOptions& opt = LocalizerOptions());

  /// An initial pose (rviz "2D Pose Estimate"), valid at the next update's stamp. Refused
  /// (std::invalid_argument) when not finite or the covariance is not positive definite.
  void setInitialPose(const Pose2& map_T_base, const Eigen::Matrix3d& cov);
  /// The same, with the odometry at the time the pose holds (moved to the next stamp).
  void setInitialPose(const Pose2& map_T_base, const Eigen::Matrix3d& cov,
                      const Pose2& odom_T_base);
  /// Forget the pose and search the whole map on the next update.
  void requestGlobalLocalization();
  /// One localization cycle. Non-finite odometry or stamps refuse the cycle (state kept);
  /// non-finite points and headings are dropped. Nothing non-finite is ever returned as valid.
  LocalizationResult update(const MatureMap& map, const Pose2& odom_T_base_at_stamp);

  LocalizerState state() const { return state_; }
  const LocalizerDiagnostics& diagnostics() const { return diag_; }
  /// The odometry scale the prediction uses, and the straight travel it was learnt on [m].
  const OdometryScaleEstimator& odometryScale() const { return odometry_scale_; }
  const HeadingOffsetEstimator& headingOffset() const { return heading_offset_; }
  const MapChangeDetector& mapChanges() const { return changes_; }
  GlobalMap withChanges() const { return changes_.withChanges(); }
  const RetroactiveCorrection& correction() const { return correction_; }
  const GlobalMap& map() const { return *map_; }
  const FastScorer& scorer() const { return *scorer_; }
  const Registrar& registrar() const { return *registrar_; }
  const GlobalSearcher& globalSearcher() const { return *global_; }
  const ObservationModel& model() const { return *model_; }
  const HypothesisBank& hypotheses() const { return bank_; }
  const LocalizerOptions& options() const { return opt_; }
  /// Live tuning (cfg/Localization.cfg, docs/live_tuning.md): new options from the next
  /// update on, keeping the pose, its covariance, the hypothesis bank (and its booked
  /// evidence), the retroactive correction, the map changes and the state. Validated first:
  /// on refusal (std::invalid_argument naming the field) nothing changes.
  /// Live: every scalar of LocalizerOptions (thresholds, gates, lost / kidnap / commit /
  /// sweep settings, covariance floors, map_axis_offset), tracker (passed to each EKF step;
  /// the covariances held grow with the new noise from the next prediction), hypotheses (from
  /// the next view, new place and normalize; fault_tolerance raised from 0 books pairs from
  /// the next view on) and the model's probabilities and match settings (next evaluation).
  /// Refused as "not live-tunable" (built into grids or shared objects at construction; change
  /// them with a restart): score.* (sigma_global, sigma_local, max_building_size: the score
  /// grids), registration.* (window_xy, step_initial, step_final, window_theta: the registrar
  /// is shared with the global search's grid pyramid), global.* (that pyramid), changes.*
  /// (the map-change detector keeps its own) and the model's free-space grid (robot_radius,
  /// door_close_radius, free_space_resolution).
  void setOptions(const LocalizerOptions& opt);
  /// Global search of the whole map (with the Manhattan headings when `heading` is valid);
  /// wide: the look-alike search (GlobalSearchOptions::lookalike_candidate_ratio).
  GlobalSearchResult globalLocalize(const std::vector<FloorPoint>& points,
                                    const HeadingObs& heading, bool wide = false) const;

 private:
  /// The places are tracked with the heading the cameras see (a head yaw calibration error
  /// included, so that the vanishing point and the edges agree with the state); a pose goes out
  /// with the heading offset learnt so far removed (toBase, HeadingOffsetEstimator) and comes in
  /// with it added (fromBase).
  Pose2 toBase(const Pose2& tracked) const;
  Pose2 fromBase(const Pose2& base) const;
  /// What one cycle did to one hypothesis.
  struct Step {
    RegistrationResult reg;
    bool registered = false;  ///< enough points: a registration was run
    bool good = false;        ///< a good registration was used
    bool outlier = false;     ///< good but gated out against the prediction
    bool heading_only = false, heading_refused = false;
    bool heading_outlier = false;    ///< heading-only update gated out
    bool heading_reset = false;      ///< the tracker's heading widened (heading_reset_after)
    bool heading_seen = false;       ///< a vanishing-point heading resolved near the prediction
    double heading = 0.0;            ///< that heading [rad]
    double predicted_heading = 0.0;  ///< the tracker's heading before this cycle's updates [rad]
    double innovation = 0.0;
    int walls_used = 0;   ///< wall faces whose measurement updated the tracker
    int walls_gated = 0;  ///< wall faces gated out against the prediction
  };
  /// The vanishing-point heading resolved near `predicted`, if within max_heading_jump and,
  /// when predicted_var >= 0 [rad^2], within the tracker's heading gate of the prediction.
  bool headingUsable(const HeadingObs& h, double predicted, double* resolved,
                     double predicted_var = -1.0) const;
  /// Local registration around `predicted`: 2D with the vanishing-point heading when usable
  /// (gated when predicted_var >= 0), else 3D.
  RegistrationResult registerNear(const MatureMap& m, const Pose2& predicted,
                                  double predicted_var = -1.0) const;
  /// Moves every hypothesis with odometry, refines it with its registration and weighs it by
  /// the view; drops impossible ones. Returns the committed hypothesis' step.
  /// accumulate = false: the view's log-likelihood replaces the weights (a merged standstill
  /// view, which holds all the evidence of the standstill).
  Step advance(const MatureMap& m, const Pose2& odom, bool gate_heading, bool accumulate);
  /// The registration (or the heading alone) and then the walls (updateWalls).
  Step refine(PlaceHypothesis& h, const MatureMap& m, bool gate_heading, double independence);
  Step refineEdges(PlaceHypothesis& h, const MatureMap& m, bool gate_heading, double independence);
  /// After a cycle's updates: whether the heading used resolves h's unresolved heading (it
  /// sides with the prediction) or not (it sides with the refused one), and a registration
  /// used ends the alternative's position drift.
  void settleUnresolved(PlaceHypothesis& h, const Step& s) const;
  /// Scored above lost_score, a peak sharper than lost_sharpness, not at the window's edge.
  bool goodRegistration(const RegistrationResult& r) const;
  /// One more vanishing-point heading refused for h (`heading`, variance `hvar`): after
  /// heading_reset_after consistent refusals corroborated by a registration with the heading
  /// free, h's heading variance is widened to cover them (true: the heading is then used).
  bool headingReset(PlaceHypothesis& h, const MatureMap& m, double heading, double hvar);
  /// EKF updates of `h` with the view's wall faces (ObservationModel::matchWalls), counted in
  /// *s.
  void updateWalls(PlaceHypothesis& h, const MatureMap& m, double independence, Step* s);
  /// How a place a search found enters the bank: as likely as the best held (a fresh search,
  /// whose view the next cycle weighs every place on); against the best (as likely, less the
  /// lead the best has on this view beyond what fault_tolerance map errors could give: a place
  /// earlier searches missed); or under the kidnap prior (the kidnap check while tracking).
  enum class NewPlace { AtPar, AgainstBest, KidnapPrior };
  /// Global (or regional) search of `m`; its distinct places enter the bank as `how` says.
  void seed(const MatureMap& m, const Pose2& odom, const SearchRegion* region, NewPlace how);
  /// The free places of `gr` enter the bank (skip_held: not those within the search's
  /// distinct_distance and distinct_angle of a held place); returns how many did, and the
  /// distance of the nearest from the best held in *nearest.
  int addPlaces(const GlobalSearchResult& gr, const MatureMap& view, const Pose2& odom,
                NewPlace how, bool skip_held, double* nearest);
  /// The observation model at `pose` (now, at odometry `odom`) on `view`, then on each past
  /// view with the pose moved back along the odometry (not possible: too old to use).
  std::vector<ViewEvaluation> viewsAt(const Pose2& pose, const MatureMap& view,
                                      const Pose2& odom) const;
  /// How far the best (its viewsAt) leads `other` over `view` and the past views, beyond what
  /// fault_tolerance map errors could give [nats], >= 0 (HypothesisBank::robustLead); infinite
  /// when `other` is impossible now or on its path back.
  double leadOverViews(const std::vector<ViewEvaluation>& best, const Pose2& other,
                       const MatureMap& view, const Pose2& odom) const;
  /// Keeps `m` as a past view when the robot moved or turned enough since the last one.
  void rememberView(const MatureMap& m, const Pose2& odom);
  void onTracking(const MatureMap& m, const Pose2& odom, LocalizationResult& r);
  void onSearching(const MatureMap& m, const Pose2& odom, LocalizationResult& r);
  /// A hypothesis that may be committed to: most likely by commit_posterior, confirmed, and
  /// explaining this cycle's mature map `current`, on a `view` (the merged standstill view, or
  /// `current`) of at least min_points edges. -1 when none.
  int committable(const MatureMap& current, const MatureMap& view, LocalizationResult& r);
  /// The look-alike check (lookalike_check) of the bank's hypothesis `index` on `view`, once
  /// per hypothesis and search episode: the places found enter the bank; true when with them
  /// the hypothesis' robust posterior falls below `min_posterior` (the commit or switch then
  /// waits), with r.message saying so.
  bool holdLookalikes(int index, const MatureMap& view, const Pose2& odom, double min_posterior,
                      LocalizationResult& r);
  /// The region a vague initial pose gives, moved to `odom`.
  SearchRegion initialRegion(const Pose2& odom) const;
  void publish(const PlaceHypothesis& h, const Step& s, const Pose2& odom, LocalizationResult& r);
  void enterSearch(LocalizerState s);
  /// update() after its input checks.
  LocalizationResult step(const MatureMap& m, const Pose2& odom, LocalizationResult& r);

  LocalizerOptions opt_;
  std::shared_ptr<const GlobalMap> map_;
  std::shared_ptr<const FastScorer> scorer_;
  std::shared_ptr<const Registrar> registrar_;
  std::shared_ptr<const GlobalSearcher> global_;
  std::shared_ptr<ObservationModel> model_;  ///< not const: setOptions tunes it
  MapChangeDetector changes_;
  RetroactiveCorrection correction_;
  HypothesisBank bank_;
  OdometryScaleEstimator odometry_scale_;
  HeadingOffsetEstimator heading_offset_;
  LocalizerState state_ = LocalizerState::WaitingForInitialPose;
  LocalizerDiagnostics diag_;
  std::uint32_t committed_ = 0;                   ///< id of the committed hypothesis (0: none)
  std::vector<std::uint32_t> lookalike_checked_;  ///< hypotheses whose look-alikes were held
  struct PastView {
    MatureMap map;
    Pose2 odom;           ///< odometry at its stamp
    double travel = 0.0;  ///< past_travel_ then [m]
  };
  std::deque<PastView> past_views_;  ///< oldest first, at most lookalike_history
  struct RecentView {
    double stamp = 0.0;
    std::vector<Eigen::Vector2d> points;  ///< in the odometry frame [m]
  };
  std::deque<RecentView> recent_views_;  ///< the last view_change_memory seconds of views
  /// The fraction of the view's points that are new structure (view_change_evidence), and
  /// remembers the view; 0 when off, on an empty view, or without `count` (moving: only
  /// remembered, the odometry measures the news).
  double viewChange(const MatureMap& m, const Pose2& odom,
                    const std::vector<ViewEvaluation>& evaluations, bool count);
  bool view_changed_ = false;  ///< the last cycle's view changed by view_change_check
  double last_weight_ = 0.0;   ///< the evidence weight of the last view weighed
  double past_travel_ = 0.0;   ///< odometry path length so far [m]
  bool initial_pending_ = false, initial_has_odom_ = false, initial_wide_ = false;
  Pose2 initial_pose_, initial_odom_;
  Eigen::Matrix3d initial_cov_ = Eigen::Matrix3d::Identity();
  unsigned since_check_ = 0, outliers_in_row_ = 0;
  bool have_last_odom_ = false;
  Pose2 last_odom_;  ///< odometry of the previous update (the evidence weight's increment)
  std::size_t searched_points_ = 0;  ///< mature-map edges of the search the bank came from
  bool sweep_valid_ = false;
  bool merging_ = false;  ///< the last searching cycle weighed a merged standstill view
  Pose2 sweep_odom_;
  std::vector<FloorPoint> sweep_points_;  ///< the merged view of a standstill search
  std::vector<ViewCone> sweep_views_;
  unsigned sweep_cycles_ = 0;  ///< mature maps merged into the standstill view
  /// Evidence weight of the merged standstill view (see HypothesisBankOptions).
  double mergedViewWeight() const;
};

}  // namespace edgeloc

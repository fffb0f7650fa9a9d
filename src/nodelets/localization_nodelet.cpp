// Localization: a thin shell around edgeloc::Localizer. Loads the global map and publishes it
// latched (walls as an OccupancyGrid, edges as markers), registers each mature local map once
// odom -> base_link is known at its stamp, publishes the pose with covariance, the corrected
// path, diagnostics and map -> odom (the retroactive correction), republished on a timer stamped
// now + transform_tolerance (as amcl does) so map -> base_link always follows odometry.
// Interfaces as amcl: initialpose, global_localization (std_srvs/Empty); save_map_changes
// (std_srvs/Trigger) writes the promoted new edges next to the original map, never over it.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <edgeloc/LocalizationConfig.h>
#include <edgeloc/MatureLocalMap.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <message_filters/subscriber.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>

#include "edgeloc/core/initial_pose.h"
#include "edgeloc/core/localizer.h"
#include "edgeloc/core/map_source.h"
#include "edgeloc/core/wall_grid.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/grid_conversions.h"
#include "edgeloc/ros/live_tuning.h"
#include "edgeloc/ros/map_odom_broadcaster.h"
#include "edgeloc/ros/msg_conversions.h"
#include "edgeloc/ros/options.h"
#include "edgeloc/ros/param_reader.h"
#include "edgeloc/ros/problem_counter.h"

namespace edgeloc {

class LocalizationNodelet : public nodelet::Nodelet {
 public:
  LocalizationNodelet() : problems_("localization") {}

 private:
  void onInit() override {
    initOrDie(getName(), [this] { init(); });
  }

  void init() {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    ParamReader p(pnh, "localization");
    const LocalizerOptions o = loadLocalizerOptions(p);
    p.get("map_file", map_file_);
    p.get("map_frame", map_frame_);
    p.get("odom_frame", odom_frame_);
    p.get("base_frame", base_frame_);
    p.get("transform_tolerance", transform_tolerance_);
    p.get("tf_publish_rate", tf_rate_);
    p.get("diagnostics_period", diag_period_);
    bool initial_known = false;
    double ix = 0, iy = 0, iyaw = 0, istd_xy = 0.1, istd_yaw = 0.05;
    p.get("initial_pose_known", initial_known);
    p.get("initial_x", ix);
    p.get("initial_y", iy);
    p.get("initial_yaw", iyaw);
    p.get("initial_std_xy", istd_xy);
    p.get("initial_std_yaw", istd_yaw);
    // An initial pose whose odometry is missing at its time is widened by what the robot may
    // have driven in the gap, or refused above initial_pose_max_std (core/initial_pose.h).
    p.get("initial_pose_max_speed", anchor_.max_speed);
    p.get("initial_pose_max_yaw_rate", anchor_.max_yaw_rate);
    p.get("initial_pose_max_std", anchor_.max_std_xy);
    anchor_.validate();
    double tf_buffer = 60.0;
    p.get("tf_buffer_duration", tf_buffer);
    if (map_file_.empty())
      throw std::invalid_argument("~map_file is required (maps/<site>/map.yaml)");
    if (!(tf_rate_ > 0)) throw std::invalid_argument("~tf_publish_rate must be > 0 [Hz]");
    if (!(transform_tolerance_ >= 0))
      throw std::invalid_argument("~transform_tolerance must be >= 0 [s]");
    p.finish();

    // Throws a message naming the file and key; the configured size bound, not the default.
    map_ = loadMapSource(map_file_, o.score.max_building_size);
    localizer_ = std::make_unique<Localizer>(map_, o);
    // Live tuning (cfg/Localization.cfg): from the next mature map, the pose, hypotheses and
    // map -> odom kept; under the lock of every other callback (the manager may run them on
    // several threads). Grid-built options are refused by setOptions (not in the .cfg anyway).
    live_ = std::make_unique<LiveOptions<LocalizationConfig, LocalizerOptions>>(
        pnh, "localization", o,
        [](ParamReader& r, const LocalizerOptions& s) { return loadLocalizerOptions(r, s); },
        [this](const LocalizerOptions& n) {
          std::lock_guard<std::mutex> lock(mutex_);
          localizer_->setOptions(n);
        });
    NODELET_INFO_STREAM("localization: global map " << map_file_ << ": " << map_.edges.size()
                                                    << " vertical edges, " << map_.walls.size()
                                                    << " walls");
    if (initial_known) {
      // The pose holds where the robot stood when the stack started (the first clock time the
      // tf timer sees): it is tied to the odometry of that time (resolveParamInitialPose), so
      // that motion before the first mature map (cameras that start late while the robot
      // drives) is not lost, and widened or refused when the odometry tf starts later.
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      cov(0, 0) = cov(1, 1) = istd_xy * istd_xy;
      cov(2, 2) = istd_yaw * istd_yaw;
      const Pose2 p0(ix, iy, iyaw);
      localizer_->setInitialPose(p0, cov);  // validates it (throws on NaN); replaced below
      param_initial_pending_ = true;
      param_initial_pose_ = p0;
      param_initial_cov_ = cov;
    }

    tf_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(tf_buffer));
    listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 2, true);
    pose_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 10);
    path_pub_ = nh.advertise<nav_msgs::Path>("path", 1, true);
    diag_pub_ = ros::NodeHandle().advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
    publishMap();

    mature_sub_.subscribe(nh, "mature_map", 10);
    filter_ = std::make_unique<tf2_ros::MessageFilter<edgeloc::MatureLocalMap>>(
        mature_sub_, *tf_, odom_frame_, 10, nh);
    filter_->registerCallback(&LocalizationNodelet::onMatureMap, this);
    filter_->registerFailureCallback([this](const edgeloc::MatureLocalMap::ConstPtr& m,
                                            tf2_ros::filter_failure_reasons::FilterFailureReason) {
      problems_.report("tf", "no tf " + odom_frame_ + " -> " + m->header.frame_id +
                                 " at the mature map's stamp: check the odometry driver");
    });
    initial_sub_ =
        ros::NodeHandle().subscribe("/initialpose", 2, &LocalizationNodelet::onInitialPose, this);
    global_srv_ = nh.advertiseService("global_localization", &LocalizationNodelet::onGlobal, this);
    save_srv_ = nh.advertiseService("save_map_changes", &LocalizationNodelet::onSaveChanges, this);
    tf_timer_ =
        nh.createTimer(ros::Duration(1.0 / tf_rate_), &LocalizationNodelet::onTfTimer, this);
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(diag_period_), &LocalizationNodelet::onDiag, this);
  }

  void publishMap() {
    const ros::Time now = ros::Time::now();
    try {
      map_pub_.publish(ros_conv::toOccupancyGrid(makeWallGrid(map_), map_frame_, now));
    } catch (const std::exception& e) {
      NODELET_ERROR_STREAM("localization: cannot convert the wall grid: " << e.what());
    }
    visualization_msgs::MarkerArray a;
    visualization_msgs::Marker edges;
    edges.header.frame_id = map_frame_;
    edges.header.stamp = now;
    edges.ns = "global_map_edges";
    edges.type = visualization_msgs::Marker::CYLINDER;
    edges.pose.orientation.w = 1.0;
    edges.type = visualization_msgs::Marker::SPHERE_LIST;
    edges.scale.x = edges.scale.y = edges.scale.z = 0.08;
    edges.color.b = 1.0;
    edges.color.g = 0.5;
    edges.color.a = 1.0;
    for (const auto& e : map_.edges) {
      geometry_msgs::Point q;
      q.x = e.p.x();
      q.y = e.p.y();
      edges.points.push_back(q);
    }
    a.markers.push_back(edges);
    visualization_msgs::Marker walls = edges;
    walls.ns = "global_map_walls";
    walls.type = visualization_msgs::Marker::LINE_LIST;
    walls.scale.x = 0.03;
    walls.color.r = walls.color.g = walls.color.b = 0.9;
    walls.points.clear();
    for (const auto& w : map_.walls) {
      geometry_msgs::Point a1, b1;
      a1.x = w.a.x();
      a1.y = w.a.y();
      b1.x = w.b.x();
      b1.y = w.b.y();
      walls.points.push_back(a1);
      walls.points.push_back(b1);
    }
    a.markers.push_back(walls);
    visualization_msgs::Marker changes = edges;
    changes.ns = "map_changes";
    changes.color.r = 1.0;
    changes.color.g = 0.2;
    changes.color.b = 0.2;
    changes.scale.x = changes.scale.y = changes.scale.z = 0.12;
    changes.points.clear();
    if (localizer_)
      for (const auto& c : localizer_->mapChanges().promoted()) {
        geometry_msgs::Point q;
        q.x = c.p.x();
        q.y = c.p.y();
        changes.points.push_back(q);
      }
    if (changes.points.empty()) changes.action = visualization_msgs::Marker::DELETE;
    a.markers.push_back(changes);
    marker_pub_.publish(a);
  }

  void onMatureMap(const edgeloc::MatureLocalMap::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = m->header.stamp.toSec();
    if (t + 1.0 < last_stamp_) onTimeJump(last_stamp_ - t, "mature map stamps");
    last_stamp_ = t;
    Pose2 odom_T_base;
    try {
      odom_T_base = ros_conv::pose2FromTransform(
          tf_->lookupTransform(odom_frame_, m->header.frame_id, m->header.stamp).transform);
    } catch (const tf2::TransformException& e) {
      problems_.report("tf", std::string("tf lookup failed: ") + e.what());
      return;
    }
    if (param_initial_pending_) {
      resolveParamInitialPose(ros::Time::now());
      if (param_initial_pending_) {
        problems_.report("initial", "waiting for the odometry tf " + odom_frame_ + " -> " +
                                        base_frame_ + " at the initial pose's time: cycle skipped");
        return;
      }
    }
    if (!std::isfinite(odom_T_base.x) || !std::isfinite(odom_T_base.y) ||
        !std::isfinite(odom_T_base.theta)) {
      problems_.report("tf", "odometry tf " + odom_frame_ + " -> " + m->header.frame_id +
                                 " is not finite: cycle skipped (check the odometry driver)");
      return;
    }
    const ros::WallTime w0 = ros::WallTime::now();
    const LocalizationResult r = localizer_->update(ros_conv::fromMsg(*m), odom_T_base);
    last_cycle_ms_ = (ros::WallTime::now() - w0).toSec() * 1e3;
    last_result_ = r;
    ++cycles_;
    if (r.state != last_state_)
      NODELET_INFO_STREAM("edgeloc: localization " << toString(last_state_) << " -> "
                                                   << toString(r.state) << ": " << r.message);
    last_state_ = r.state;
    if (!r.pose_valid) return;
    have_correction_ = true;
    map_to_odom_ = r.map_to_odom;
    last_correction_wall_ = ros::WallTime::now();
    geometry_msgs::PoseWithCovarianceStamped out;
    out.header.stamp = m->header.stamp;
    out.header.frame_id = map_frame_;
    out.pose = ros_conv::toPoseWithCovariance(r.pose, r.covariance);
    pose_pub_.publish(out);
    geometry_msgs::PoseStamped ps;
    ps.header = out.header;
    ps.pose = out.pose.pose;
    // Bounded: the last kMaxPathPoses poses (about 17 min at 10 Hz).
    ros_conv::appendBounded(&path_, ps, kMaxPathPoses);
    path_pub_.publish(path_);
    publishTf(m->header.stamp + ros::Duration(transform_tolerance_));
    if (cycles_ % 20 == 0 && !localizer_->mapChanges().promoted().empty()) publishMap();
    NODELET_DEBUG_STREAM("edgeloc: localization " << toString(r.state) << " score " << r.score);
  }

  static constexpr std::size_t kMaxPathPoses = 10000;
  void publishTf(const ros::Time& stamp) {
    // A non-finite correction never comes from the Localizer; the broadcaster refuses it too.
    broadcaster_.send(map_to_odom_, stamp, map_frame_, odom_frame_);
  }

  // The clock went back (a looped bag, a restarted simulation): odometry, tf and the old
  // correction belong to another time line. Forget them and search globally; map -> odom is not
  // broadcast again until a new pose is committed.
  void onTimeJump(double seconds, const char* seen_in) {
    NODELET_WARN_STREAM("localization: time jumped back by "
                        << seconds << " s (in the " << seen_in
                        << "; bag looped or restarted?): tf buffer cleared, map -> odom withdrawn, "
                           "searching globally");
    tf_->clear();
    localizer_->requestGlobalLocalization();
    path_.poses.clear();
    have_correction_ = false;
    last_state_ = LocalizerState::GlobalSearch;
    param_initial_pending_ = false;  // it held at a time of the old time line
    last_stamp_ = 0.0;               // seen once: by the clock or the mature maps, not both
    last_timer_time_ = ros::Time::now();
  }

  // Ties the initial pose from the parameters to the odometry at its time (the first clock
  // time seen); when the odometry tf starts later, to the first odometry, widened by the gap or
  // refused (anchorInitialPose). Waits while no odometry at or after that time is known.
  void resolveParamInitialPose(const ros::Time& now) {
    if (!param_initial_pending_) return;
    if (param_initial_time_.isZero()) {
      if (now.isZero()) return;  // sim time: no /clock yet
      param_initial_time_ = now;
    }
    geometry_msgs::TransformStamped odom;
    try {
      odom = tf_->lookupTransform(odom_frame_, base_frame_, param_initial_time_);
    } catch (const tf2::TransformException&) {
      try {
        odom = tf_->lookupTransform(odom_frame_, base_frame_, ros::Time(0));
      } catch (const tf2::TransformException&) {
        return;  // no odometry yet
      }
      if (odom.header.stamp < param_initial_time_) return;  // not yet at the pose's time
    }
    param_initial_pending_ = false;
    const InitialPoseAnchor a = anchorInitialPose(
        param_initial_pose_, param_initial_cov_, param_initial_time_.toSec(),
        ros_conv::pose2FromTransform(odom.transform), odom.header.stamp.toSec(), anchor_,
        "the initial pose from the parameters (initial_x, initial_y, initial_yaw)");
    if (!a.message.empty()) NODELET_WARN_STREAM("localization: " << a.message);
    if (a.accepted)
      localizer_->setInitialPose(a.pose, a.covariance, a.odom);
    else
      localizer_->requestGlobalLocalization();
  }

  void onTfTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    if (!last_timer_time_.isZero() && now + ros::Duration(1.0) < last_timer_time_)
      onTimeJump((last_timer_time_ - now).toSec(), "clock");
    last_timer_time_ = now;
    resolveParamInitialPose(now);
    // While lost or searching the last correction is no longer vouched for: it is not
    // re-broadcast as if valid (the diagnostics say why).
    const bool valid =
        last_state_ == LocalizerState::Tracking || last_state_ == LocalizerState::Ambiguous;
    if (have_correction_ && valid)
      publishTf(ros::Time::now() + ros::Duration(transform_tolerance_));
  }

  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!m->header.frame_id.empty() && m->header.frame_id != map_frame_) {
      NODELET_WARN_STREAM("localization: initial pose in frame '"
                          << m->header.frame_id << "' ignored: give it in '" << map_frame_ << "'");
      return;
    }
    const Pose2 pose = ros_conv::pose2FromPose(m->pose.pose);
    Eigen::Matrix3d cov = ros_conv::planarCovariance(m->pose);
    if (cov.isZero()) cov.diagonal() << 0.25 * 0.25, 0.25 * 0.25, 0.1 * 0.1;
    // Tied to the odometry of the pose's own stamp (now when the stamp is 0), or the latest
    // odometry widened by the gap (anchorInitialPose).
    const ros::Time at = m->header.stamp.isZero() ? ros::Time::now() : m->header.stamp;
    geometry_msgs::TransformStamped odom;
    bool have_odom = true;
    try {
      odom = tf_->lookupTransform(odom_frame_, base_frame_, at);
    } catch (const tf2::TransformException&) {
      try {
        odom = tf_->lookupTransform(odom_frame_, base_frame_, ros::Time(0));
        // A stamp a little ahead of the latest odometry (rviz stamps with now): the same time.
        if (odom.header.stamp < at && (at - odom.header.stamp).toSec() < 0.5)
          odom.header.stamp = at;
      } catch (const tf2::TransformException&) {
        have_odom = false;
      }
    }
    try {
      if (have_odom) {
        const InitialPoseAnchor a = anchorInitialPose(
            pose, cov, at.toSec(), ros_conv::pose2FromTransform(odom.transform),
            odom.header.stamp.toSec(), anchor_, "the initial pose on /initialpose");
        if (!a.accepted) {
          NODELET_WARN_STREAM("localization: " << a.message
                                               << " (check the /initialpose publisher)");
          return;
        }
        if (!a.message.empty()) NODELET_WARN_STREAM("localization: " << a.message);
        localizer_->setInitialPose(a.pose, a.covariance, a.odom);
      } else {
        localizer_->setInitialPose(pose, cov);  // no odometry yet: held until it comes
      }
    } catch (const std::invalid_argument& e) {
      NODELET_WARN_STREAM("localization: initial pose refused: "
                          << e.what() << " (check the /initialpose publisher)");
      return;
    }
    param_initial_pending_ = false;  // the newer pose wins
    NODELET_INFO("localization: initial pose (%.2f, %.2f, %.1f deg) set", pose.x, pose.y,
                 rad2deg(pose.theta));
  }

  bool onGlobal(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    std::lock_guard<std::mutex> lock(mutex_);
    localizer_->requestGlobalLocalization();
    NODELET_INFO("localization: global localization requested");
    return true;
  }

  bool onSaveChanges(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    namespace fs = std::filesystem;
    const fs::path orig(map_file_);
    fs::path out;
    for (int i = 0; i < 1000; ++i) {
      out = orig.parent_path() / (orig.stem().string() + "_changes" +
                                  (i ? "_" + std::to_string(i) : std::string()) + ".yaml");
      if (!fs::exists(out)) break;
    }
    try {
      saveGlobalMapYaml(out.string(), localizer_->withChanges());
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
      return true;
    }
    res.success = true;
    res.message = "wrote " + out.string() + " with " +
                  std::to_string(localizer_->mapChanges().promoted().size()) + " new edges";
    NODELET_INFO_STREAM("localization: " << res.message);
    return true;
  }

  void onDiag(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "edgeloc: localization";
    s.hardware_id = map_file_;
    const double since =
        have_correction_ ? (ros::WallTime::now() - last_correction_wall_).toSec() : -1;
    switch (last_state_) {
      case LocalizerState::Tracking:
        s.level = since >= 0 && since < 5.0 ? diagnostic_msgs::DiagnosticStatus::OK
                                            : diagnostic_msgs::DiagnosticStatus::WARN;
        s.message = since < 5.0 ? "tracking" : "tracking, but no correction for a while";
        break;
      case LocalizerState::Ambiguous: {
        s.level = diagnostic_msgs::DiagnosticStatus::WARN;
        std::ostringstream os;
        os << "ambiguous: a rival place " << last_result_.rival_distance
           << " m away is plausible (posterior " << last_result_.rival_posterior
           << "); the published covariance covers it";
        s.message = os.str();
        break;
      }
      case LocalizerState::Lost:
        s.level = diagnostic_msgs::DiagnosticStatus::ERROR;
        s.message = "lost: no pose published, map -> odom not broadcast while searching";
        break;
      case LocalizerState::GlobalSearch:
        s.level = diagnostic_msgs::DiagnosticStatus::WARN;
        s.message = "global search: no pose published yet, map -> odom not broadcast";
        break;
      default:
        s.level = diagnostic_msgs::DiagnosticStatus::WARN;
        s.message = cycles_ ? "waiting for an initial pose" : "waiting for mature local maps";
    }
    auto kv = [&](const std::string& k, const std::string& v) {
      diagnostic_msgs::KeyValue x;
      x.key = k;
      x.value = v;
      s.values.push_back(x);
    };
    const auto& d = localizer_->diagnostics();
    kv("score", std::to_string(last_result_.score));
    kv("peak_sharpness", std::to_string(last_result_.peak_sharpness));
    kv("ambiguous", last_result_.ambiguous ? "true" : "false");
    kv("time_since_correction_s", std::to_string(since));
    kv("cycle_ms", std::to_string(last_cycle_ms_));
    kv("mature_maps_per_s", std::to_string((cycles_ - diag_cycles_) / diag_period_));
    kv("cycles", std::to_string(d.cycles));
    kv("lost_events", std::to_string(d.lost_events));
    kv("global_searches", std::to_string(d.global_searches));
    kv("heading_only", std::to_string(d.heading_only));
    kv("outliers", std::to_string(d.outliers));
    kv("kidnaps", std::to_string(d.kidnaps));
    kv("headings_refused", std::to_string(d.headings_refused));
    kv("hypotheses", std::to_string(last_result_.hypotheses));
    kv("posterior", std::to_string(last_result_.posterior));
    kv("rival_posterior", std::to_string(last_result_.rival_posterior));
    kv("rival_distance_m", std::to_string(last_result_.rival_distance));
    kv("odometry_scale", std::to_string(last_result_.odometry_scale));
    kv("heading_offset_deg", std::to_string(rad2deg(last_result_.heading_offset)));
    kv("ambiguous_cycles", std::to_string(d.ambiguous_cycles));
    kv("places_added", std::to_string(d.places_added));
    kv("impossible_places", std::to_string(d.impossible));
    kv("innovation", std::to_string(last_result_.innovation));
    kv("frames_skipped", std::to_string(problems_.total()));
    kv("last_message", last_result_.message);
    diag_cycles_ = cycles_;
    a.status.push_back(s);
    diag_pub_.publish(a);
  }

  std::mutex mutex_;
  std::string map_file_, map_frame_ = "map", odom_frame_ = "odom", base_frame_ = "base_link";
  double transform_tolerance_ = 0.1, tf_rate_ = 20.0, diag_period_ = 1.0;
  GlobalMap map_;
  std::unique_ptr<Localizer> localizer_;
  std::unique_ptr<LiveOptions<LocalizationConfig, LocalizerOptions>> live_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  MapOdomBroadcaster broadcaster_;
  message_filters::Subscriber<edgeloc::MatureLocalMap> mature_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<edgeloc::MatureLocalMap>> filter_;
  ros::Subscriber initial_sub_;
  ros::ServiceServer global_srv_, save_srv_;
  ros::Publisher map_pub_, marker_pub_, pose_pub_, path_pub_, diag_pub_;
  ros::Timer tf_timer_;
  ros::WallTimer diag_timer_;
  nav_msgs::Path path_;
  bool have_correction_ = false;
  // The initial pose from parameters, tied to the odometry of the first clock time seen.
  bool param_initial_pending_ = false;
  ros::Time param_initial_time_, last_timer_time_;
  InitialPoseAnchorOptions anchor_;
  Pose2 param_initial_pose_;
  Eigen::Matrix3d param_initial_cov_ = Eigen::Matrix3d::Identity();
  Pose2 map_to_odom_;
  ros::WallTime last_correction_wall_;
  LocalizationResult last_result_;
  LocalizerState last_state_ = LocalizerState::WaitingForInitialPose;
  double last_stamp_ = 0.0, last_cycle_ms_ = 0.0;
  unsigned long cycles_ = 0, diag_cycles_ = 0;
  ProblemCounter problems_;
};

}  // namespace edgeloc

#include <pluginlib/class_list_macros.hpp>
PLUGINLIB_EXPORT_CLASS(edgeloc::LocalizationNodelet, nodelet::Nodelet)

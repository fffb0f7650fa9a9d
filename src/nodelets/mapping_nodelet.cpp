// Mapping: a thin shell around one edgeloc::Mapper (issue 16, docs/mapping.md), the live
// version of build_map. The plan's walls (~walls_file) and the known start (~initial_x, _y,
// _yaw, tied to the odometry at the first local map) are given; each local edge map waits in a
// tf2 message filter until odom -> base_link is known at its stamp and goes to the Mapper with
// the vanishing-point heading of the same stereo pair. At each keyframe the keyframe path and
// map -> odom (the newest keyframe pose times the inverse odometry, republished on a timer) are
// published; every ~publish_every keyframes the whole problem is solved (Mapper::finish) and the
// learned edges are published for rviz. The service ~save_map (std_srvs/Trigger) solves and
// writes the plan's walls with the learned edges to ~map_out.
#include <edgeloc/HeadingObservation.h>
#include <edgeloc/LocalEdgeMap.h>
#include <message_filters/subscriber.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "edgeloc/core/map_source.h"
#include "edgeloc/core/mapper.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/map_odom_broadcaster.h"
#include "edgeloc/ros/msg_conversions.h"
#include "edgeloc/ros/options.h"
#include "edgeloc/ros/param_reader.h"
#include "edgeloc/ros/problem_counter.h"

namespace edgeloc {

class MappingNodelet : public nodelet::Nodelet {
 public:
  MappingNodelet() : problems_("mapping") {}

 private:
  void onInit() override {
    initOrDie(getName(), [this] { init(); });
  }

  void init() {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    ParamReader p(pnh, "mapping");
    options_ = loadMapperOptions(p);
    p.get("walls_file", walls_file_);
    p.get("map_out", map_out_);
    p.get("map_frame", map_frame_);
    p.get("odom_frame", odom_frame_);
    p.get("base_frame", base_frame_);
    for (const char* k : {"initial_x", "initial_y", "initial_yaw"})
      if (!pnh.hasParam(k))
        throw std::invalid_argument(
            std::string("~") + k +
            " is required: the mapping run starts from a known pose (~initial_x, ~initial_y [m], "
            "~initial_yaw [rad] in the plan's frame; the plan alone cannot tell where the robot "
            "is)");
    double ix = 0, iy = 0, iyaw = 0, istd_xy = 0.01, istd_yaw = 0.003;
    p.get("initial_x", ix);
    p.get("initial_y", iy);
    p.get("initial_yaw", iyaw);
    p.get("initial_std_xy", istd_xy);
    p.get("initial_std_yaw", istd_yaw);
    p.get("publish_every", publish_every_);
    p.get("transform_tolerance", transform_tolerance_);
    p.get("tf_publish_rate", tf_rate_);
    p.get("watchdog_period", watchdog_period_);
    double tf_buffer = 30.0;
    p.get("tf_buffer_duration", tf_buffer);
    // The wall model of the localizer's observation model: localization.yaml under ~model
    // (mapping.yaml and localization.yaml share key names, so they cannot share a namespace).
    p.allow("model");
    if (walls_file_.empty())
      throw std::invalid_argument(
          "~walls_file is required: the building's walls, a map.yaml (plan_to_map's output; its "
          "edges are ignored) or a world.yaml");
    if (!(istd_xy > 0 && std::isfinite(istd_xy)) || !(istd_yaw > 0 && std::isfinite(istd_yaw)))
      throw std::invalid_argument("~initial_std_xy and ~initial_std_yaw must be > 0 [m, rad]");
    if (!(tf_rate_ > 0)) throw std::invalid_argument("~tf_publish_rate must be > 0 [Hz]");
    if (!(transform_tolerance_ >= 0))
      throw std::invalid_argument("~transform_tolerance must be >= 0 [s]");
    if (!(watchdog_period_ > 0)) throw std::invalid_argument("~watchdog_period must be > 0 [s]");
    p.finish();
    ParamReader pm(ros::NodeHandle(pnh, "model"), "mapping/model");
    const LocalizerOptions lo = loadLocalizerOptions(pm);
    allowRosKeys(pm);
    pm.finish();
    model_ = lo.model;

    if (map_out_.empty()) map_out_ = defaultMapOut();
    {
      namespace fs = std::filesystem;
      std::error_code ec;
      if (fs::equivalent(fs::path(map_out_), fs::path(walls_file_), ec))
        throw std::invalid_argument("~map_out " + map_out_ +
                                    " is the plan itself (~walls_file): give another file");
    }
    // Throws a message naming the file and key.
    plan_ = loadMapSource(walls_file_, lo.score.max_building_size);
    if (plan_.walls.empty())
      throw std::invalid_argument(walls_file_ +
                                  ": no walls (the mapping run needs the building's walls: make "
                                  "them with plan_to_map from a floor plan)");
    const std::string start_problem = Mapper::startProblem(plan_, Pose2(ix, iy, iyaw));
    if (!start_problem.empty())
      throw std::invalid_argument("the start (~initial_x, ~initial_y, ~initial_yaw) " +
                                  start_problem);
    start_pose_ = Pose2(ix, iy, iyaw);
    start_cov_ =
        Eigen::Vector3d(istd_xy * istd_xy, istd_xy * istd_xy, istd_yaw * istd_yaw).asDiagonal();
    mapper_ = std::make_unique<Mapper>(plan_, options_, model_);
    NODELET_INFO_STREAM("mapping: plan " << walls_file_ << ": " << plan_.walls.size()
                                         << " walls; start (" << ix << ", " << iy << ", " << iyaw
                                         << " rad); ~save_map writes " << map_out_);

    tf_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(tf_buffer));
    listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
    markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("learned_edges", 2, true);
    path_pub_ = pnh.advertise<nav_msgs::Path>("path", 1, true);
    heading_sub_ = nh.subscribe("heading", 50, &MappingNodelet::onHeading, this);
    local_sub_.subscribe(nh, "local_map", 20);
    local_sub_.registerCallback(boost::function<void(const edgeloc::LocalEdgeMap::ConstPtr&)>(
        [this](const edgeloc::LocalEdgeMap::ConstPtr&) {
          std::lock_guard<std::mutex> lock(mutex_);
          ++local_received_;
        }));
    filter_ = std::make_unique<tf2_ros::MessageFilter<edgeloc::LocalEdgeMap>>(local_sub_, *tf_,
                                                                              odom_frame_, 20, nh);
    filter_->registerCallback(&MappingNodelet::onLocalMap, this);
    filter_->registerFailureCallback([this](const edgeloc::LocalEdgeMap::ConstPtr& m,
                                            tf2_ros::filter_failure_reasons::FilterFailureReason) {
      std::lock_guard<std::mutex> lock(mutex_);
      problems_.report("tf", "no tf " + odom_frame_ + " -> " + m->header.frame_id +
                                 " at the local map's stamp: check that the odometry driver "
                                 "publishes tf and that clocks agree (use_sim_time on replay)");
    });
    save_srv_ = pnh.advertiseService("save_map", &MappingNodelet::onSave, this);
    tf_timer_ = nh.createTimer(ros::Duration(1.0 / tf_rate_), &MappingNodelet::onTfTimer, this);
    watchdog_ =
        nh.createWallTimer(ros::WallDuration(watchdog_period_), &MappingNodelet::onWatchdog, this);
    publishMarkers(ros::Time::now());  // the walls, before the first keyframe
  }

  /// $ROS_HOME/edgeloc_learned_map.yaml, ROS_HOME defaulting to ~/.ros (as roslaunch's logs).
  static std::string defaultMapOut() {
    const char* rh = std::getenv("ROS_HOME");
    const char* home = std::getenv("HOME");
    std::string dir = rh && *rh ? rh : (home && *home ? std::string(home) + "/.ros" : ".");
    return dir + "/edgeloc_learned_map.yaml";
  }

  void onHeading(const edgeloc::HeadingObservation::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const HeadingObs h = ros_conv::fromMsg(*m);
    headings_[h.stamp] = h;
    // Paired with the local map of the same stereo pair (the same stamp); a few seconds kept.
    while (headings_.size() > 200) headings_.erase(headings_.begin());
  }

  void onLocalMap(const edgeloc::LocalEdgeMap::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = m->header.stamp.toSec();
    if (t + 1.0 < last_stamp_) {
      resetRun(last_stamp_ - t);
      return;
    }
    Pose2 odom;
    try {
      odom = ros_conv::pose2FromTransform(
          tf_->lookupTransform(odom_frame_, m->header.frame_id, m->header.stamp).transform);
    } catch (const tf2::TransformException& e) {
      problems_.report("tf", std::string("tf lookup failed: ") + e.what());
      return;
    }
    if (!std::isfinite(odom.x) || !std::isfinite(odom.y) || !std::isfinite(odom.theta)) {
      problems_.report("tf", "odometry tf " + odom_frame_ + " -> " + m->header.frame_id +
                                 " is not finite: local map skipped (check the odometry driver)");
      return;
    }
    const LocalMap local = ros_conv::fromMsg(*m);
    HeadingObs h;
    auto it = headings_.lower_bound(local.stamp - 1e-6);
    if (it != headings_.end() && std::abs(it->first - local.stamp) < 1e-6) h = it->second;
    bool keyframe = false;
    try {
      if (!started_) {
        // The start pose holds at the first local map: tied to the odometry of its stamp.
        mapper_->setStart(start_pose_, start_cov_, odom);
        started_ = true;
        NODELET_INFO("mapping: started at t = %.3f s, odometry (%.3f, %.3f, %.3f)", t, odom.x,
                     odom.y, odom.theta);
      }
      keyframe = mapper_->addLocalMap(local, odom, h);
    } catch (const std::invalid_argument& e) {
      problems_.report("order", std::string("local map refused: ") + e.what());
      return;
    }
    last_stamp_ = t;
    if (!keyframe) return;
    keyframe_odom_ = odom;
    have_keyframe_ = true;
    const std::size_t k = mapper_->stats().keyframes;
    // For rviz only, so only while someone listens (the latched topic keeps the last one).
    if (publish_every_ > 0 && k % publish_every_ == 0 && markers_pub_.getNumSubscribers() > 0)
      solveAndPublishEdges(m->header.stamp);
    publishPath(m->header.stamp);
    publishTf(m->header.stamp + ros::Duration(transform_tolerance_));
  }

  // The clock went back (a looped or restarted bag): the run so far belongs to another time
  // line; it is discarded and a new one starts from the initial pose at the next local map.
  void resetRun(double seconds) {
    const auto& st = mapper_->stats();
    NODELET_ERROR_STREAM("mapping: time jumped back by "
                         << seconds << " s (bag looped or restarted?): the run so far ("
                         << st.keyframes << " keyframes, " << st.accepted
                         << " edges at the last solve) is discarded, not saved; a new run starts "
                            "from the initial pose at the next local map (call ~save_map before "
                            "restarting a bag to keep a run)");
    mapper_ = std::make_unique<Mapper>(plan_, options_, model_);
    tf_->clear();
    headings_.clear();
    started_ = false;
    have_keyframe_ = false;
    last_stamp_ = 0.0;
    const ros::Time now = ros::Time::now();
    publishPath(now);
    publishMarkers(now);
  }

  // Mapper::finish: the whole problem solved, the acceptance rules applied (edges() is only
  // filled by it; calling it during the run keeps the result, mapper_test). It grows with the
  // run: 40 ms at 100 keyframes, 380 ms at 1000 (docs/mapping.md, "Live mapping").
  void solveAndPublishEdges(const ros::Time& stamp) {
    const ros::WallTime w0 = ros::WallTime::now();
    mapper_->finish();
    last_finish_ms_ = (ros::WallTime::now() - w0).toSec() * 1e3;
    const auto& st = mapper_->stats();
    NODELET_DEBUG_STREAM("mapping: solved " << st.keyframes << " keyframes in " << last_finish_ms_
                                            << " ms: " << st.accepted << " edges, " << st.candidates
                                            << " candidates");
    publishMarkers(stamp);
  }

  void publishPath(const ros::Time& stamp) {
    nav_msgs::Path path;
    path.header.frame_id = map_frame_;
    path.header.stamp = stamp;
    for (const auto& kp : mapper_->path()) {
      geometry_msgs::PoseStamped ps;
      ps.header.frame_id = map_frame_;
      ps.header.stamp = ros::Time(kp.first);
      ps.pose = ros_conv::toPose(kp.second);
      path.poses.push_back(ps);
    }
    path_pub_.publish(path);
  }

  void publishMarkers(const ros::Time& stamp) {
    visualization_msgs::MarkerArray a;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    a.markers.push_back(clear);
    visualization_msgs::Marker base;
    base.header.frame_id = map_frame_;
    base.header.stamp = stamp;
    base.pose.orientation.w = 1.0;
    base.color.a = 1.0;
    auto point = [](const Eigen::Vector2d& v, double z = 0.0) {
      geometry_msgs::Point q;
      q.x = v.x();
      q.y = v.y();
      q.z = z;
      return q;
    };
    visualization_msgs::Marker walls = base;
    walls.ns = "walls";
    walls.type = visualization_msgs::Marker::LINE_LIST;
    walls.scale.x = 0.03;
    walls.color.r = walls.color.g = walls.color.b = 0.9;
    for (const auto& w : plan_.walls) {
      walls.points.push_back(point(w.a));
      walls.points.push_back(point(w.b));
    }
    if (!walls.points.empty()) a.markers.push_back(walls);
    visualization_msgs::Marker accepted = base;
    accepted.ns = "learned_edges";
    accepted.type = visualization_msgs::Marker::SPHERE_LIST;
    accepted.scale.x = accepted.scale.y = accepted.scale.z = 0.08;
    accepted.color.r = 1.0;
    accepted.color.g = 0.3;
    visualization_msgs::Marker candidates = accepted;
    candidates.ns = "candidates";
    candidates.scale.x = candidates.scale.y = candidates.scale.z = 0.05;
    candidates.color.r = candidates.color.g = candidates.color.b = 0.6;
    candidates.color.a = 0.8;
    int id = 0;
    for (const LearnedEdge& e : mapper_->edges()) {
      if (!e.p.allFinite()) continue;
      if (!e.accepted) {
        candidates.points.push_back(point(e.p));
        continue;
      }
      accepted.points.push_back(point(e.p));
      // Its 3-sigma ellipse: a flat cylinder along the covariance's axes (at least 1 cm wide).
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(e.cov);
      if (es.info() != Eigen::Success) continue;
      const Eigen::Vector2d sd = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
      const Eigen::Vector2d ax = es.eigenvectors().col(1);
      const double yaw = std::atan2(ax.y(), ax.x());
      visualization_msgs::Marker ell = base;
      ell.ns = "learned_edges_3sigma";
      ell.id = id++;
      ell.type = visualization_msgs::Marker::CYLINDER;
      ell.pose.position = point(e.p, 0.005);
      ell.pose.orientation.z = std::sin(yaw / 2);
      ell.pose.orientation.w = std::cos(yaw / 2);
      ell.scale.x = std::max(0.01, 6.0 * sd[1]);
      ell.scale.y = std::max(0.01, 6.0 * sd[0]);
      ell.scale.z = 0.01;
      ell.color.r = 1.0;
      ell.color.g = 0.6;
      ell.color.a = 0.5;
      a.markers.push_back(ell);
    }
    if (!accepted.points.empty()) a.markers.push_back(accepted);
    if (!candidates.points.empty()) a.markers.push_back(candidates);
    markers_pub_.publish(a);
  }

  // map -> odom = newest keyframe pose * (its odometry)^-1: map -> base_link follows odometry
  // between keyframes, as the Localization nodelet's correction does.
  void publishTf(const ros::Time& stamp) {
    if (!have_keyframe_) return;
    broadcaster_.send(mapper_->pose() * keyframe_odom_.inverse(), stamp, map_frame_, odom_frame_);
  }

  void onTfTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    publishTf(ros::Time::now() + ros::Duration(transform_tolerance_));
  }

  void onWatchdog(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const unsigned long maps = local_received_ - last_local_received_;
    last_local_received_ = local_received_;
    std::string missing;
    if (maps == 0)
      missing += "\n  - local maps: none on " + local_sub_.getTopic() + " for " +
                 std::to_string(static_cast<int>(std::lround(watchdog_period_))) +
                 " s (edge_stereo needs both cameras' image_rect and camera_info)";
    if (!tf_->canTransform(odom_frame_, base_frame_, ros::Time(0)))
      missing += "\n  - odometry: no tf " + odom_frame_ + " -> " + base_frame_ +
                 " (the odometry driver's tf; use_sim_time on a bag replay)";
    if (!missing.empty() && !started_) ROS_WARN_STREAM("mapping: waiting for inputs:" << missing);
  }

  bool onSave(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    res.success = false;
    const auto& st = mapper_->stats();
    if (!started_ || st.keyframes == 0) {
      res.message =
          "nothing learned yet: no keyframe (no local map with odometry arrived: are local maps "
          "on " +
          local_sub_.getTopic() + " and tf " + odom_frame_ + " -> " + base_frame_ +
          " there?); nothing written";
      NODELET_WARN_STREAM("mapping: save_map: " << res.message);
      return true;
    }
    const ros::Time now = ros::Time::now();
    solveAndPublishEdges(now);
    publishPath(now);
    if (st.accepted == 0) {
      res.message = "nothing learned yet: no edge passed the acceptance rules (" +
                    std::to_string(st.keyframes) + " keyframes, " + std::to_string(st.candidates) +
                    " candidates seen twice or more: drive on past the building's vertical "
                    "edges, each seen from min_baseline apart); nothing written";
      NODELET_WARN_STREAM("mapping: save_map: " << res.message);
      return true;
    }
    GlobalMap out = mapper_->map();
    out.name = plan_.name;
    namespace fs = std::filesystem;
    const fs::path target(map_out_);
    const fs::path tmp = target.string() + ".tmp";
    try {
      if (target.has_parent_path()) fs::create_directories(target.parent_path());
      saveGlobalMapYaml(tmp.string(), out);
      fs::rename(tmp, target);  // never a half-written map at map_out
    } catch (const std::exception& e) {
      std::error_code ec;
      fs::remove(tmp, ec);
      res.message = std::string("cannot write the map: ") + e.what();
      NODELET_ERROR_STREAM("mapping: save_map: " << res.message << " (check ~map_out)");
      return true;
    }
    res.success = true;
    res.message = "wrote " + map_out_ + " with " + std::to_string(st.accepted) + " edges (" +
                  std::to_string(st.candidates) + " candidates, " +
                  std::to_string(out.walls.size()) + " walls, " + std::to_string(st.keyframes) +
                  " keyframes)";
    NODELET_INFO_STREAM("mapping: " << res.message << "; solved in " << last_finish_ms_ << " ms");
    return true;
  }

  std::mutex mutex_;
  std::string walls_file_, map_out_, map_frame_ = "map", odom_frame_ = "odom",
                                     base_frame_ = "base_link";
  MapperOptions options_;
  ObservationModelOptions model_;
  GlobalMap plan_;
  std::unique_ptr<Mapper> mapper_;
  Pose2 start_pose_, keyframe_odom_;
  Eigen::Matrix3d start_cov_ = Eigen::Matrix3d::Identity();
  bool started_ = false, have_keyframe_ = false;
  std::map<double, HeadingObs> headings_;
  unsigned publish_every_ = 10;
  double transform_tolerance_ = 0.1, tf_rate_ = 20.0, watchdog_period_ = 5.0;
  double last_stamp_ = 0.0, last_finish_ms_ = 0.0;
  unsigned long local_received_ = 0, last_local_received_ = 0;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  MapOdomBroadcaster broadcaster_;
  message_filters::Subscriber<edgeloc::LocalEdgeMap> local_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<edgeloc::LocalEdgeMap>> filter_;
  ros::Subscriber heading_sub_;
  ros::Publisher markers_pub_, path_pub_;
  ros::ServiceServer save_srv_;
  ros::Timer tf_timer_;
  ros::WallTimer watchdog_;
  ProblemCounter problems_;
};

}  // namespace edgeloc

#include <pluginlib/class_list_macros.hpp>
PLUGINLIB_EXPORT_CLASS(edgeloc::MappingNodelet, nodelet::Nodelet)

// MapFusion: a thin shell around edgeloc::MapFuser. Local edge maps wait in a tf2 message filter
// until odom -> base_link is known at their stamp; each one is fused into the mature local map,
// which is published (and, for rviz, its score grid when someone listens).
#include <edgeloc/HeadingObservation.h>
#include <edgeloc/LocalEdgeMap.h>
#include <edgeloc/MapFusionConfig.h>
#include <edgeloc/MatureLocalMap.h>
#include <message_filters/subscriber.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "edgeloc/core/fusion.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/float_grid_msgs.h"
#include "edgeloc/ros/live_tuning.h"
#include "edgeloc/ros/msg_conversions.h"
#include "edgeloc/ros/options.h"
#include "edgeloc/ros/param_reader.h"
#include "edgeloc/ros/problem_counter.h"

namespace edgeloc {

class MapFusionNodelet : public nodelet::Nodelet {
 public:
  MapFusionNodelet() : problems_("map_fusion") {}

 private:
  void onInit() override {
    initOrDie(getName(), [this] { init(); });
  }

  void init() {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    ParamReader p(pnh, "map_fusion");
    const MapFuserOptions o = loadMapFuserOptions(p);
    p.get("odom_frame", odom_frame_);
    p.get("base_frame", base_frame_);
    p.get("min_maps_to_publish", min_maps_);
    p.get("grid_resolution", grid_opt_.resolution);
    double tf_buffer = 30.0;
    p.get("tf_buffer_duration", tf_buffer);
    p.get("camera_frame", camera_frame_);
    p.get("watchdog_period", watchdog_period_);
    if (!(watchdog_period_ > 0.0)) throw std::invalid_argument("~watchdog_period must be > 0 [s]");
    p.finish();
    fuser_ = std::make_unique<MapFuser>(o);
    // Live tuning (cfg/MapFusion.cfg): for the next local map, the maps held kept.
    live_ = std::make_unique<LiveOptions<MapFusionConfig, MapFuserOptions>>(
        pnh, "map_fusion", o,
        [](ParamReader& r, const MapFuserOptions& s) { return loadMapFuserOptions(r, s); },
        [this](const MapFuserOptions& n) { fuser_->setOptions(n); });

    tf_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(tf_buffer));
    listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
    mature_pub_ = nh.advertise<edgeloc::MatureLocalMap>("mature_map", 5);
    grid_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("mature_map_grid", 1);
    heading_sub_ = nh.subscribe("heading", 20, &MapFusionNodelet::onHeading, this);
    local_sub_.subscribe(nh, "local_map", 20);
    filter_ = std::make_unique<tf2_ros::MessageFilter<edgeloc::LocalEdgeMap>>(local_sub_, *tf_,
                                                                              odom_frame_, 20, nh);
    filter_->registerCallback(&MapFusionNodelet::onLocalMap, this);
    local_sub_.registerCallback(boost::function<void(const edgeloc::LocalEdgeMap::ConstPtr&)>(
        [this](const edgeloc::LocalEdgeMap::ConstPtr&) { ++local_received_; }));
    watchdog_ = nh.createWallTimer(ros::WallDuration(watchdog_period_),
                                   &MapFusionNodelet::onWatchdog, this);
    filter_->registerFailureCallback([this](const edgeloc::LocalEdgeMap::ConstPtr& m,
                                            tf2_ros::filter_failure_reasons::FilterFailureReason) {
      problems_.report("tf", "no tf " + odom_frame_ + " -> " + m->header.frame_id +
                                 " at the local map's stamp: check that the odometry driver "
                                 "publishes tf and that clocks agree (use_sim_time on replay)");
    });
  }

  // Says which input is missing while the robot (or the bag) is not there: odometry tf, the
  // pan-tilt chain to the camera, or the local maps (cameras) themselves.
  void onWatchdog(const ros::WallTimerEvent&) {
    const unsigned long maps = local_received_ - last_local_received_;
    last_local_received_ = local_received_;
    std::string missing;
    if (!tf_->canTransform(odom_frame_, base_frame_, ros::Time(0)))
      missing += "\n  - odometry: no tf " + odom_frame_ + " -> " + base_frame_ +
                 " (on the B21: is the rflex b21 node running and publishing /b21/odom and its "
                 "tf? elsewhere: the odometry driver's tf)";
    if (!camera_frame_.empty() && !tf_->canTransform(base_frame_, camera_frame_, ros::Time(0)))
      missing += "\n  - pan-tilt / camera chain: no tf " + base_frame_ + " -> " + camera_frame_ +
                 " (robot_state_publisher needs the pan-tilt joint states: is the ptu46 node "
                 "publishing /ptu/state? is the URDF loaded?)";
    if (maps == 0)
      missing += "\n  - local maps: none on " + local_sub_.getTopic() + " for " +
                 std::to_string(static_cast<int>(std::lround(watchdog_period_))) +
                 " s (edge_stereo needs both cameras' image_rect and camera_info)";
    if (!missing.empty()) ROS_WARN_STREAM("map_fusion: waiting for inputs:" << missing);
  }

  void onHeading(const edgeloc::HeadingObservation::ConstPtr& m) {
    fuser_->addHeading(ros_conv::fromMsg(*m));
  }

  void onLocalMap(const edgeloc::LocalEdgeMap::ConstPtr& m) {
    const double t = m->header.stamp.toSec();
    if (t + 1.0 < last_stamp_) {
      ROS_WARN_STREAM("map_fusion: time jumped back by " << last_stamp_ - t
                                                         << " s (bag restarted?): fusion reset");
      fuser_->reset();
      tf_->clear();
      last_stamp_ = t;
      return;
    }
    geometry_msgs::TransformStamped ts;
    try {
      ts = tf_->lookupTransform(odom_frame_, m->header.frame_id, m->header.stamp);
    } catch (const tf2::TransformException& e) {
      problems_.report("tf", std::string("tf lookup failed: ") + e.what());
      return;
    }
    // The local map may be in any frame rigidly attached to the base; fusion works in base_frame.
    const Pose2 odom_T_frame = ros_conv::pose2FromTransform(ts.transform);
    try {
      fuser_->addLocalMap(ros_conv::fromMsg(*m), odom_T_frame);
    } catch (const std::invalid_argument& e) {
      problems_.report("order", std::string("local map refused: ") + e.what());
      return;
    }
    last_stamp_ = t;
    if (fuser_->mapsHeld() < min_maps_) return;
    const MatureMap mature = fuser_->mature();
    mature_pub_.publish(ros_conv::toMsg(mature, m->header.frame_id));
    if (grid_pub_.getNumSubscribers() > 0)
      grid_pub_.publish(ros_conv::toOccupancyGrid(fuser_->scoreGrid(grid_opt_), grid_opt_.max_score,
                                                  m->header.frame_id, m->header.stamp));
  }

  std::unique_ptr<MapFuser> fuser_;
  std::unique_ptr<LiveOptions<MapFusionConfig, MapFuserOptions>> live_;
  ScoreGridOptions grid_opt_;
  std::string odom_frame_ = "odom", base_frame_ = "base_link",
              camera_frame_ = "left_camera_optical_frame";
  double watchdog_period_ = 5.0;
  unsigned long local_received_ = 0, last_local_received_ = 0;
  ros::WallTimer watchdog_;
  unsigned min_maps_ = 1;
  double last_stamp_ = 0.0;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  message_filters::Subscriber<edgeloc::LocalEdgeMap> local_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<edgeloc::LocalEdgeMap>> filter_;
  ros::Subscriber heading_sub_;
  ros::Publisher mature_pub_, grid_pub_;
  ProblemCounter problems_;
};

}  // namespace edgeloc

#include <pluginlib/class_list_macros.hpp>
PLUGINLIB_EXPORT_CLASS(edgeloc::MapFusionNodelet, nodelet::Nodelet)

// EdgeStereo: a thin shell around edgeloc::EdgeStereoProcessor. Rectified left/right images and
// camera_info are synchronised (ApproximateTime), checked at the seam (image_input.h), the left
// camera's pose in base_link is looked up in tf at the image stamp (the head moves with the
// pan-tilt unit), and the heading observation, the local edge map, a debug image and markers
// are published. Subscribes only while someone listens to an output (lazy, as
// stereo_image_proc); bad frames are counted, reported (throttled) and skipped.
#include <cv_bridge/cv_bridge.h>
#include <edgeloc/EdgeStereoConfig.h>
#include <edgeloc/HeadingObservation.h>
#include <edgeloc/LocalEdgeMap.h>
#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <memory>
#include <mutex>

#include "edgeloc/core/edge_stereo.h"
#include "edgeloc/core/perception_output.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/image_input.h"
#include "edgeloc/ros/live_tuning.h"
#include "edgeloc/ros/msg_conversions.h"
#include "edgeloc/ros/options.h"
#include "edgeloc/ros/param_reader.h"
#include "edgeloc/ros/problem_counter.h"

namespace edgeloc {

class EdgeStereoNodelet : public nodelet::Nodelet {
 public:
  EdgeStereoNodelet() : problems_("edge_stereo") {}

 private:
  using Image = sensor_msgs::Image;
  using Info = sensor_msgs::CameraInfo;
  using Policy = message_filters::sync_policies::ApproximateTime<Image, Info, Image, Info>;

  void onInit() override {
    initOrDie(getName(), [this] { init(); });
  }

  void init() {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    ParamReader p(pnh, "edge_stereo");
    const EdgeStereoOptions o = loadEdgeStereoOptions(p);
    p.get("base_frame", base_frame_);
    p.get("queue_size", queue_size_);
    p.get("approximate_sync_slop", slop_);
    p.get("tf_timeout", tf_timeout_);
    p.get("watchdog_period", watchdog_period_);
    if (queue_size_ < 1) throw std::invalid_argument("~queue_size must be >= 1");
    if (!(slop_ >= 0.0)) throw std::invalid_argument("~approximate_sync_slop must be >= 0 [s]");
    p.finish();
    processor_ = std::make_unique<EdgeStereoProcessor>(o);
    // Live tuning (cfg/EdgeStereo.cfg): a new processor for the next pair, in this nodelet's
    // callback queue (never during onFrame).
    live_ = std::make_unique<LiveOptions<EdgeStereoConfig, EdgeStereoOptions>>(
        pnh, "edge_stereo", o,
        [](ParamReader& r, const EdgeStereoOptions& s) { return loadEdgeStereoOptions(r, s); },
        [this](const EdgeStereoOptions& n) {
          processor_ = std::make_unique<EdgeStereoProcessor>(n);
        });

    tf_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
    listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
    it_ = std::make_unique<image_transport::ImageTransport>(nh);

    ros::SubscriberStatusCallback connect = boost::bind(&EdgeStereoNodelet::connectCb, this);
    image_transport::SubscriberStatusCallback iconnect =
        boost::bind(&EdgeStereoNodelet::connectCb, this);
    std::lock_guard<std::mutex> lock(connect_mutex_);
    heading_pub_ = nh.advertise<edgeloc::HeadingObservation>("heading", 10, connect, connect);
    local_pub_ = nh.advertise<edgeloc::LocalEdgeMap>("local_map", 10, connect, connect);
    marker_pub_ =
        nh.advertise<visualization_msgs::MarkerArray>("edge_stereo/markers", 2, connect, connect);
    debug_pub_ = it_->advertise("edge_stereo/debug_image", 1, iconnect, iconnect);
    sync_ = std::make_unique<message_filters::Synchronizer<Policy>>(
        Policy(queue_size_), left_sub_, left_info_sub_, right_sub_, right_info_sub_);
    sync_->setMaxIntervalDuration(ros::Duration(slop_));
    sync_->registerCallback(boost::bind(&EdgeStereoNodelet::onFrame, this, boost::placeholders::_1,
                                        boost::placeholders::_2, boost::placeholders::_3,
                                        boost::placeholders::_4));
    left_sub_.registerCallback(boost::bind(&EdgeStereoNodelet::count, this, 0));
    left_info_sub_.registerCallback(boost::bind(&EdgeStereoNodelet::countInfo, this, 1));
    right_sub_.registerCallback(boost::bind(&EdgeStereoNodelet::count, this, 2));
    right_info_sub_.registerCallback(boost::bind(&EdgeStereoNodelet::countInfo, this, 3));
    watchdog_ = nh.createWallTimer(ros::WallDuration(watchdog_period_),
                                   &EdgeStereoNodelet::onWatchdog, this);
  }

  // Subscribe to the cameras only while an output has subscribers.
  void connectCb() {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    const bool wanted = heading_pub_.getNumSubscribers() > 0 ||
                        local_pub_.getNumSubscribers() > 0 || marker_pub_.getNumSubscribers() > 0 ||
                        debug_pub_.getNumSubscribers() > 0;
    if (!wanted && subscribed_) {
      left_sub_.unsubscribe();
      left_info_sub_.unsubscribe();
      right_sub_.unsubscribe();
      right_info_sub_.unsubscribe();
      subscribed_ = false;
    } else if (wanted && !subscribed_) {
      ros::NodeHandle& nh = getNodeHandle();
      left_sub_.subscribe(*it_, "left/image_rect", 2);
      left_info_sub_.subscribe(nh, "left/camera_info", 2);
      right_sub_.subscribe(*it_, "right/image_rect", 2);
      right_info_sub_.subscribe(nh, "right/camera_info", 2);
      subscribed_ = true;
    }
  }

  void count(int i) { ++received_[i]; }
  void countInfo(int i) { ++received_[i]; }

  void onWatchdog(const ros::WallTimerEvent&) {
    if (!subscribed_) return;
    static const char* names[4] = {"left/image_rect", "left/camera_info", "right/image_rect",
                                   "right/camera_info"};
    unsigned long now[4], total = 0;
    for (int i = 0; i < 4; ++i) {
      now[i] = received_[i] - last_received_[i];
      last_received_[i] = received_[i];
      total += now[i];
    }
    const unsigned long frames = frames_ - last_frames_;
    last_frames_ = frames_;
    if (total == 0) {
      ROS_WARN_STREAM("edge_stereo: no input for "
                      << watchdog_period_ << " s: waiting for " << left_sub_.getTopic() << ", "
                      << right_sub_.getTopic() << " and their camera_info");
      return;
    }
    std::string silent;
    for (int i = 0; i < 4; ++i)
      if (now[i] == 0) silent += std::string(silent.empty() ? "" : ", ") + names[i];
    if (!silent.empty())
      ROS_WARN_STREAM("edge_stereo: topic(s) silent for " << watchdog_period_ << " s: " << silent
                                                          << " (the others are arriving): check "
                                                             "the camera driver and remaps");
    else if (frames == 0)
      ROS_WARN_STREAM("edge_stereo: all four inputs arrive but no synchronised stereo frame in "
                      << watchdog_period_
                      << " s: their stamps differ by more than approximate_sync_slop = " << slop_
                      << " s; check that the cameras are triggered together");
  }

  void onFrame(const sensor_msgs::ImageConstPtr& l, const sensor_msgs::CameraInfoConstPtr& li,
               const sensor_msgs::ImageConstPtr& r, const sensor_msgs::CameraInfoConstPtr& ri) {
    ++frames_;
    if (!warned_unrectified_ && !li->D.empty() &&
        left_sub_.getTopic().find("rect") == std::string::npos) {
      for (double d : li->D)
        if (d != 0.0) {
          ROS_WARN_STREAM("edge_stereo: " << left_sub_.getTopic()
                                          << " has lens distortion in its camera_info but is not "
                                             "an image_rect topic: edgeloc needs rectified "
                                             "images (put image_proc/rectify in front)");
          warned_unrectified_ = true;
          break;
        }
    }
    StereoInput in;
    const std::string err = prepareStereoInput(l, li, r, ri, &in);
    if (!err.empty()) {
      problems_.report("input", err);
      return;
    }
    Eigen::Isometry3d base_T_cam;
    try {
      const auto ts = tf_->lookupTransform(base_frame_, l->header.frame_id, l->header.stamp,
                                           ros::Duration(tf_timeout_));
      base_T_cam = tf2::transformToEigen(ts);
    } catch (const tf2::TransformException& e) {
      problems_.report("tf", "no tf " + base_frame_ + " -> " + l->header.frame_id +
                                 " at the image stamp (" + e.what() +
                                 "): check robot_state_publisher, the pan-tilt joint states and "
                                 "use_sim_time on replay");
      return;
    }
    const EdgeStereoResult res = processor_->process(in.left, in.right, in.stereo, base_T_cam);
    if (!res.ok()) {
      problems_.report(toString(res.status), res.message);
      return;
    }
    const double stamp = l->header.stamp.toSec();
    if (heading_pub_.getNumSubscribers() > 0)
      heading_pub_.publish(ros_conv::toMsg(toHeadingObs(res.heading, stamp), l->header.frame_id));
    const LocalMap local = toLocalMap(res, stamp);
    if (local_pub_.getNumSubscribers() > 0) local_pub_.publish(ros_conv::toMsg(local, base_frame_));
    if (marker_pub_.getNumSubscribers() > 0) publishMarkers(local, l->header.stamp);
    if (debug_pub_.getNumSubscribers() > 0) publishDebug(in.left, res, l->header);
  }

  void publishMarkers(const LocalMap& m, const ros::Time& stamp) {
    visualization_msgs::MarkerArray a;
    visualization_msgs::Marker mk;
    mk.header.frame_id = base_frame_;
    mk.header.stamp = stamp;
    mk.ns = "vertical_edges";
    mk.id = 0;
    mk.type = visualization_msgs::Marker::SPHERE_LIST;
    mk.action = visualization_msgs::Marker::ADD;
    mk.pose.orientation.w = 1.0;
    mk.scale.x = mk.scale.y = mk.scale.z = 0.06;
    mk.color.r = 1.0;
    mk.color.g = 0.9;
    mk.color.a = 1.0;
    mk.lifetime = ros::Duration(0.5);
    for (const auto& p : m.points) {
      geometry_msgs::Point q;
      q.x = p.p.x();
      q.y = p.p.y();
      mk.points.push_back(q);
    }
    a.markers.push_back(mk);
    // The floor-wall junctions (issue 17) as lines on the floor.
    visualization_msgs::Marker wl = mk;
    wl.ns = "wall_segments";
    wl.type = visualization_msgs::Marker::LINE_LIST;
    wl.scale.x = 0.03;
    wl.color.r = 0.2;
    wl.color.g = 0.6;
    wl.color.b = 1.0;
    wl.points.clear();
    for (const auto& w : m.walls)
      for (const Eigen::Vector2d& e : {w.a, w.b}) {
        geometry_msgs::Point q;
        q.x = e.x();
        q.y = e.y();
        wl.points.push_back(q);
      }
    if (wl.points.empty()) wl.action = visualization_msgs::Marker::DELETE;
    a.markers.push_back(wl);
    marker_pub_.publish(a);
  }

  void publishDebug(const cv::Mat& left, const EdgeStereoResult& res,
                    const std_msgs::Header& header) {
    debug_pub_.publish(
        cv_bridge::CvImage(header, "bgr8", drawEdgeStereoDebug(left, res)).toImageMsg());
  }

  std::unique_ptr<EdgeStereoProcessor> processor_;
  std::unique_ptr<LiveOptions<EdgeStereoConfig, EdgeStereoOptions>> live_;
  std::string base_frame_ = "base_link";
  int queue_size_ = 5;
  double slop_ = 0.02, tf_timeout_ = 0.2, watchdog_period_ = 5.0;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::SubscriberFilter left_sub_, right_sub_;
  message_filters::Subscriber<Info> left_info_sub_, right_info_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  ros::Publisher heading_pub_, local_pub_, marker_pub_;
  image_transport::Publisher debug_pub_;
  ros::WallTimer watchdog_;
  std::mutex connect_mutex_;
  bool subscribed_ = false, warned_unrectified_ = false;
  std::atomic<unsigned long> received_[4] = {0, 0, 0, 0};
  unsigned long last_received_[4] = {0, 0, 0, 0};
  std::atomic<unsigned long> frames_{0};
  unsigned long last_frames_ = 0;
  ProblemCounter problems_;
};

}  // namespace edgeloc

#include <pluginlib/class_list_macros.hpp>
PLUGINLIB_EXPORT_CLASS(edgeloc::EdgeStereoNodelet, nodelet::Nodelet)

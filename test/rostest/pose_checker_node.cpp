// rostest node: collects the localizer's poses (/edgeloc/pose) and the bag's ground truth
// (/ground_truth/pose) while a recorded run replays through the nodelet stack, then checks every
// pose against ground truth and against 3 sigma of its own covariance (edgeloc::PoseChecker,
// the same checker the offline runner's test uses), that map -> base_link is on tf, and that no
// transform on /tf is sent twice with one stamp (what makes every tf listener print
// TF_REPEATED_DATA, issue 18).
// Waits on wall time: sim time stands still until /clock arrives.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <mutex>
#include <set>
#include <string>

#include "edgeloc/core/pose_check.h"
#include "edgeloc/ros/conversions.h"

namespace {

struct Collected {
  std::mutex m;
  edgeloc::PoseChecker* checker = nullptr;
  unsigned truth = 0, poses = 0;
  ros::WallTime last_truth;
  std::map<std::string, std::set<ros::Time>> tf_stamps;  ///< parent -> child: stamps seen
  unsigned tf_repeats = 0;
  std::string first_repeat;
};

Collected g;

}  // namespace

TEST(Stack, EveryPoseMatchesGroundTruthAndCovariance) {
  ros::NodeHandle nh, pnh("~");
  edgeloc::PoseCheckOptions o;
  double timeout = 240.0, idle = 4.0;
  int min_poses = 10;
  pnh.param("max_position_error", o.max_position_error, o.max_position_error);
  pnh.param("max_heading_error", o.max_heading_error, o.max_heading_error);
  pnh.param("sigma_factor", o.sigma_factor, o.sigma_factor);
  pnh.param("covariance_floor", o.covariance_floor, o.covariance_floor);
  pnh.param("settle_time", o.settle_time, o.settle_time);
  pnh.param("excuse_start", o.excuse_start, o.excuse_start);
  pnh.param("excuse_duration", o.excuse_duration, o.excuse_duration);
  pnh.param("min_poses", min_poses, min_poses);
  pnh.param("timeout", timeout, timeout);
  pnh.param("idle_end", idle, idle);
  o.min_poses = static_cast<unsigned>(min_poses);
  edgeloc::PoseChecker checker(o);
  g.checker = &checker;

  tf2_ros::Buffer tf(ros::Duration(60));
  tf2_ros::TransformListener listener(tf);
  ros::Subscriber truth_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "/ground_truth/pose", 200,
      boost::function<void(const geometry_msgs::PoseStamped::ConstPtr&)>(
          [](const geometry_msgs::PoseStamped::ConstPtr& m) {
            std::lock_guard<std::mutex> l(g.m);
            g.checker->addTruth(m->header.stamp.toSec(), edgeloc::ros_conv::pose2FromPose(m->pose));
            ++g.truth;
            g.last_truth = ros::WallTime::now();
          }));
  ros::Subscriber tf_sub = nh.subscribe<tf2_msgs::TFMessage>(
      "/tf", 500,
      boost::function<void(const tf2_msgs::TFMessage::ConstPtr&)>(
          [](const tf2_msgs::TFMessage::ConstPtr& m) {
            std::lock_guard<std::mutex> l(g.m);
            for (const auto& t : m->transforms) {
              const std::string key = t.header.frame_id + " -> " + t.child_frame_id;
              if (!g.tf_stamps[key].insert(t.header.stamp).second && g.tf_repeats++ == 0)
                g.first_repeat = key + " at " + std::to_string(t.header.stamp.toSec());
            }
          }));
  bool tf_ok = false;
  std::string tf_error = "never looked up";
  ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "/edgeloc/pose", 200,
      boost::function<void(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr&)>(
          [&](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) {
            const Eigen::Matrix3d cov = edgeloc::ros_conv::planarCovariance(m->pose);
            std::lock_guard<std::mutex> l(g.m);
            g.checker->addEstimate(m->header.stamp.toSec(),
                                   edgeloc::ros_conv::pose2FromPose(m->pose.pose), cov);
            ++g.poses;
            try {
              tf.lookupTransform("map", "base_link", ros::Time(0));
              tf_ok = true;
            } catch (const tf2::TransformException& e) {
              tf_error = e.what();
            }
          }));

  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && (ros::WallTime::now() - start).toSec() < timeout) {
    ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> l(g.m);
    if (g.truth > 0 && (ros::WallTime::now() - g.last_truth).toSec() > idle) break;  // bag ended
  }
  spinner.stop();
  std::lock_guard<std::mutex> l(g.m);
  ASSERT_GT(g.truth, 0u) << "no /ground_truth/pose arrived within " << timeout
                         << " s: did the bag play?";
  ASSERT_GT(g.poses, 0u) << "the localizer published no /edgeloc/pose";
  const edgeloc::PoseCheckResult r = checker.check();
  std::printf(
      "pose check: %u truth, %u poses, %u checked, mean %.3f m, max %.3f m, max heading "
      "%.2f deg, failures: position %u heading %u covariance %u\n",
      g.truth, g.poses, r.checked, r.mean_position_error, r.max_position_error,
      edgeloc::rad2deg(r.max_heading_error), r.position_failures, r.heading_failures,
      r.covariance_failures);
  for (const auto& s : r.messages) ADD_FAILURE() << s;
  EXPECT_TRUE(r.ok(o));
  EXPECT_TRUE(tf_ok) << "map -> base_link was not available on tf: " << tf_error;
  std::printf("tf check: %zu transforms, %u sent again with the same stamp\n", g.tf_stamps.size(),
              g.tf_repeats);
  EXPECT_EQ(g.tf_repeats, 0u) << "transforms re-sent with a stamp already sent (TF_REPEATED_DATA "
                                 "in every listener), the first: "
                              << g.first_repeat;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "pose_checker");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}

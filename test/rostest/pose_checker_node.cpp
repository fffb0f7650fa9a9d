// rostest node: collects the localizer's poses (/edgeloc/pose) and the bag's ground truth
// (/ground_truth/pose) while a recorded run replays through the nodelet stack, then checks every
// pose against ground truth and against 3 sigma of its own covariance (edgeloc::PoseChecker,
// the same checker the offline runner's test uses), that map -> base_link is on tf, and that no
// transform on /tf is sent twice with one stamp (what makes every tf listener print
// TF_REPEATED_DATA, issue 18).
// Waits on wall time: sim time stands still until /clock arrives.
// With ~check_perception, the same node also runs the perception check (perception_check.h,
// parameters under ~perception/) on the same replay: each <test> of a .test file relaunches the
// whole stack and replays the bag, so one test node that checks both halves the replays.
// Live faults (issue 13): every map -> odom on /tf must be finite; with confident_sigma > 0 no
// pose may be more than max_confident_error off with a sigma under confident_sigma (settle time
// included); with expect_time_jumps > 0 (a looped bag), the poses after the jump back are checked
// by a second checker of their own, at least min_poses of them must come (the stack
// relocalized), and no map -> odom of the new time line may be broadcast before the first pose
// of the new time line (the old correction is not re-broadcast as if valid).
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "edgeloc/core/pose_check.h"
#include "edgeloc/ros/conversions.h"
#include "perception_check.h"
#include "wait_for.h"

namespace {

struct Collected {
  std::mutex m;
  edgeloc::PoseChecker* checker = nullptr;
  edgeloc::PoseCheckOptions after_opts;
  std::unique_ptr<edgeloc::PoseChecker> after_jump;  ///< poses after the first jump back
  unsigned truth = 0, poses = 0, poses_after_jump = 0, jumps = 0, nonfinite_tf = 0;
  ros::WallTime last_truth;
  std::map<std::string, std::set<ros::Time>> tf_stamps;  ///< parent -> child: stamps seen
  unsigned tf_repeats = 0, tf_stamps_jumps = 0;
  std::string first_repeat;
  double last_truth_stamp = 0.0, max_truth_stamp = 0.0, jump_stamp = 0.0;
  double first_new_pose_stamp = -1.0;  ///< first pose of the new time line
  std::vector<double> new_line_tf;     ///< stamps of map -> odom of the new time line
  std::string nonfinite_example;
};

Collected g;
// A stamp this much [s] before the latest ground truth belongs to the looped pass (the bag is
// longer than this; the stack never lags this far).
constexpr double kNewLine = 5.0;

/// The pose check's parameters, checker, tf listener and subscriptions: made in main() before
/// the tests run, so that it collects from the start of the replay.
struct PoseCheck {
  edgeloc::PoseCheckOptions o;
  double timeout = 240.0, idle = 4.0;
  int min_poses = 10, expect_jumps = 0;
  double after_jump = 20.0;
  std::string map_frame = "map", odom_frame = "odom";
  std::unique_ptr<edgeloc::PoseChecker> checker_ptr;
  std::unique_ptr<tf2_ros::Buffer> tf_ptr;
  std::unique_ptr<tf2_ros::TransformListener> listener;
  bool tf_ok = false;
  std::string tf_error = "never looked up";
  ros::Subscriber truth_sub, tf_sub, pose_sub;
  ros::WallTime start;

  PoseCheck() {
    ros::NodeHandle nh, pnh("~");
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
    pnh.param("confident_sigma", o.confident_sigma, o.confident_sigma);
    pnh.param("max_confident_error", o.max_confident_error, o.max_confident_error);
    pnh.param("expect_time_jumps", expect_jumps, expect_jumps);
    pnh.param("after_jump_duration", after_jump, after_jump);
    pnh.param("map_frame", map_frame, map_frame);
    pnh.param("odom_frame", odom_frame, odom_frame);
    o.min_poses = static_cast<unsigned>(min_poses);
    checker_ptr = std::make_unique<edgeloc::PoseChecker>(o);
    g.checker = checker_ptr.get();
    g.after_opts = o;

    tf_ptr = std::make_unique<tf2_ros::Buffer>(ros::Duration(60));
    listener = std::make_unique<tf2_ros::TransformListener>(*tf_ptr);
    truth_sub = nh.subscribe<geometry_msgs::PoseStamped>(
        "/ground_truth/pose", 200,
        boost::function<void(const geometry_msgs::PoseStamped::ConstPtr&)>(
            [](const geometry_msgs::PoseStamped::ConstPtr& m) {
              std::lock_guard<std::mutex> l(g.m);
              const double t = m->header.stamp.toSec();
              const edgeloc::Pose2 p = edgeloc::ros_conv::pose2FromPose(m->pose);
              if (g.truth > 0 && t + 1.0 < g.last_truth_stamp) {  // the bag looped
                if (++g.jumps == 1) {
                  g.after_jump = std::make_unique<edgeloc::PoseChecker>(g.after_opts);
                  g.jump_stamp = t;
                }
              }
              g.checker->addTruth(t, p);
              if (g.after_jump) g.after_jump->addTruth(t, p);
              g.last_truth_stamp = t;
              g.max_truth_stamp = std::max(g.max_truth_stamp, t);
              ++g.truth;
              g.last_truth = ros::WallTime::now();
            }));
    tf_sub = nh.subscribe<tf2_msgs::TFMessage>(
        "/tf", 500,
        boost::function<void(const tf2_msgs::TFMessage::ConstPtr&)>(
            [this](const tf2_msgs::TFMessage::ConstPtr& m) {
              std::lock_guard<std::mutex> l(g.m);
              for (const auto& t : m->transforms) {
                // Re-sent stamps (TF_REPEATED_DATA); a looped bag replays its stamps, so the
                // books restart at each jump back.
                const std::string key = t.header.frame_id + " -> " + t.child_frame_id;
                if (g.tf_stamps_jumps != g.jumps) {
                  g.tf_stamps.clear();
                  g.tf_stamps_jumps = g.jumps;
                }
                if (!g.tf_stamps[key].insert(t.header.stamp).second && g.tf_repeats++ == 0)
                  g.first_repeat = key + " at " + std::to_string(t.header.stamp.toSec());
                if (t.header.frame_id != map_frame || t.child_frame_id != odom_frame) continue;
                const auto& v = t.transform.translation;
                const auto& q = t.transform.rotation;
                if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) ||
                    !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) ||
                    !std::isfinite(q.w)) {
                  if (g.nonfinite_tf++ == 0)
                    g.nonfinite_example = "at t=" + std::to_string(t.header.stamp.toSec()) + ": (" +
                                          std::to_string(v.x) + ", " + std::to_string(v.y) + ")";
                }
                // A map -> odom of the new time line (a stamp well before the latest truth).
                if (g.jumps > 0 && t.header.stamp.toSec() + kNewLine < g.max_truth_stamp)
                  g.new_line_tf.push_back(t.header.stamp.toSec());
              }
            }));
    pose_sub = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
        "/edgeloc/pose", 200,
        boost::function<void(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr&)>(
            [this](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) {
              const Eigen::Matrix3d cov = edgeloc::ros_conv::planarCovariance(m->pose);
              std::lock_guard<std::mutex> l(g.m);
              const double t = m->header.stamp.toSec();
              const edgeloc::Pose2 p = edgeloc::ros_conv::pose2FromPose(m->pose.pose);
              if (g.after_jump && t + kNewLine < g.max_truth_stamp) {  // of the new time line
                g.after_jump->addEstimate(t, p, cov);
                ++g.poses_after_jump;
                if (g.first_new_pose_stamp < 0) g.first_new_pose_stamp = t;
              } else {
                g.checker->addEstimate(t, p, cov);
              }
              ++g.poses;
              try {
                tf_ptr->lookupTransform("map", "base_link", ros::Time(0));
                tf_ok = true;
              } catch (const tf2::TransformException& e) {
                tf_error = e.what();
              }
            }));
    start = ros::WallTime::now();
  }
};

std::unique_ptr<PoseCheck> g_pose;
std::unique_ptr<edgeloc_test::PerceptionCheck> g_perception;

}  // namespace

TEST(Stack, EveryPoseMatchesGroundTruthAndCovariance) {
  ASSERT_TRUE(g_pose);
  PoseCheck& pc = *g_pose;
  const edgeloc::PoseCheckOptions& o = pc.o;
  const double timeout = pc.timeout, idle = pc.idle, after_jump = pc.after_jump;
  const int expect_jumps = pc.expect_jumps;
  const std::string &map_frame = pc.map_frame, &odom_frame = pc.odom_frame;
  const ros::WallTime start = pc.start;
  edgeloc_test::BagEnd bag_end;
  while (ros::ok() && (ros::WallTime::now() - start).toSec() < timeout) {
    ros::WallDuration(0.2).sleep();
    const bool ended = bag_end.ended();  // the player left; asked outside the lock
    std::lock_guard<std::mutex> l(g.m);
    if (g.truth > 0 && (ended || (ros::WallTime::now() - g.last_truth).toSec() > idle)) break;
    if (expect_jumps > 0 && static_cast<int>(g.jumps) >= expect_jumps &&
        g.last_truth_stamp - g.jump_stamp >= after_jump)
      break;  // enough of the looped pass
  }
  std::lock_guard<std::mutex> l(g.m);
  ASSERT_GT(g.truth, 0u) << "no /ground_truth/pose arrived within " << timeout
                         << " s: did the bag play?";
  ASSERT_GT(g.poses, 0u) << "the localizer published no /edgeloc/pose";
  const edgeloc::PoseCheckResult r = pc.checker_ptr->check();
  std::printf(
      "pose check: %u truth, %u poses, %u checked, mean %.3f m, max %.3f m, max heading "
      "%.2f deg, failures: position %u heading %u covariance %u\n",
      g.truth, g.poses, r.checked, r.mean_position_error, r.max_position_error,
      edgeloc::rad2deg(r.max_heading_error), r.position_failures, r.heading_failures,
      r.covariance_failures);
  for (const auto& s : r.messages) ADD_FAILURE() << s;
  EXPECT_TRUE(r.ok(o));
  if (o.confident_sigma > 0)
    std::printf("pose check: %u confidently wrong (sigma < %.2f m, error > %.2f m)\n",
                r.confident_failures, o.confident_sigma, o.max_confident_error);
  EXPECT_EQ(g.nonfinite_tf, 0u) << "non-finite " << map_frame << " -> " << odom_frame << " on /tf "
                                << g.nonfinite_example;
  if (expect_jumps > 0) {
    ASSERT_GE(static_cast<int>(g.jumps), expect_jumps)
        << "the ground truth never jumped back: did rosbag play --loop run?";
    ASSERT_TRUE(g.after_jump);
    const edgeloc::PoseCheckResult a = g.after_jump->check();
    std::printf(
        "pose check after the jump back: %u poses, %u checked, mean %.3f m, max %.3f m, "
        "failures: position %u heading %u covariance %u confident %u\n",
        g.poses_after_jump, a.checked, a.mean_position_error, a.max_position_error,
        a.position_failures, a.heading_failures, a.covariance_failures, a.confident_failures);
    for (const auto& s : a.messages) ADD_FAILURE() << "after the jump back: " << s;
    EXPECT_TRUE(a.ok(o)) << "the stack did not relocalize correctly after the bag looped";
    unsigned early = 0;
    for (double t : g.new_line_tf)
      if (g.first_new_pose_stamp < 0 || t < g.first_new_pose_stamp) ++early;
    std::printf(
        "after the jump back: %zu map -> odom of the new time line, %u before its first "
        "pose (t=%.2f)\n",
        g.new_line_tf.size(), early, g.first_new_pose_stamp);
    EXPECT_EQ(early, 0u) << "map -> odom was broadcast after the time jump before any new pose: "
                            "the old correction was re-broadcast as if valid";
  }
  EXPECT_TRUE(pc.tf_ok) << "map -> base_link was not available on tf: " << pc.tf_error;
  std::printf("tf check: %zu transforms, %u sent again with the same stamp\n", g.tf_stamps.size(),
              g.tf_repeats);
  EXPECT_EQ(g.tf_repeats, 0u) << "transforms re-sent with a stamp already sent (TF_REPEATED_DATA "
                                 "in every listener), the first: "
                              << g.first_repeat;
}

// On the same replay as the pose check (pose_checker_node with ~check_perception).
TEST(EdgeStereo, HeadingAndLocalMapsMatchGroundTruth) {
  ASSERT_TRUE(g_perception);
  g_perception->waitForEnd();
  g_perception->check();
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "pose_checker");
  ros::NodeHandle nh, pnh("~");
  bool check_perception = false;
  pnh.param("check_perception", check_perception, check_perception);
  g_pose = std::make_unique<PoseCheck>();
  if (check_perception)
    g_perception = std::make_unique<edgeloc_test::PerceptionCheck>(ros::NodeHandle("~perception"));
  else
    testing::GTEST_FLAG(filter) = "Stack.*";
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  g_perception.reset();
  g_pose.reset();
  return rc;
}

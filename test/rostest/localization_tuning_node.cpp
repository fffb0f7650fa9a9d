// rostest node (issue 18, docs/live_tuning.md): live tuning of the Localization nodelet without
// a bag. Feeds it synthetic mature maps of the global map seen from a known pose (odometry
// standing still on /tf) until it tracks, then changes covariance_floor_xy with
// dynamic_reconfigure and checks that the published covariance grows by it while the pose keeps
// being published (the localizer was not rebuilt: no new search, the same pose), and that an
// invalid detection_probability is refused with the running values kept. Wall time throughout.
#include <dynamic_reconfigure/client.h>
#include <edgeloc/LocalizationConfig.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>
#include <functional>
#include <mutex>
#include <random>

#include "edgeloc/core/map_source.h"
#include "edgeloc/core/synthetic_scenes.h"
#include "edgeloc/ros/msg_conversions.h"
#include "wait_for.h"

namespace {

struct Seen {
  std::mutex m;
  unsigned poses = 0;
  double last_var_x = 0.0, last_error = 0.0;
};
Seen g;

}  // namespace

TEST(LiveTuning, LocalizationChangeAppliedWhileTrackingAndInvalidChangeRefused) {
  ros::NodeHandle nh, pnh("~");
  std::string map_file;
  ASSERT_TRUE(pnh.getParam("map_file", map_file));
  double x = 1.0, y = 1.0;
  pnh.getParam("x", x);
  pnh.getParam("y", y);
  const edgeloc::Pose2 truth(x, y, 0.0);
  const edgeloc::GlobalMap map = edgeloc::loadMapSource(map_file);

  ros::Subscriber sub = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "/edgeloc/pose", 20,
      boost::function<void(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr&)>(
          [&](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& p) {
            std::lock_guard<std::mutex> l(g.m);
            ++g.poses;
            g.last_var_x = p->pose.covariance[0];
            g.last_error =
                std::hypot(p->pose.pose.position.x - truth.x, p->pose.pose.position.y - truth.y);
          }));
  ros::Publisher mature = nh.advertise<edgeloc::MatureLocalMap>("/edgeloc/mature_map", 5);
  tf2_ros::TransformBroadcaster tf;
  // The robot stands at `truth`; odometry (odom -> base_link) stays at the origin. Odometry at
  // 20 Hz, a mature map every 4th tick stamped with that tick's odometry.
  std::mt19937 rng(3);
  edgeloc::synthetic::ViewOptions vo;
  vo.fov = edgeloc::deg2rad(100);
  vo.max_range = 5.0;
  unsigned tick = 0;
  ros::WallTimer feed =
      nh.createWallTimer(ros::WallDuration(0.05), [&](const ros::WallTimerEvent&) {
        geometry_msgs::TransformStamped t;
        t.header.stamp = ros::Time::now();
        t.header.frame_id = "odom";
        t.child_frame_id = "base_link";
        t.transform.rotation.w = 1.0;
        tf.sendTransform(t);
        if (tick++ % 4 != 0) return;
        edgeloc::MatureMap m =
            edgeloc::synthetic::matureView(map, truth, vo, rng, t.header.stamp.toSec());
        m.heading.valid = true;
        m.heading.stamp = m.stamp;
        m.heading.heading = 0.0;
        m.heading.variance = std::pow(edgeloc::deg2rad(0.5), 2);
        edgeloc::MatureLocalMap msg = edgeloc::ros_conv::toMsg(m, "base_link");
        msg.header.stamp = t.header.stamp;
        mature.publish(msg);
      });
  ros::AsyncSpinner spinner(2);
  spinner.start();

  ASSERT_TRUE(edgeloc_test::waitFor(40.0, g.m, [] { return g.poses >= 5; }))
      << "only " << g.poses << " poses on /edgeloc/pose: is the localization tracking?";
  double var_before = 0.0;
  unsigned poses_before = 0;
  {
    std::lock_guard<std::mutex> l(g.m);
    var_before = g.last_var_x;
    poses_before = g.poses;
    EXPECT_LT(g.last_error, 0.1) << "not tracking the pose fed";
  }

  dynamic_reconfigure::Client<edgeloc::LocalizationConfig> client("/edgeloc/localization");
  edgeloc::LocalizationConfig c;
  ASSERT_TRUE(client.getCurrentConfiguration(c, ros::Duration(10.0)));
  EXPECT_DOUBLE_EQ(c.covariance_floor_xy, 0.025);
  EXPECT_DOUBLE_EQ(c.detection_probability, 0.5);
  ASSERT_LT(var_before, 0.04) << "published x variance before the change";

  c.covariance_floor_xy = 0.2;  // adds 0.04 m^2 to the published x and y variances
  ASSERT_TRUE(client.setConfiguration(c));
  EXPECT_DOUBLE_EQ(c.covariance_floor_xy, 0.2) << "the server did not take covariance_floor_xy";
  // Poses of cycles that ran before the change may still arrive: wait for a widened one.
  EXPECT_TRUE(edgeloc_test::waitFor(10.0, g.m, [] { return g.last_var_x > 0.04; }))
      << "published x variance " << g.last_var_x << " after covariance_floor_xy 0.2";

  edgeloc::LocalizationConfig bad = c;
  bad.detection_probability = 1.5;  // must be in (0, 1): validate() refuses it
  ASSERT_TRUE(client.setConfiguration(bad));
  EXPECT_DOUBLE_EQ(bad.detection_probability, 0.5) << "an invalid detection_probability was taken";
  EXPECT_DOUBLE_EQ(bad.covariance_floor_xy, 0.2) << "the refusal lost the earlier change";

  // The node keeps tracking the same pose with the change in force.
  unsigned poses_after_change = 0;
  {
    std::lock_guard<std::mutex> l(g.m);
    poses_after_change = g.poses;
  }
  EXPECT_TRUE(edgeloc_test::waitFor(10.0, g.m, [&] { return g.poses >= poses_after_change + 5; }))
      << "poses stopped after the refused change";
  spinner.stop();
  std::lock_guard<std::mutex> l(g.m);
  std::printf(
      "localization live tuning: %u poses before the change (x variance %.5f m^2), %u in all, "
      "last x variance %.5f m^2, last error %.3f m\n",
      poses_before, var_before, g.poses, g.last_var_x, g.last_error);
  EXPECT_GT(g.last_var_x, 0.04);
  EXPECT_LT(g.last_error, 0.1);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "localization_tuning_check");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}

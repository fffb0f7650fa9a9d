// rostest node: while a simulated bag replays through EdgeStereo, checks the heading
// observations against the true heading (modulo the Manhattan axes) and the local edge maps
// against the global map's vertical edges (each point moved into the map with the true pose
// must lie near a map edge: precision of the stereo vertical edges).
#include <edgeloc/HeadingObservation.h>
#include <edgeloc/LocalEdgeMap.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <mutex>

#include "edgeloc/core/map_source.h"
#include "edgeloc/core/pose_check.h"
#include "edgeloc/ros/conversions.h"

namespace {
std::mutex g_mutex;
}

TEST(EdgeStereo, HeadingAndLocalMapsMatchGroundTruth) {
  ros::NodeHandle nh, pnh("~");
  std::string map_file;
  double timeout = 240.0, idle = 4.0, max_heading_err = 0.035, mean_heading_err = 0.0035;
  double point_gate = 0.10;
  double min_valid_fraction = 0.5, min_precision = 0.8;
  pnh.getParam("map_file", map_file);
  pnh.param("timeout", timeout, timeout);
  pnh.param("idle_end", idle, idle);
  pnh.param("max_heading_error", max_heading_err, max_heading_err);
  pnh.param("mean_heading_error", mean_heading_err, mean_heading_err);
  pnh.param("point_gate", point_gate, point_gate);
  pnh.param("min_valid_fraction", min_valid_fraction, min_valid_fraction);
  pnh.param("min_precision", min_precision, min_precision);
  ASSERT_FALSE(map_file.empty()) << "~map_file not set";
  const edgeloc::GlobalMap map = edgeloc::loadMapSource(map_file);
  edgeloc::PoseChecker truth(edgeloc::PoseCheckOptions{});
  std::vector<edgeloc::HeadingObservation> headings;
  std::vector<edgeloc::LocalEdgeMap> locals;
  unsigned n_truth = 0;
  ros::WallTime last_truth;
  auto s1 = nh.subscribe<geometry_msgs::PoseStamped>(
      "/ground_truth/pose", 500,
      boost::function<void(const geometry_msgs::PoseStamped::ConstPtr&)>(
          [&](const geometry_msgs::PoseStamped::ConstPtr& m) {
            std::lock_guard<std::mutex> l(g_mutex);
            truth.addTruth(m->header.stamp.toSec(), edgeloc::ros_conv::pose2FromPose(m->pose));
            ++n_truth;
            last_truth = ros::WallTime::now();
          }));
  auto s2 = nh.subscribe<edgeloc::HeadingObservation>(
      "/edgeloc/heading", 500,
      boost::function<void(const edgeloc::HeadingObservation::ConstPtr&)>(
          [&](const edgeloc::HeadingObservation::ConstPtr& m) {
            std::lock_guard<std::mutex> l(g_mutex);
            headings.push_back(*m);
          }));
  auto s3 = nh.subscribe<edgeloc::LocalEdgeMap>(
      "/edgeloc/local_map", 500,
      boost::function<void(const edgeloc::LocalEdgeMap::ConstPtr&)>(
          [&](const edgeloc::LocalEdgeMap::ConstPtr& m) {
            std::lock_guard<std::mutex> l(g_mutex);
            locals.push_back(*m);
          }));
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && (ros::WallTime::now() - start).toSec() < timeout) {
    ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> l(g_mutex);
    if (n_truth > 0 && (ros::WallTime::now() - last_truth).toSec() > idle) break;
  }
  spinner.stop();
  std::lock_guard<std::mutex> l(g_mutex);
  ASSERT_GT(n_truth, 0u) << "no ground truth: did the bag play?";
  ASSERT_FALSE(headings.empty()) << "EdgeStereo published no heading";
  ASSERT_FALSE(locals.empty()) << "EdgeStereo published no local map";
  unsigned valid = 0, checked = 0;
  double sum = 0, worst = 0;
  for (const auto& h : headings) {
    edgeloc::Pose2 t;
    if (!h.valid || !truth.truthAt(h.header.stamp.toSec(), &t)) continue;
    ++valid;
    const double e = std::abs(edgeloc::wrapToManhattan(h.heading - t.theta));
    sum += e;
    worst = std::max(worst, e);
    ++checked;
  }
  unsigned points = 0, near = 0;
  for (const auto& m : locals) {
    edgeloc::Pose2 t;
    if (!truth.truthAt(m.header.stamp.toSec(), &t)) continue;
    for (const auto& p : m.points) {
      const Eigen::Vector2d q = t * Eigen::Vector2d(p.x, p.y);
      double best = 1e9;
      for (const auto& e : map.edges) best = std::min(best, (e.p - q).norm());
      ++points;
      near += best <= point_gate;
    }
  }
  const double frac_valid = static_cast<double>(valid) / headings.size();
  const double precision = points ? static_cast<double>(near) / points : 0.0;
  std::printf(
      "edge stereo check: %zu headings, %.0f %% valid, mean error %.3f deg, max %.3f deg; "
      "%zu local maps, %u points, %.1f %% within %.0f cm of a map edge\n",
      headings.size(), 100 * frac_valid, checked ? edgeloc::rad2deg(sum / checked) : 0.0,
      edgeloc::rad2deg(worst), locals.size(), points, 100 * precision, point_gate * 100);
  EXPECT_GE(frac_valid, min_valid_fraction);
  EXPECT_LE(worst, max_heading_err);
  EXPECT_LE(checked ? sum / checked : 1.0, mean_heading_err);
  EXPECT_GT(points, 0u);
  EXPECT_GE(precision, min_precision);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "perception_checker");
  return RUN_ALL_TESTS();
}

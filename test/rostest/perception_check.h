// The perception check of the rostests (pose_checker_node with ~check_perception): while a
// simulated bag replays through EdgeStereo, checks the heading observations against the true
// heading (modulo the Manhattan axes) and the local edge maps against the global map's vertical
// edges (each point moved into the map with the true pose must lie near a map edge: precision of
// the stereo vertical edges) and, when the bag carries /ground_truth/world, against the world's
// true vertical edges in view (perception_eval.h: precision and recall; camera pose from
// head.yaml and /ptu/state). It collects from its construction on, on the node's spinner, so
// that it watches the same replay as the pose check (each <test> of a .test file relaunches the
// whole stack and replays the bag again).
#pragma once

#include <edgeloc/HeadingObservation.h>
#include <edgeloc/LocalEdgeMap.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <mutex>

#include "edgeloc/core/head.h"
#include "edgeloc/core/map_source.h"
#include "edgeloc/core/perception_eval.h"
#include "edgeloc/core/pose_check.h"
#include "edgeloc/core/world.h"
#include "edgeloc/ros/conversions.h"
#include "wait_for.h"

namespace edgeloc_test {

/// Subscribes at construction (parameters from `pnh`, the checker's ~perception namespace);
/// check() runs the gtest assertions on what arrived once the bag has ended.
class PerceptionCheck {
 public:
  /// A subscription whose callback `f(const M&)` runs under the check's mutex.
  template <class M, class F>
  ros::Subscriber keep(ros::NodeHandle& nh, const std::string& topic, uint32_t queue, F f) {
    return nh.subscribe<M>(topic, queue,
                           boost::function<void(const typename M::ConstPtr&)>(
                               [this, f](const typename M::ConstPtr& m) {
                                 std::lock_guard<std::mutex> l(mutex);
                                 f(*m);
                               }));
  }

  explicit PerceptionCheck(const ros::NodeHandle& pnh) : truth(edgeloc::PoseCheckOptions{}) {
    ros::NodeHandle nh;
    pnh.getParam("map_file", map_file);
    pnh.param("timeout", timeout, timeout);
    pnh.param("idle_end", idle, idle);
    pnh.param("max_heading_error", max_heading_err, max_heading_err);
    pnh.param("mean_heading_error", mean_heading_err, mean_heading_err);
    pnh.param("point_gate", point_gate, point_gate);
    pnh.param("min_valid_fraction", min_valid_fraction, min_valid_fraction);
    pnh.param("min_precision", min_precision, min_precision);
    pnh.param("min_true_precision", min_true_precision, min_true_precision);
    pnh.param("min_true_recall", min_true_recall, min_true_recall);
    pnh.param("calib_dir", calib_dir, calib_dir);
    pnh.param("maps_dir", maps_dir, maps_dir);
    s1 = keep<geometry_msgs::PoseStamped>(nh, "/ground_truth/pose", 500, [this](const auto& m) {
      truth.addTruth(m.header.stamp.toSec(), edgeloc::ros_conv::pose2FromPose(m.pose));
      ++n_truth;
      last_truth = ros::WallTime::now();
    });
    s2 = keep<edgeloc::HeadingObservation>(nh, "/edgeloc/heading", 500,
                                           [this](const auto& m) { headings.push_back(m); });
    s3 = keep<edgeloc::LocalEdgeMap>(nh, "/edgeloc/local_map", 500,
                                     [this](const auto& m) { locals.push_back(m); });
    s4 = keep<std_msgs::String>(nh, "/ground_truth/world", 1,
                                [this](const auto& m) { world_msg = m.data; });
    s5 = keep<sensor_msgs::JointState>(nh, "/ptu/state", 500, [this](const auto& m) {
      double pan = 0, tilt = 0;
      for (size_t i = 0; i < m.name.size() && i < m.position.size(); ++i) {
        if (m.name[i] == "ptu_pan") pan = m.position[i];
        if (m.name[i] == "ptu_tilt") tilt = m.position[i];
      }
      joints.push_back({m.header.stamp.toSec(), pan, tilt});
    });
    start = ros::WallTime::now();
  }

  /// Waits (wall time) until the bag has ended: the player has left (edgeloc_test::BagEnd), or
  /// no ground truth for ~idle_end seconds, or ~timeout seconds after the construction.
  void waitForEnd() {
    edgeloc_test::BagEnd bag_end;
    while (ros::ok() && (ros::WallTime::now() - start).toSec() < timeout) {
      ros::WallDuration(0.2).sleep();
      const bool ended = bag_end.ended();
      std::lock_guard<std::mutex> l(mutex);
      if (n_truth > 0 && (ended || (ros::WallTime::now() - last_truth).toSec() > idle)) break;
    }
  }

  /// The assertions (the perception_checker_node's test, unchanged).
  void check() {
    std::lock_guard<std::mutex> l(mutex);
    ASSERT_FALSE(map_file.empty()) << "~perception/map_file not set";
    const edgeloc::GlobalMap map = edgeloc::loadMapSource(map_file);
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

    // Against the world's true vertical edges ("<site> <world path>" on /ground_truth/world).
    if (min_true_precision <= 0 && min_true_recall <= 0) return;
    ASSERT_FALSE(world_msg.empty()) << "no /ground_truth/world: not a simulated bag?";
    ASSERT_FALSE(joints.empty()) << "no /ptu/state";
    const std::string site = world_msg.substr(0, world_msg.find(' '));
    const std::string world_path =
        maps_dir.empty() ? world_msg.substr(world_msg.find(' ') + 1)
                         : (std::filesystem::path(maps_dir) / site / "world.yaml").string();
    const edgeloc::PerceptionTruth world_truth =
        edgeloc::perceptionTruthFromWorld(edgeloc::loadWorldYaml(world_path));
    if (calib_dir.empty())
      calib_dir = (std::filesystem::path(world_path).parent_path().parent_path().parent_path() /
                   "calib" / "b21")
                      .string();
    const edgeloc::HeadGeometry head = edgeloc::loadHeadYaml(calib_dir + "/head.yaml");
    const edgeloc::CameraInfo left = edgeloc::loadCameraInfoYaml(calib_dir + "/left.yaml");
    std::sort(joints.begin(), joints.end());
    edgeloc::PerceptionEvalOptions eo;
    eo.match_gate = point_gate;
    edgeloc::PerceptionScore score(eo);
    for (const auto& m : locals) {
      const double t = m.header.stamp.toSec();
      edgeloc::PerceptionView v;
      v.stamp = t;
      v.left = left;
      v.baseline = head.baseline;
      auto it =
          std::lower_bound(joints.begin(), joints.end(), std::array<double, 3>{t, -1e9, -1e9});
      if (!truth.truthAt(t, &v.map_to_base) || it == joints.end() || it == joints.begin()) continue;
      const auto& a = *(it - 1);
      const auto& b = *it;
      const double w = b[0] > a[0] ? (t - a[0]) / (b[0] - a[0]) : 0.0;
      v.base_to_left_optical =
          head.baseToLeftOptical(a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]));
      std::vector<Eigen::Vector2d> pts;
      for (const auto& p : m.points) pts.emplace_back(p.x, p.y);
      score.add(edgeloc::evaluatePerceptionFrame(world_truth, v, pts, eo));
    }
    std::printf(
        "edge stereo against the world's true edges: %d frames, %ld points, precision %.1f %%, "
        "recall %.1f %% of %ld visible edges at 1-4 m, median error %.2f cm\n",
        score.frames(), score.points(), 100 * score.precision(), 100 * score.recall(),
        score.visibleEdges(), 100 * score.medianError());
    EXPECT_GT(score.frames(), 0);
    EXPECT_GE(score.precision(), min_true_precision);
    EXPECT_GE(score.recall(), min_true_recall);
  }

 private:
  std::mutex mutex;
  std::string map_file;
  double timeout = 240.0, idle = 4.0, max_heading_err = 0.035, mean_heading_err = 0.0035;
  double point_gate = 0.10;
  double min_valid_fraction = 0.5, min_precision = 0.8;
  // Against the world's true edges (0 disables): precision of the local-map points and recall of
  // the visible edges at 1 m to 4 m.
  double min_true_precision = 0.85, min_true_recall = 0.45;
  std::string calib_dir;  // default: <repo>/calib/b21 next to the world file
  // The sites' directory (the bag names its site and the world file it was rendered from; a
  // bag rendered in another checkout names a path that may be gone): <maps_dir>/<site>/world.yaml
  // when set, else the path the bag names.
  std::string maps_dir;
  edgeloc::PoseChecker truth;
  std::vector<edgeloc::HeadingObservation> headings;
  std::vector<edgeloc::LocalEdgeMap> locals;
  unsigned n_truth = 0;
  ros::WallTime start, last_truth;
  std::string world_msg;
  std::vector<std::array<double, 3>> joints;  // stamp, pan, tilt
  ros::Subscriber s1, s2, s3, s4, s5;
};

}  // namespace edgeloc_test

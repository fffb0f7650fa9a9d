// rostest node (issue 18, docs/live_tuning.md): while a bag replays through the stack, changes
// the EdgeStereo nodelet's stereo range with dynamic_reconfigure and checks that it takes effect
// (no local-map point beyond the new max_depth once the change is in) and that an invalid change
// is refused with the running values kept. Waits on wall time: sim time stands still until
// /clock arrives.
#include <dynamic_reconfigure/client.h>
#include <edgeloc/EdgeStereoConfig.h>
#include <edgeloc/LocalEdgeMap.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include "wait_for.h"

namespace {

struct Seen {
  std::mutex m;
  unsigned maps = 0, maps_after = 0;
  double far_before = 0.0, far_after = 0.0;  ///< farthest local-map point from base_link [m]
  bool changed = false;
  ros::WallTime change_time, last_map;
};
Seen g;

}  // namespace

TEST(LiveTuning, StereoRangeChangeTakesEffectAndInvalidChangeIsRefused) {
  ros::NodeHandle nh;
  // Maps already in the pipeline when the change lands are not counted against it.
  const double settle = 1.0;
  ros::Subscriber sub = nh.subscribe<edgeloc::LocalEdgeMap>(
      "/edgeloc/local_map", 50,
      boost::function<void(const edgeloc::LocalEdgeMap::ConstPtr&)>(
          [&](const edgeloc::LocalEdgeMap::ConstPtr& m) {
            double far = 0.0;
            for (const auto& p : m->points) far = std::max(far, std::hypot(p.x, p.y));
            std::lock_guard<std::mutex> l(g.m);
            const ros::WallTime now = ros::WallTime::now();
            g.last_map = now;
            if (!g.changed) {
              ++g.maps;
              g.far_before = std::max(g.far_before, far);
            } else if ((now - g.change_time).toSec() > settle) {
              ++g.maps_after;
              g.far_after = std::max(g.far_after, far);
            }
          }));
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ASSERT_TRUE(edgeloc_test::waitFor(
      120.0, g.m, [] { return g.maps >= 30; }, 0.1))
      << "only " << g.maps << " local maps on /edgeloc/local_map: did the bag play?";

  dynamic_reconfigure::Client<edgeloc::EdgeStereoConfig> client("/edgeloc/edge_stereo");
  edgeloc::EdgeStereoConfig c;
  ASSERT_TRUE(client.getCurrentConfiguration(c));
  EXPECT_DOUBLE_EQ(c.min_depth, 1.0);
  EXPECT_DOUBLE_EQ(c.max_depth, 4.0);

  c.max_depth = 1.6;
  ASSERT_TRUE(client.setConfiguration(c));
  EXPECT_DOUBLE_EQ(c.max_depth, 1.6) << "the server did not take max_depth 1.6";
  {
    std::lock_guard<std::mutex> l(g.m);
    g.changed = true;
    g.change_time = ros::WallTime::now();
  }
  edgeloc::EdgeStereoConfig bad = c;
  bad.min_depth = 2.0;  // beyond max_depth: validate() refuses it
  ASSERT_TRUE(client.setConfiguration(bad));
  EXPECT_DOUBLE_EQ(bad.min_depth, 1.0) << "an invalid min_depth was accepted";
  EXPECT_DOUBLE_EQ(bad.max_depth, 1.6) << "the refusal lost the earlier change";

  // The bag's end (the player has left, or no local map for 4 wall seconds) counts after maps
  // of the new setting.
  edgeloc_test::BagEnd bag_end;
  bool ended = false;
  edgeloc_test::waitFor(
      120.0, g.m,
      [&] {
        return g.maps_after >= 30 ||
               (g.maps_after > 0 && (ended || (ros::WallTime::now() - g.last_map).toSec() > 4));
      },
      0.1, [&] { ended = bag_end.ended(); });
  spinner.stop();
  std::lock_guard<std::mutex> l(g.m);
  std::printf(
      "live tuning: %u local maps before (farthest point %.2f m), %u after max_depth 1.6 "
      "(farthest %.2f m)\n",
      g.maps, g.far_before, g.maps_after, g.far_after);
  EXPECT_GT(g.far_before, 2.5) << "the run sees no edge beyond 2.5 m even at max_depth 4";
  ASSERT_GT(g.maps_after, 5u) << "too few local maps after the change";
  // Depth is along the optical axis; the cameras sit near base_link: 0.4 m of slack.
  EXPECT_LT(g.far_after, 1.6 + 0.4) << "points beyond the new max_depth: the change did not apply";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "live_tuning_check");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}

// rostest node (issue 16, mapping.test): while a bag replays through EdgeStereo and the Mapping
// nodelet, checks that ~save_map refuses before anything is learned, then, once the bag has
// ended (no local map for a few wall seconds), that it succeeds naming the file and the number
// of edges, that the file loads with the plan's walls and the learned edges, and that the
// keyframe path, the learned-edge markers and map -> odom were published. Waits on wall time:
// sim time stands still until /clock arrives.
#include <edgeloc/LocalEdgeMap.h>
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <string>

#include "edgeloc/core/map_source.h"
#include "edgeloc/core/perception_eval.h"
#include "edgeloc/core/world.h"
#include "wait_for.h"

namespace {

struct Seen {
  std::mutex m;
  unsigned local_maps = 0, paths = 0, marker_arrays = 0;
  std::size_t path_poses = 0, learned_points = 0;
  std::string path_frame;
  ros::WallTime last_local;
};
Seen g;

}  // namespace

TEST(Mapping, SaveMapWritesTheLearnedEdgesWithTheWalls) {
  ros::NodeHandle nh, pnh("~");
  std::string service = "/edgeloc/mapping/save_map", map_out, walls_file;
  int min_edges = 3, min_keyframes = 10;
  // The bundled maps' edges are the world's own: every learned edge is near one of them.
  double max_edge_error = 0.10;
  pnh.getParam("service", service);
  pnh.getParam("max_edge_error", max_edge_error);
  ASSERT_TRUE(pnh.getParam("map_out", map_out));
  ASSERT_TRUE(pnh.getParam("walls_file", walls_file));
  // With the world: a corner of its unmapped furniture (a chair's post) is a real vertical edge
  // too, which the mapping learns like the building's (docs/mapping.md, limits).
  std::string world_file;
  pnh.getParam("world_file", world_file);
  pnh.getParam("min_edges", min_edges);
  pnh.getParam("min_keyframes", min_keyframes);
  std::error_code ec;
  std::filesystem::remove(map_out, ec);  // a previous run's

  ros::Subscriber local = nh.subscribe<edgeloc::LocalEdgeMap>(
      "/edgeloc/local_map", 50,
      boost::function<void(const edgeloc::LocalEdgeMap::ConstPtr&)>(
          [](const edgeloc::LocalEdgeMap::ConstPtr&) {
            std::lock_guard<std::mutex> l(g.m);
            ++g.local_maps;
            g.last_local = ros::WallTime::now();
          }));
  ros::Subscriber path = nh.subscribe<nav_msgs::Path>(
      "/edgeloc/mapping/path", 5,
      boost::function<void(const nav_msgs::Path::ConstPtr&)>([](const nav_msgs::Path::ConstPtr& p) {
        std::lock_guard<std::mutex> l(g.m);
        ++g.paths;
        g.path_poses = p->poses.size();
        g.path_frame = p->header.frame_id;
      }));
  ros::Subscriber markers = nh.subscribe<visualization_msgs::MarkerArray>(
      "/edgeloc/mapping/learned_edges", 5,
      boost::function<void(const visualization_msgs::MarkerArray::ConstPtr&)>(
          [](const visualization_msgs::MarkerArray::ConstPtr& a) {
            std::lock_guard<std::mutex> l(g.m);
            ++g.marker_arrays;
            for (const auto& mk : a->markers)
              if (mk.ns == "learned_edges") g.learned_points = mk.points.size();
          }));
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf, nh);
  ros::AsyncSpinner spinner(2);
  spinner.start();

  ASSERT_TRUE(ros::service::waitForService(service, ros::Duration(60.0)))
      << service << " never came up: did the Mapping nodelet load? (its NODELET_FATAL says why)";
  // Before the bag plays (it starts a few seconds late): nothing learned, nothing written.
  unsigned before = 0;
  {
    std::lock_guard<std::mutex> l(g.m);
    before = g.local_maps;
  }
  if (before == 0) {
    std_srvs::Trigger early;
    ASSERT_TRUE(ros::service::call(service, early));
    EXPECT_FALSE(early.response.success) << early.response.message;
    EXPECT_NE(early.response.message.find("nothing learned yet"), std::string::npos)
        << early.response.message;
    EXPECT_FALSE(std::filesystem::exists(map_out));
  } else {
    ADD_FAILURE() << "the bag started before the service came up: the early call is not checked";
  }
  // The player (play_when_ready.py --publisher) starts the bag once this topic has a publisher.
  ros::Publisher early_done = nh.advertise<std_msgs::Empty>("/mapping_checker/early_call_done", 1);

  // The bag ends: the player has left, or no local map for 5 wall seconds, after the run's
  // first ones.
  edgeloc_test::BagEnd bag_end;
  bool ended = false;
  ASSERT_TRUE(edgeloc_test::waitFor(
      300.0, g.m,
      [&] {
        return g.local_maps >= 20 && (ended || (ros::WallTime::now() - g.last_local).toSec() > 5.0);
      },
      0.2, [&] { ended = bag_end.ended(); }))
      << g.local_maps << " local maps on /edgeloc/local_map: did the bag play?";

  std_srvs::Trigger save;
  ASSERT_TRUE(ros::service::call(service, save));
  ASSERT_TRUE(save.response.success) << save.response.message;
  EXPECT_NE(save.response.message.find(map_out), std::string::npos) << save.response.message;
  EXPECT_NE(save.response.message.find(" edges"), std::string::npos) << save.response.message;
  ASSERT_TRUE(std::filesystem::exists(map_out)) << map_out;
  EXPECT_FALSE(std::filesystem::exists(map_out + ".tmp"));

  const edgeloc::GlobalMap plan = edgeloc::loadMapSource(walls_file);
  edgeloc::GlobalMap learned;
  ASSERT_NO_THROW(learned = edgeloc::loadMapSource(map_out)) << map_out;
  EXPECT_EQ(learned.walls.size(), plan.walls.size());
  EXPECT_GE(static_cast<int>(learned.edges.size()), min_edges);
  std::vector<Eigen::Vector2d> unmapped;
  if (!world_file.empty())
    unmapped = edgeloc::perceptionTruthFromWorld(edgeloc::loadWorldYaml(world_file)).optional_edges;
  const Eigen::Vector4d b = plan.bounds();
  for (const auto& e : learned.edges) {
    EXPECT_EQ(e.source, "learned");
    EXPECT_TRUE(e.p.x() >= b[0] - 0.5 && e.p.x() <= b[2] + 0.5 && e.p.y() >= b[1] - 0.5 &&
                e.p.y() <= b[3] + 0.5)
        << "edge at " << e.p.transpose() << " outside the plan";
    double nearest = 1e9;
    for (const auto& t : plan.edges) nearest = std::min(nearest, (t.p - e.p).norm());
    for (const auto& o : unmapped) nearest = std::min(nearest, (o - e.p).norm());
    EXPECT_LT(nearest, max_edge_error)
        << "edge at " << e.p.transpose() << " is " << nearest << " m from the nearest edge of "
        << walls_file
        << (world_file.empty() ? "" : " and of the unmapped furniture of " + world_file);
  }
  EXPECT_NE(save.response.message.find(std::to_string(learned.edges.size()) + " edges"),
            std::string::npos)
      << save.response.message << " (the file has " << learned.edges.size() << " edges)";

  // The service republishes the path and the markers after its solve.
  EXPECT_TRUE(edgeloc_test::waitFor(
      5.0, g.m, [&] { return g.learned_points == learned.edges.size() && g.marker_arrays > 0; },
      0.1))
      << g.learned_points << " learned edges in the markers, " << learned.edges.size()
      << " in the file";
  std::lock_guard<std::mutex> l(g.m);
  EXPECT_GT(g.paths, 0u);
  EXPECT_EQ(g.path_frame, "map");
  EXPECT_GE(static_cast<int>(g.path_poses), min_keyframes);
  EXPECT_TRUE(tf.canTransform("map", "odom", ros::Time(0)))
      << "no map -> odom on tf from the Mapping nodelet";
  ROS_INFO_STREAM("mapping check: " << save.response.message << "; " << g.local_maps
                                    << " local maps, path of " << g.path_poses << " keyframes");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "mapping_check");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}

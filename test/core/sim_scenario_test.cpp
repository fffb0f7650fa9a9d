// Scenario files: the shipped ones load and keep the robot off walls and furniture; malformed
// files are rejected with the key named.
#include <gtest/gtest.h>

#include <filesystem>

#include "edgeloc/core/world.h"
#include "edgeloc/sim/scenario.h"
#include "edgeloc/sim/simulator.h"

#include "sim_test_camera.h"

using namespace edgeloc;
using namespace edgeloc::sim;
namespace fs = std::filesystem;

namespace {

const char* kMinimal = "start: {x: 1, y: 2, theta_deg: 90}\nsegments:\n  - {straight: 1.0}\n";

}  // namespace

TEST(SimScenario, MinimalAndDefaults) {
  const Scenario s = parseScenarioYaml(kMinimal, "t");
  EXPECT_DOUBLE_EQ(s.start.x, 1.0);
  EXPECT_NEAR(s.start.theta, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(s.motion.speed, 0.15);
  EXPECT_DOUBLE_EQ(s.camera_rate, 10.0);
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_EQ(s.segments[0].kind, Segment::Kind::Straight);
}

TEST(SimScenario, AllSegmentKindsAndSections) {
  const Scenario s = parseScenarioYaml(R"(
name: x
seed: 12
start: {x: 0, y: 0}
speed: 0.3
segments:
  - {straight: 2}
  - {turn_deg: -90}
  - {goto: [3, 4], speed: 0.5}
  - {wait: 1.5}
  - {ptu: {pan_deg: 30, wait: true}}
  - {ptu: {tilt_deg: 10}}
people:
  - {path: [[0, 1], [5, 1]], speed: 1.2, loop: true}
odometry: {scale_error: 0.02, heading_bias: 0.001, slip_yaw_max_deg: 2}
sensor: {noise_sigma: 3, blur_sigma: 0}
kidnap: {time: 5, dx: 2}
)",
                                       "t");
  EXPECT_EQ(s.seed, 12u);
  ASSERT_EQ(s.segments.size(), 6u);
  EXPECT_NEAR(s.segments[1].angle, -kPi / 2, 1e-12);
  EXPECT_EQ(s.segments[2].target, Eigen::Vector2d(3, 4));
  EXPECT_DOUBLE_EQ(s.segments[2].speed, 0.5);
  EXPECT_TRUE(s.segments[4].ptu_wait);
  EXPECT_NEAR(s.segments[5].pan, deg2rad(30), 1e-12);  // omitted joint keeps its command
  EXPECT_NEAR(s.segments[5].tilt, deg2rad(10), 1e-12);
  EXPECT_TRUE(s.people[0].loop);
  EXPECT_DOUBLE_EQ(s.odometry.scale_error, 0.02);
  EXPECT_NEAR(s.odometry.slip_yaw_max, deg2rad(2), 1e-12);
  EXPECT_DOUBLE_EQ(s.sensor.noise_sigma, 3.0);
  EXPECT_TRUE(s.kidnap.enabled);
  EXPECT_DOUBLE_EQ(s.kidnap.displacement.x, 2.0);
}

TEST(SimScenario, MalformedInputNamesTheKey) {
  EXPECT_NE(errorOf("segments:\n  - {straight: 1}\n").find("start"), std::string::npos);
  EXPECT_NE(errorOf("start: {x: 1, y: 1}\n").find("segments"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "sped: 0.2\n").find("sped: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf("start: {x: 1, y: 1}\nsegments:\n  - {straight: 1}\n  - {straight: abc}\n")
                .find("segments[1].straight: must be a number"),
            std::string::npos);
  EXPECT_NE(errorOf("start: {x: 1, y: 1}\nsegments:\n  - {straight: 1, turn_deg: 3}\n")
                .find("segments[0]: needs exactly one"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "people:\n  - {path: [[0, 0]]}\n").find("people[0]"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "people:\n  - {path: [[0, 0], [1]]}\n")
                .find("people[0].path[1]"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "odometry: {heading_bias: 3}\n").find("heading_bias"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "kidnap: {dx: 2}\n").find("kidnap.time"),
            std::string::npos);
  EXPECT_NE(errorOf("start: [1, 2\n").find("not valid YAML"), std::string::npos);
  EXPECT_THROW(loadScenarioYaml("/nonexistent/s.yaml"), std::runtime_error);
}

TEST(SimScenario, ShippedScenariosLoadAndKeepOffWalls) {
  const fs::path maps = fs::path(EDGELOC_SOURCE_DIR) / "maps";
  int checked = 0;
  for (const auto& site : fs::directory_iterator(maps)) {
    const fs::path world_file = site.path() / "world.yaml";
    const fs::path dir = site.path() / "scenarios";
    if (!fs::exists(world_file) || !fs::exists(dir)) continue;
    const World world = loadWorldYaml(world_file.string());
    for (const auto& f : fs::directory_iterator(dir)) {
      if (f.path().extension() != ".yaml") continue;
      SCOPED_TRACE(f.path().string());
      const Scenario s = loadScenarioYaml(f.path().string());
      EXPECT_EQ(s.site, world.name);
      const PathFollower path(s.start, s.start_pan, s.start_tilt, s.segments, s.motion, s.kidnap);
      EXPECT_GT(path.duration(), 2.0);
      EXPECT_EQ(checkPathAgainstWalls(world, path, 0.25), "");
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

TEST(SimScenario, WallCheckCatchesACrossing) {
  World w;
  Wall wall;
  wall.from = Eigen::Vector2d(2.0, -5.0);
  wall.to = Eigen::Vector2d(2.0, 5.0);
  w.walls.push_back(wall);
  MotionLimits lim;
  lim.speed = 1.0;
  Segment st;
  st.kind = Segment::Kind::Straight;
  st.distance = 3.0;
  const PathFollower through(Pose2(0, 0, 0), 0, 0, {st}, lim);
  EXPECT_NE(checkPathAgainstWalls(w, through).find("walls[0]"), std::string::npos);
  // Named as a crossing, not as a near miss (issue 13: "passes 0.2485 m from walls[0]").
  const std::string msg = checkPathAgainstWalls(w, through);
  EXPECT_NE(msg.find("crosses walls[0]"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("passes"), std::string::npos) << msg;
  // Fast enough to step over a thin wall between two samples: still a crossing.
  World thin = w;
  thin.walls[0].thickness = 0.01;
  MotionLimits fast = lim;
  fast.speed = 3.0;
  fast.accel = 50.0;
  const PathFollower over(Pose2(0, 0, 0), 0, 0, {st}, fast);
  const std::string m2 = checkPathAgainstWalls(thin, over, 0.0);
  EXPECT_NE(m2.find("crosses walls[0]"), std::string::npos) << m2;
  // Through a doorway is fine.
  WallOpening op;
  op.at = 4.5;
  op.width = 1.0;
  op.door = false;
  w.walls[0].openings.push_back(op);
  EXPECT_EQ(checkPathAgainstWalls(w, through, 0.2), "");
}

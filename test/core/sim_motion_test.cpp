// Path following (segments, ramps, waypoints, pan-tilt, kidnap), walking people and the odometry
// error model's drift statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "edgeloc/sim/motion.h"
#include "edgeloc/sim/odometry.h"
#include "edgeloc/sim/people.h"

using namespace edgeloc;
using namespace edgeloc::sim;

namespace {

Segment straight(double d) {
  Segment s;
  s.kind = Segment::Kind::Straight;
  s.distance = d;
  return s;
}
Segment turn(double a) {
  Segment s;
  s.kind = Segment::Kind::Turn;
  s.angle = a;
  return s;
}

// Drives a path follower through an odometry model at 100 Hz; returns the odometry end pose.
Pose2 runOdometry(const PathFollower& p, const OdometryErrorOptions& o, uint64_t seed) {
  OdometryModel m(o, seed, p.stateAt(0).pose);
  Pose2 last = p.stateAt(0).path_pose;
  for (double t = 0.01; t <= p.duration() + 1e-9; t += 0.01) {
    const Pose2 cur = p.stateAt(t).path_pose;
    const Pose2 d = last.inverse() * cur;
    m.step(d.x, d.y, d.theta);
    last = cur;
  }
  return m.pose();
}

}  // namespace

TEST(SimMotion, TrapezoidProfileReachesTheDistance) {
  double pos, vel;
  const double T = profileDuration(2.0, 0.5, 0.25);
  EXPECT_NEAR(T, 2 * 2.0 + 1.0 / 0.5, 1e-12);  // ramps 2 s each, 1 m cruise
  profileAt(2.0, 0.5, 0.25, T, &pos, &vel);
  EXPECT_NEAR(pos, 2.0, 1e-12);
  EXPECT_NEAR(vel, 0.0, 1e-12);
  profileAt(2.0, 0.5, 0.25, T / 2, &pos, &vel);
  EXPECT_NEAR(pos, 1.0, 1e-9);
  EXPECT_NEAR(vel, 0.5, 1e-12);
  profileAt(-0.01, 0.5, 0.25, 0.1, &pos, &vel);  // short move: triangle profile, signed
  EXPECT_LT(pos, 0.0);
}

TEST(SimMotion, FollowsSegmentsAndWaypoints) {
  MotionLimits lim;
  Segment g;
  g.kind = Segment::Kind::Goto;
  g.target = Eigen::Vector2d(3.0, 4.0);
  const PathFollower p(Pose2(1, 1, 0), 0, 0, {straight(2.0), turn(kPi / 2), straight(1.0), g}, lim);
  const RobotState end = p.stateAt(p.duration());
  EXPECT_NEAR(end.pose.x, 3.0, 1e-9);
  EXPECT_NEAR(end.pose.y, 4.0, 1e-9);
  EXPECT_NEAR(p.pathLength(), 2.0 + 1.0 + std::hypot(0.0, 2.0), 1e-9);
  // Speed never exceeds the limit and the robot stops at the end.
  double vmax = 0;
  for (double t = 0; t < p.duration(); t += 0.05) vmax = std::max(vmax, std::abs(p.stateAt(t).v));
  EXPECT_NEAR(vmax, lim.speed, 1e-9);
  EXPECT_NEAR(end.v, 0.0, 1e-9);
  // Mid first straight: on the line y = 1, heading 0.
  const RobotState mid = p.stateAt(5.0);
  EXPECT_NEAR(mid.pose.y, 1.0, 1e-12);
  EXPECT_GT(mid.pose.x, 1.0);
}

TEST(SimMotion, PanTiltRateLimitedAndKidnapInvisibleToPathPose) {
  MotionLimits lim;
  lim.ptu_rate = 0.5;
  Segment ptu;
  ptu.kind = Segment::Kind::Ptu;
  ptu.pan = 0.5;
  ptu.tilt = -0.2;
  ptu.ptu_wait = true;
  Kidnap k;
  k.enabled = true;
  k.time = 1.5;
  k.displacement = Pose2(2.0, 0.0, 0.0);
  const PathFollower p(Pose2(0, 0, kPi / 2), 0, 0, {ptu, straight(1.0)}, lim, k);
  EXPECT_NEAR(p.stateAt(0.5).pan, 0.25, 1e-9);
  EXPECT_NEAR(p.stateAt(0.5).tilt, -0.2, 1e-9);  // tilt arrived after 0.4 s
  EXPECT_NEAR(p.stateAt(1.0).pan, 0.5, 1e-9);
  EXPECT_NEAR(p.stateAt(1.0).pose.y, 0.0, 1e-12);  // robot waits for the head
  const RobotState end = p.stateAt(p.duration());
  EXPECT_NEAR(end.path_pose.y, 1.0, 1e-9);  // what the wheels did
  EXPECT_NEAR(end.pose.y, 3.0, 1e-9);       // carried 2 m along its heading (+y)
}

TEST(SimOdometry, PerfectModelEqualsTruth) {
  const PathFollower p(Pose2(0, 0, 0), 0, 0, {straight(2.0), turn(1.0), straight(-1.0)},
                       MotionLimits());
  const Pose2 o = runOdometry(p, OdometryErrorOptions::perfect(), 3);
  const Pose2 t = p.stateAt(p.duration()).pose;
  EXPECT_NEAR(o.x, t.x, 1e-6);
  EXPECT_NEAR(o.y, t.y, 1e-6);
  EXPECT_NEAR(angleDiff(o.theta, t.theta), 0.0, 1e-9);
}

TEST(SimOdometry, HallwayRunDriftsAboutOneMetre) {
  // 23 m straight at the thesis speed with the default error model, over 20 seeds.
  MotionLimits lim;
  lim.speed = 0.5;  // speed does not change a distance-based model; keeps the test fast
  const PathFollower p(Pose2(0, 0, 0), 0, 0, {straight(23.0)}, lim);
  std::vector<double> err;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Pose2 o = runOdometry(p, OdometryErrorOptions(), seed);
    err.push_back(std::hypot(o.x - 23.0, o.y));
  }
  const double mean = std::accumulate(err.begin(), err.end(), 0.0) / err.size();
  double var = 0;
  for (double e : err) var += (e - mean) * (e - mean);
  EXPECT_GT(mean, 0.6);
  EXPECT_LT(mean, 1.5);
  EXPECT_GT(std::sqrt(var / err.size()), 0.01);  // seeds differ
  // Same seed, same drift.
  const Pose2 a = runOdometry(p, OdometryErrorOptions(), 5),
              b = runOdometry(p, OdometryErrorOptions(), 5);
  EXPECT_DOUBLE_EQ(a.x, b.x);
  EXPECT_DOUBLE_EQ(a.y, b.y);
}

TEST(SimOdometry, RandomWalkGrowsWithSqrtDistance) {
  OdometryErrorOptions o = OdometryErrorOptions::perfect();
  o.trans_noise = 0.02;
  auto spread = [&](double L) {
    double s2 = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      OdometryModel m(o, 1000 + i);
      for (int k = 0; k < 100; ++k) m.step(L / 100, 0, 0);
      s2 += (m.pose().x - L) * (m.pose().x - L);
    }
    return std::sqrt(s2 / n);
  };
  EXPECT_NEAR(spread(4.0), 0.02 * 2.0, 0.006);
  EXPECT_NEAR(spread(16.0), 0.02 * 4.0, 0.012);
  OdometryErrorOptions bad;
  bad.slip_rate = -1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(SimPeople, WalksBackAndForthWithSwingingLegs) {
  PersonSpec s;
  s.path = {Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 0)};
  s.speed = 1.0;
  EXPECT_NEAR(personStateAt(s, 2.0).p.x(), 2.0, 1e-12);
  const PersonState back = personStateAt(s, 5.0);
  EXPECT_NEAR(back.p.x(), 3.0, 1e-12);
  EXPECT_NEAR(std::abs(angleDiff(back.heading, kPi)), 0.0, 1e-12);
  const auto a = personParts(s, personStateAt(s, 0.375)),
             b = personParts(s, personStateAt(s, 1.125));  // gait phases pi/2, 3pi/2
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 6u);
  // The first part is a leg: its axis direction changes with the gait (slanted edges).
  const Eigen::Vector3d la = a[0].pose.linear().col(2), lb = b[0].pose.linear().col(2);
  EXPECT_GT(std::acos(std::min(1.0, la.dot(lb))), 0.1);
  // The head tops out near the person's height.
  double top = 0;
  for (const Part& p : a)
    top = std::max(top, p.pose.translation().z() + (p.kind == Part::Kind::Sphere ? p.r0 : 0.0));
  EXPECT_NEAR(top, s.height, 0.08);
  PersonSpec bad = s;
  bad.path.pop_back();
  EXPECT_THROW(bad.validate("people[0]"), std::invalid_argument);
}

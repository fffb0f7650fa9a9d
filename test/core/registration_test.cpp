// Hill-climbing registration (thesis step 7): converges to a known offset from +-25 cm, in 2D
// (heading given) and 3D; the wall constraint refuses a correction across a wall; the covariance
// is sane (floored, positive definite, anisotropic when one wall's edges alone are seen).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <memory>
#include <random>

#include "edgeloc/core/localizer.h"
#include "edgeloc/core/registration.h"
#include "edgeloc/core/synthetic_scenes.h"

using namespace edgeloc;

namespace {
struct Fixture {
  std::shared_ptr<const GlobalMap> map;
  std::shared_ptr<const FastScorer> scorer;
  std::shared_ptr<const Registrar> reg;
  explicit Fixture(const GlobalMap& m) {
    map = std::make_shared<const GlobalMap>(m);
    scorer = std::make_shared<const FastScorer>(*map, ScoreGridOptions());
    reg = std::make_shared<const Registrar>(map, scorer, RegistrationOptions());
  }
};
}  // namespace

TEST(Registration, ConvergesFrom25cm2DAnd3D) {
  Fixture f(synthetic::corridor(20.0, 2.4, 11));
  std::mt19937 rng(5);
  synthetic::ViewOptions noisy;
  synthetic::ViewOptions exact = noisy;
  exact.noise = 0.0;
  exact.clutter = 0;
  exact.dropout = 0.0;
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Pose2 truth;
    ASSERT_TRUE(synthetic::randomPose(*f.map, noisy, rng, 5, &truth));
    const double dx = (trial % 2 ? 0.25 : -0.25), dy = (trial % 3 == 0 ? 0.25 : -0.2);
    const Pose2 pred(truth.x + dx, truth.y + dy, truth.theta);
    const Pose2 pred3(pred.x, pred.y, truth.theta + deg2rad(trial % 2 ? 3.0 : -3.0));
    // Exact points: the known offset is recovered to the final step.
    const auto clean = synthetic::view(*f.map, truth, exact, rng);
    const RegistrationResult c2 = f.reg->register2D(clean, pred, truth.theta, 1e-4);
    EXPECT_NEAR(c2.pose.x, truth.x, 0.011) << trial;
    EXPECT_NEAR(c2.pose.y, truth.y, 0.011) << trial;
    EXPECT_DOUBLE_EQ(c2.pose.theta, wrapAngle(truth.theta));
    EXPECT_TRUE(c2.heading_fixed);
    EXPECT_GT(c2.iterations, 0);
    const RegistrationResult c3 = f.reg->register3D(clean, pred3);
    EXPECT_NEAR(c3.pose.x, truth.x, 0.011) << trial;
    EXPECT_NEAR(c3.pose.y, truth.y, 0.011) << trial;
    EXPECT_NEAR(angleDiff(c3.pose.theta, truth.theta), 0.0, deg2rad(0.3)) << trial;
    EXPECT_FALSE(c3.heading_fixed);
    // Noisy points with clutter and drop-outs: the optimum scores at least as well as the truth
    // and lies near it.
    const auto pts = synthetic::view(*f.map, truth, noisy, rng);
    const RegistrationResult r2 = f.reg->register2D(pts, pred, truth.theta, 1e-4);
    EXPECT_GE(r2.score, f.scorer->score(pts, truth) - 0.01) << trial;
    EXPECT_LT((r2.pose.translation() - truth.translation()).norm(), 0.04) << trial;
    const RegistrationResult r3 = f.reg->register3D(pts, pred3);
    EXPECT_GE(r3.score, f.scorer->score(pts, truth) - 0.01) << trial;
    // 5 to 8 points, one or two of them clutter: in 3D the optimum of so few points may sit a few
    // centimetres and degrees off the truth (it still scores at least as well).
    EXPECT_LT((r3.pose.translation() - truth.translation()).norm(), 0.12) << trial;
    EXPECT_NEAR(angleDiff(r3.pose.theta, truth.theta), 0.0, deg2rad(3.0)) << trial;
    EXPECT_GT(r3.score, f.scorer->score(pts, pred3));
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

TEST(Registration, CorrectionAcrossAWallIsRefused) {
  // A wall at x = 0; the robot is truly at x = +0.1 but predicted at x = -0.1 (behind the wall).
  GlobalMap m;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(2.1, 1.0), Eigen::Vector2d(3.1, -1.0),
                                   Eigen::Vector2d(2.6, 0.4), Eigen::Vector2d(3.5, 0.9)}) {
    MapEdge e;
    e.p = p;
    m.edges.push_back(e);
  }
  const Pose2 truth(0.1, 0.0, 0.0), pred(-0.1, 0.0, 0.0);
  std::vector<FloorPoint> pts;
  for (const auto& e : m.edges) {
    FloorPoint fp;
    fp.p = truth.inverse() * e.p;
    pts.push_back(fp);
  }
  {
    Fixture open(m);
    const auto r = open.reg->register2D(pts, pred, 0.0, 1e-4);
    EXPECT_NEAR(r.pose.x, 0.1, 0.02) << "without the wall the match is found";
    EXPECT_EQ(r.rejected_wall, 0);
  }
  MapWall w;
  w.a = {0.0, -5.0};
  w.b = {0.0, 5.0};
  m.walls.push_back(w);
  Fixture walled(m);
  const auto r2 = walled.reg->register2D(pts, pred, 0.0, 1e-4);
  EXPECT_LT(r2.pose.x, 0.0) << "the correction would cross the wall";
  EXPECT_GT(r2.rejected_wall, 0);
  const auto r3 = walled.reg->register3D(pts, pred);
  EXPECT_LT(r3.pose.x, 0.0);
  EXPECT_TRUE(segmentCrossesWalls(m.walls, {-0.1, 0}, {0.1, 0}));
  EXPECT_FALSE(segmentCrossesWalls(m.walls, {0.1, 0}, {0.3, 0}));
}

namespace {
// Eigenvalue ratio (major / minor) of the x, y block.
double anisotropy(const Eigen::Matrix3d& C) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C.topLeftCorner<2, 2>());
  return es.eigenvalues()[1] / es.eigenvalues()[0];
}
}  // namespace

TEST(Registration, CovarianceSanity) {
  // One wall's edges only: a row of door frames along y = 1 ahead-left of the robot.
  GlobalMap wall;
  for (double x : {1.3, 2.2, 2.9, 3.8}) {
    MapEdge e;
    e.p = {x, 1.0};
    wall.edges.push_back(e);
  }
  // Edges all around the robot.
  GlobalMap room;
  for (int k = 0; k < 8; ++k) {
    MapEdge e;
    const double a = k * kPi / 4 + 0.2, r = 1.5 + 0.3 * (k % 3);
    e.p = {r * std::cos(a), r * std::sin(a)};
    room.edges.push_back(e);
  }
  auto points = [](const GlobalMap& g) {
    std::vector<FloorPoint> pts;
    for (const auto& e : g.edges) {
      FloorPoint fp;
      fp.p = e.p;
      pts.push_back(fp);
    }
    return pts;
  };
  Fixture fw(wall), fr(room);
  const Pose2 id;
  const Eigen::Matrix3d Cw = fw.reg->covariance(points(wall), id, false, 0.0);
  const Eigen::Matrix3d Cr = fr.reg->covariance(points(room), id, false, 0.0);
  for (const auto* C : {&Cw, &Cr}) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(*C);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    const double res = ScoreGridOptions().fast_resolution;
    EXPECT_GE((*C)(0, 0), res * res);
    EXPECT_GE((*C)(1, 1), res * res);
    EXPECT_LT(std::sqrt((*C)(0, 0)), 0.1);  // a good match is metres-sharp
  }
  EXPECT_GT(anisotropy(Cw), 3.0) << Cw;
  EXPECT_LT(anisotropy(Cr), 2.0) << Cr;
  // More matched edges: a tighter estimate.
  const double tr_room = Cr(0, 0) + Cr(1, 1), tr_wall = Cw(0, 0) + Cw(1, 1);
  EXPECT_LT(tr_room, 2.0 * tr_wall);
  // With the heading fixed, theta's variance is the heading's (plus the floor).
  const Eigen::Matrix3d C2 = fr.reg->covariance(points(room), id, true, 1e-4);
  EXPECT_NEAR(C2(2, 2), 1e-4 + std::pow(RegistrationOptions().cov_floor_theta, 2), 1e-12);
  EXPECT_EQ(C2(0, 2), 0.0);
  // Nothing matched: capped, not infinite.
  std::vector<FloorPoint> far(3);
  far[0].p = {30, 30};
  far[1].p = {31, 30};
  far[2].p = {30, 31};
  const Eigen::Matrix3d Cf = fr.reg->covariance(far, id, false, 0.0);
  EXPECT_TRUE(Cf.allFinite());
  EXPECT_GT(Cf(0, 0), 1.0);
}

TEST(Registration, ValidateNamesField) {
  RegistrationOptions o;
  o.step_final = 0.5;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step_final"), std::string::npos);
  }
}

// Mapper (issue 16): the path and the vertical edges of a corridor learned together from a
// synthetic drive with a systematically wrong odometry (distance scale and heading drift, as a
// B21's), stereo-like point noise, a walking person, one-off clutter and missed detections.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "edgeloc/core/mapper.h"

using namespace edgeloc;

namespace {

// A closed corridor, 2 m wide, from x = -1 to `end`.
GlobalMap corridorPlan(double end = 15.0) {
  GlobalMap m;
  m.name = "synthetic_corridor";
  const Eigen::Vector2d a(-1, 0), b(end, 0), c(end, 2), d(-1, 2);
  m.walls = {{a, b}, {b, c}, {c, d}, {d, a}};
  return m;
}

// Door-frame-like edges along both walls (a pair 8 cm apart every 1.4 m).
std::vector<Eigen::Vector2d> trueEdges(int doors = 10) {
  std::vector<Eigen::Vector2d> e;
  for (int i = 0; i < doors; ++i) {
    const double x = 0.4 + 1.4 * i;
    e.emplace_back(x, 0.0);
    e.emplace_back(x + 0.08, 0.0);
    e.emplace_back(x + 0.7, 2.0);
  }
  return e;
}

struct MappingDrive {
  double scale_error = 0.02;    // odometry reads 2 % too far
  double heading_bias = 0.004;  // [rad/m]
  double length = 12.0;         // [m]
  bool person = true;
  bool clutter = true;
  unsigned seed = 7;
  int doors = 10;  // trueEdges(doors)
};

struct SimRun {
  std::vector<LocalMap> locals;
  std::vector<Pose2> odom, truth;
  std::vector<HeadingObs> headings;
  std::vector<Eigen::Vector2d> person_track;
};

// Frames every 5 cm along y = 1 from x = 0.5; the camera 0.1 m ahead of base_link looking
// forward (+-0.5 rad, 0.5-4.5 m); each edge detected with probability 0.8, with a stereo-like
// covariance (range std 0.4 % of r^2, bearing std 1.5 mrad).
SimRun simulate(const MappingDrive& d) {
  SimRun run;
  std::mt19937 rng(d.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto edges = trueEdges(d.doors);
  Pose2 odom(0, 0, 0);
  const double step = 0.05;
  const int frames = static_cast<int>(d.length / step);
  for (int k = 0; k <= frames; ++k) {
    const Pose2 truth(0.5 + k * step, 1.0, 0.0);
    if (k > 0) {
      const double ds = step * (1.0 + d.scale_error);
      odom = odom * Pose2(ds, 0.0, d.heading_bias * step + 0.0005 * n01(rng));
    }
    LocalMap lm;
    lm.stamp = 1.0 + k * 0.33;
    ViewCone v;
    v.origin = Eigen::Vector2d(0.1, 0.0);
    v.yaw = 0.0;
    v.half_fov = 0.5;
    v.min_depth = 0.5;
    v.max_depth = 4.5;
    lm.views.push_back(v);
    auto observe = [&](const Eigen::Vector2d& w, float span) {
      const Eigen::Vector2d b = truth.inverse() * w;
      if (!v.contains(b)) return;
      const Eigen::Vector2d rel = b - v.origin;
      const double r = rel.norm(), bearing = std::atan2(rel.y(), rel.x());
      const double sr = 0.004 * r * r, sb = 0.0015;
      const Eigen::Vector2d ur(std::cos(bearing), std::sin(bearing)), ut(-ur.y(), ur.x());
      FloorPoint p;
      p.p = b + ur * sr * n01(rng) + ut * r * sb * n01(rng);
      p.cov = sr * sr * ur * ur.transpose() + (r * sb) * (r * sb) * ut * ut.transpose();
      p.height_span = span;  // [m] as seen
      lm.points.push_back(p);
    };
    for (const auto& e : edges)
      if (u01(rng) < 0.8) observe(e, 2.0f);
    if (d.person) {
      // Walks towards the robot at 0.8 m/s along y = 1.5, from x = 14.
      const Eigen::Vector2d pp(14.0 - 0.8 * (lm.stamp - 1.0), 1.5);
      run.person_track.push_back(pp);
      observe(pp, 1.7f);  // as tall as a door frame: only its motion gives it away
    }
    if (d.clutter)
      observe(truth * Eigen::Vector2d(1.0 + 3.0 * u01(rng), -0.8 + 1.6 * u01(rng)), 2.0f);
    HeadingObs h;
    h.stamp = lm.stamp;
    h.heading = 0.003 * n01(rng);
    h.variance = 0.003 * 0.003;
    h.valid = true;
    run.locals.push_back(lm);
    run.odom.push_back(odom);
    run.truth.push_back(truth);
    run.headings.push_back(h);
  }
  return run;
}

double nearest(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& set) {
  double best = 1e9;
  for (const auto& q : set) best = std::min(best, (p - q).norm());
  return best;
}

Mapper runMapper(const SimRun& run, const MapperOptions& o = MapperOptions(),
                 double plan_end = 15.0) {
  Mapper m(corridorPlan(plan_end), o);
  m.setStart(Pose2(0.5, 1.0, 0.0), Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal(), run.odom[0]);
  for (std::size_t k = 0; k < run.locals.size(); ++k)
    m.addLocalMap(run.locals[k], run.odom[k], run.headings[k]);
  m.finish();
  return m;
}

}  // namespace

TEST(Mapper, LearnsTheEdgesAndThePathFromADriftingOdometry) {
  const SimRun run = simulate(MappingDrive());
  const Mapper m = runMapper(run);
  const auto edges = trueEdges();
  // Every accepted edge is a true one, within 3 sigma of its own covariance (edges seen only from
  // afar are less sure); most true edges that were in view are found.
  int accepted = 0;
  std::vector<double> errors;
  for (const LearnedEdge& e : m.edges()) {
    if (!e.accepted) continue;
    ++accepted;
    const double sigma = std::sqrt(e.cov.eigenvalues().real().maxCoeff());
    errors.push_back(nearest(e.p, edges));
    EXPECT_LT(errors.back(), std::max(0.02, 3.0 * sigma))
        << e.p.transpose() << " sightings " << e.sightings << " sigma " << sigma;
    EXPECT_GE(e.sightings, m.options().min_sightings);
    EXPECT_GE(e.baseline, m.options().min_baseline);
  }
  int seen = 0, found = 0;
  for (const auto& t : edges) {
    if (t.x() > 0.5 + 12.0 + 4.0 || t.x() < 1.1) continue;  // never in range
    ++seen;
    double best = 1e9;
    for (const LearnedEdge& e : m.edges())
      if (e.accepted) best = std::min(best, (e.p - t).norm());
    if (best < 0.06) ++found;
  }
  EXPECT_GE(found, 0.8 * seen) << found << " of " << seen;
  EXPECT_LE(accepted, found + 1);
  std::sort(errors.begin(), errors.end());
  ASSERT_FALSE(errors.empty());
  EXPECT_LT(errors[errors.size() / 2], 0.015);
  // The path: the odometry alone is 24 cm long and bends 2.7 deg by the end.
  double max_err = 0.0;
  for (const auto& [t, pose] : m.path()) {
    const int k = static_cast<int>(std::lround((t - 1.0) / 0.33));
    ASSERT_GE(k, 0);
    max_err = std::max(max_err, (pose.translation() - run.truth[k].translation()).norm());
  }
  EXPECT_LT(max_err, 0.04);
  // The distance scale of the odometry is found: it reads 2 % long.
  EXPECT_NEAR(m.stats().odom_scale, 1.0 / 1.02, 0.004);
}

TEST(Mapper, AWalkingPersonAndOneOffClutterStayOutOfTheMap) {
  const SimRun run = simulate(MappingDrive());
  const Mapper m = runMapper(run);
  for (const LearnedEdge& e : m.edges()) {
    if (!e.accepted) continue;
    EXPECT_GT(nearest(e.p, run.person_track), 0.05) << "person learned at " << e.p.transpose();
    const double sigma = std::sqrt(e.cov.eigenvalues().real().maxCoeff());
    EXPECT_LT(nearest(e.p, trueEdges()), std::max(0.02, 3.0 * sigma))
        << "clutter learned at " << e.p.transpose();
  }
}

TEST(Mapper, WithoutTheScaleUnknownTheAlongTrackErrorStays) {
  // The same drive with the scale held at 1: the path is worse (what the scale unknown buys).
  const SimRun run = simulate(MappingDrive());
  MapperOptions fixed;
  fixed.odom_scale_sigma = 0.0;
  const Mapper a = runMapper(run), b = runMapper(run, fixed);
  auto maxErr = [&](const Mapper& m) {
    double e = 0.0;
    for (const auto& [t, pose] : m.path()) {
      const int k = static_cast<int>(std::lround((t - 1.0) / 0.33));
      e = std::max(e, (pose.translation() - run.truth[k].translation()).norm());
    }
    return e;
  };
  EXPECT_LT(maxErr(a), maxErr(b));
  EXPECT_DOUBLE_EQ(b.stats().odom_scale, 1.0);
}

TEST(Mapper, WallsHoldTheLateralPositionWithoutEdges) {
  // No edges at all, a heading that drifts (no vanishing point): the walls' junction lines keep
  // the robot in the middle of the corridor; the odometry bends 0.1 rad over the drive.
  MappingDrive d;
  d.person = d.clutter = false;
  d.heading_bias = 0.01;
  SimRun run = simulate(d);
  for (std::size_t k = 0; k < run.locals.size(); ++k) {
    LocalMap& lm = run.locals[k];
    lm.points.clear();
    run.headings[k].valid = false;
    const Pose2& t = run.truth[k];
    // Both floor-wall junctions 1-3 m ahead, seen in base_link.
    for (double wy : {0.0, 2.0}) {
      WallSegment w;
      w.a = t.inverse() * Eigen::Vector2d(t.x + 1.0, wy);
      w.b = t.inverse() * Eigen::Vector2d(t.x + 3.0, wy);
      const Eigen::Vector2d dir = (w.b - w.a).normalized();
      w.normal = Eigen::Vector2d(-dir.y(), dir.x());
      if (w.normal.dot(w.a - lm.views[0].origin) < 0) w.normal = -w.normal;
      w.sigma_normal = 0.01;
      w.sigma_along = 0.1;
      w.cov = 1e-4 * w.normal * w.normal.transpose() + 0.01 * dir * dir.transpose();
      w.group = 1;
      w.stereo_checked = true;
      w.observations = 2;
      lm.walls.push_back(w);
    }
  }
  MapperOptions o;
  o.min_sightings = 2;
  Mapper m(corridorPlan(), o);
  m.setStart(Pose2(0.5, 1.0, 0.0), Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal(), run.odom[0]);
  for (std::size_t k = 0; k < run.locals.size(); ++k)
    m.addLocalMap(run.locals[k], run.odom[k], run.headings[k]);
  m.finish();
  EXPECT_GT(m.stats().wall_factors, 50u);
  double max_lat = 0.0;
  for (const auto& [t, pose] : m.path()) {
    const int k = static_cast<int>(std::lround((t - 1.0) / 0.33));
    max_lat = std::max(max_lat, std::abs(pose.y - run.truth[k].y));
  }
  EXPECT_LT(max_lat, 0.03);
}

TEST(Mapper, FinishDuringTheRunKeepsTheResult) {
  // The Mapping nodelet solves every few keyframes for rviz (finish() during the run): the map
  // at the end is as good as from one finish() at the end.
  const SimRun run = simulate(MappingDrive());
  const Mapper once = runMapper(run);
  Mapper m(corridorPlan());
  m.setStart(Pose2(0.5, 1.0, 0.0), Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal(), run.odom[0]);
  std::size_t accepted_mid = 0;
  for (std::size_t k = 0; k < run.locals.size(); ++k)
    if (m.addLocalMap(run.locals[k], run.odom[k], run.headings[k]) &&
        m.stats().keyframes % 10 == 0) {
      m.finish();
      accepted_mid = std::max(accepted_mid, m.stats().accepted);
    }
  EXPECT_GT(accepted_mid, 0u);
  m.finish();
  const auto edges = trueEdges();
  std::size_t accepted = 0;
  for (const LearnedEdge& e : m.edges()) {
    if (!e.accepted) continue;
    ++accepted;
    const double sigma = std::sqrt(e.cov.eigenvalues().real().maxCoeff());
    EXPECT_LT(nearest(e.p, edges), std::max(0.02, 3.0 * sigma)) << e.p.transpose();
  }
  EXPECT_GE(accepted + 2, once.stats().accepted);
  EXPECT_LE(accepted, once.stats().accepted + 2);
  EXPECT_EQ(m.path().size(), once.path().size());
}

TEST(Mapper, ALongCorridorKeepsItsEdges) {
  // 70 m without an end wall in view, a loop or an edge seen from both ends: the path's drift
  // since the start grows (the marginals say so), the edges' own precision does not, and the far
  // half of the corridor is learned as well as the near one.
  MappingDrive d;
  d.length = 70.0;
  d.doors = 52;
  const SimRun run = simulate(d);
  const Mapper m = runMapper(run, MapperOptions(), 75.0);
  const auto edges = trueEdges(d.doors);
  int near_found = 0, near_seen = 0, far_found = 0, far_seen = 0;
  for (const auto& t : edges) {
    if (t.x() < 1.1 || t.x() > 0.5 + d.length + 4.0) continue;
    const bool far = t.x() > 35.0;
    ++(far ? far_seen : near_seen);
    for (const LearnedEdge& e : m.edges())
      if (e.accepted && (e.p - t).norm() < 0.08) {
        ++(far ? far_found : near_found);
        break;
      }
  }
  EXPECT_GE(near_found, 0.8 * near_seen) << near_found << " of " << near_seen;
  EXPECT_GE(far_found, 0.8 * far_seen) << far_found << " of " << far_seen;
  double far_marginal = 0.0;
  for (const LearnedEdge& e : m.edges()) {
    if (!e.accepted) continue;
    EXPECT_LE(e.local_sigma, m.options().max_sigma);
    if (e.p.x() > 60.0)
      far_marginal = std::max(far_marginal, std::sqrt(e.cov.eigenvalues().real().maxCoeff()));
  }
  // The marginal of the far edges holds the along-track drift; it is reported, not a reason to
  // drop them.
  EXPECT_GT(far_marginal, 0.0);
}

TEST(Mapper, RefusesWhatItCannotUse) {
  EXPECT_THROW(Mapper bad(GlobalMap{}, MapperOptions{}), std::invalid_argument);  // no walls
  Mapper m(corridorPlan());
  LocalMap lm;
  lm.stamp = 1.0;
  EXPECT_THROW(m.addLocalMap(lm, Pose2()), std::logic_error);  // before setStart
  m.setStart(Pose2(0.5, 1, 0), Eigen::Matrix3d::Identity() * 1e-4, Pose2());
  EXPECT_THROW(m.setStart(Pose2(std::nan(""), 1, 0), Eigen::Matrix3d::Identity(), Pose2()),
               std::invalid_argument);
  // The start check the shells (build_map, the Mapping nodelet) run before reading the drive.
  EXPECT_EQ(Mapper::startProblem(corridorPlan(), Pose2(0.5, 1, 0)), "");
  EXPECT_NE(Mapper::startProblem(corridorPlan(), Pose2(500, 1, 0)).find("outside the plan"),
            std::string::npos);
  EXPECT_NE(Mapper::startProblem(corridorPlan(), Pose2(0.5, 1, 90)).find("radians, not degrees"),
            std::string::npos);
  EXPECT_TRUE(m.addLocalMap(lm, Pose2()));
  lm.stamp = 0.5;
  EXPECT_THROW(m.addLocalMap(lm, Pose2(1, 0, 0)), std::invalid_argument);  // older stamp
  lm.stamp = 2.0;
  EXPECT_THROW(m.addLocalMap(lm, Pose2(std::nan(""), 0, 0)), std::invalid_argument);
  EXPECT_FALSE(m.addLocalMap(lm, Pose2(0.01, 0, 0)));  // too little motion: no keyframe
  m.finish();
  EXPECT_TRUE(m.map().edges.empty());
  EXPECT_EQ(m.map().walls.size(), 4u);
}

TEST(Mapper, OptionsAreValidated) {
  auto refused = [](auto set, const char* field) {
    MapperOptions o;
    set(o);
    try {
      o.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  MapperOptions().validate();
  refused([](MapperOptions& o) { o.keyframe_distance = 0; }, "keyframe_distance");
  refused([](MapperOptions& o) { o.keyframe_angle = -1; }, "keyframe_angle");
  refused([](MapperOptions& o) { o.odom_xy_per_m = std::nan(""); }, "odom_xy_per_m");
  refused([](MapperOptions& o) { o.odom_scale_sigma = 0.9; }, "odom_scale_sigma");
  refused([](MapperOptions& o) { o.heading_gate = 1.0; }, "heading_gate");
  refused([](MapperOptions& o) { o.max_range = 0.2; }, "max_range");
  refused([](MapperOptions& o) { o.association_gate = 0; }, "association_gate");
  refused([](MapperOptions& o) { o.iterations = 0; }, "iterations");
  refused([](MapperOptions& o) { o.min_sightings = 1; }, "min_sightings");
  refused([](MapperOptions& o) { o.max_sigma = 0; }, "max_sigma");
  refused([](MapperOptions& o) { o.min_detection_ratio = 1.5; }, "min_detection_ratio");
}

// Live tuning of the Localizer (Localizer::setOptions, docs/live_tuning.md): after tracked cycles
// on a synthetic corridor, new options keep the state, the pose, its covariance, the hypothesis
// bank and the retroactive correction, and the next cycles still track; an invalid value is
// refused with nothing changed; a change the running localizer cannot take (it is built into a
// grid) is refused naming the key as not live-tunable.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "edgeloc/core/localizer.h"
#include "edgeloc/core/synthetic_scenes.h"

using namespace edgeloc;

namespace {

using synthetic::wideView;

MatureMap mature(const GlobalMap& map, const Pose2& truth, double stamp, std::mt19937& rng) {
  MatureMap m = synthetic::matureView(map, truth, wideView(), rng, stamp);
  synthetic::addHeading(m, truth);
  return m;
}

// What setOptions must keep: the state, every hypothesis (id, pose, covariance, weight,
// counters), the retroactive correction and the map-change candidates.
struct Snapshot {
  LocalizerState state;
  std::vector<std::uint32_t> ids;
  std::vector<Pose2> poses;
  std::vector<Eigen::Matrix3d> covs;
  std::vector<double> weights;
  std::vector<unsigned> ages;
  Pose2 map_to_odom;
  std::size_t candidates = 0;
  std::uint64_t cycles = 0;
};

Snapshot snapshot(const Localizer& loc) {
  Snapshot s;
  s.state = loc.state();
  for (const auto& h : loc.hypotheses().hypotheses()) {
    s.ids.push_back(h.id);
    s.poses.push_back(h.track.pose());
    s.covs.push_back(h.track.covariance());
    s.weights.push_back(h.log_weight);
    s.ages.push_back(h.age);
  }
  s.map_to_odom = loc.correction().mapToOdom();
  s.candidates = loc.mapChanges().candidates().size();
  s.cycles = loc.diagnostics().cycles;
  return s;
}

void expectSame(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.state, b.state);
  ASSERT_EQ(a.ids, b.ids);
  for (std::size_t i = 0; i < a.ids.size(); ++i) {
    EXPECT_EQ(a.poses[i].x, b.poses[i].x);
    EXPECT_EQ(a.poses[i].y, b.poses[i].y);
    EXPECT_EQ(a.poses[i].theta, b.poses[i].theta);
    EXPECT_EQ(a.covs[i], b.covs[i]);
    EXPECT_EQ(a.weights[i], b.weights[i]);
    EXPECT_EQ(a.ages[i], b.ages[i]);
  }
  EXPECT_EQ(a.map_to_odom.x, b.map_to_odom.x);
  EXPECT_EQ(a.map_to_odom.y, b.map_to_odom.y);
  EXPECT_EQ(a.map_to_odom.theta, b.map_to_odom.theta);
  EXPECT_EQ(a.candidates, b.candidates);
  EXPECT_EQ(a.cycles, b.cycles);
}

// The Localizer tracking a robot driven along a 20 m corridor with drifting odometry.
struct Drive {
  GlobalMap map = synthetic::corridor(20.0, 2.4, 31);
  Localizer loc{map};
  std::mt19937 rng{7};
  Pose2 truth{2.0, 1.1, 0.0}, odom{0.0, 0.0, 0.0};
  double t = 0.0;
  Drive() { loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 0.01, odom); }
  // `n` cycles of 0.3 m; returns how many were published as tracked within 8 cm.
  int drive(int n) {
    int good = 0;
    for (int k = 0; k < n; ++k) {
      const LocalizationResult r = loc.update(mature(map, truth, t, rng), odom);
      if (r.pose_valid && r.state == LocalizerState::Tracking &&
          (r.pose.translation() - truth.translation()).norm() < 0.08)
        ++good;
      const Pose2 step(0.3, 0.0, k % 6 < 3 ? 0.01 : -0.01);
      truth = truth * step;
      odom = odom * Pose2(step.x * 1.03, 0.0, step.theta + deg2rad(0.2));
      t += 1.0;
    }
    return good;
  }
};

std::string refusal(Localizer& loc, const LocalizerOptions& o) {
  try {
    loc.setOptions(o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LocalizerLive, ChangedOptionsKeepThePoseAndTheBankAndTrackingGoesOn) {
  Drive run;
  ASSERT_EQ(run.drive(10), 10);
  const Snapshot before = snapshot(run.loc);
  ASSERT_EQ(before.state, LocalizerState::Tracking);
  ASSERT_GE(before.ids.size(), 1u);

  LocalizerOptions o = run.loc.options();
  o.tracker.odom_noise_xy = 0.08;
  o.tracker.measurement_floor_xy = 0.03;
  o.tracker.innovation_gate = 20.0;
  o.lost_score = 0.25;
  o.global_check_period = 5;
  o.covariance_floor_xy = 0.03;
  o.model.detection_probability = 0.6;
  o.model.clutter_density = 0.3;
  o.hypotheses.kidnap_prior = 1e-6;
  o.hypotheses.fault_tolerance = 2;
  run.loc.setOptions(o);
  expectSame(before, snapshot(run.loc));
  EXPECT_DOUBLE_EQ(run.loc.options().tracker.odom_noise_xy, 0.08);
  EXPECT_DOUBLE_EQ(run.loc.options().tracker.innovation_gate, 20.0);
  EXPECT_EQ(run.loc.options().global_check_period, 5u);
  EXPECT_DOUBLE_EQ(run.loc.model().options().detection_probability, 0.6);
  EXPECT_DOUBLE_EQ(run.loc.model().options().clutter_density, 0.3);
  EXPECT_DOUBLE_EQ(run.loc.hypotheses().options().kidnap_prior, 1e-6);
  EXPECT_EQ(run.loc.hypotheses().options().fault_tolerance, 2u);
  // The model still takes the Localizer's heading floor and map axes (as the constructor).
  EXPECT_DOUBLE_EQ(run.loc.model().options().min_heading_std, o.min_heading_std);

  // The next cycles continue from the kept pose: no new search, no lost event.
  EXPECT_EQ(run.drive(10), 10);
  EXPECT_EQ(run.loc.state(), LocalizerState::Tracking);
  EXPECT_EQ(run.loc.diagnostics().lost_events, 0u);
  EXPECT_EQ(run.loc.diagnostics().recoveries, 0u);
  // Twice as many kidnap checks per cycle from the change on: 10 / 10 + 10 / 5.
  EXPECT_GE(run.loc.diagnostics().kidnap_checks, 3u);
}

TEST(LocalizerLive, InvalidValueRefusedNamingTheFieldAndNothingChanges) {
  Drive run;
  ASSERT_EQ(run.drive(6), 6);
  const Snapshot before = snapshot(run.loc);
  const LocalizerOptions running = run.loc.options();

  LocalizerOptions o = running;
  o.tracker.innovation_gate = 30.0;     // valid, but part of a refused change
  o.model.detection_probability = 1.5;  // must be in (0, 1)
  std::string what = refusal(run.loc, o);
  EXPECT_NE(what.find("detection_probability"), std::string::npos) << what;

  o = running;
  o.lost_score = 0.2;
  o.switch_posterior = 0.0005;  // below ambiguous_posterior 0.001
  what = refusal(run.loc, o);
  EXPECT_NE(what.find("switch_posterior"), std::string::npos) << what;

  o = running;
  o.hypotheses.fault_tolerance = 20;
  what = refusal(run.loc, o);
  EXPECT_NE(what.find("fault_tolerance"), std::string::npos) << what;

  expectSame(before, snapshot(run.loc));
  EXPECT_DOUBLE_EQ(run.loc.options().tracker.innovation_gate, running.tracker.innovation_gate);
  EXPECT_DOUBLE_EQ(run.loc.options().lost_score, running.lost_score);
  EXPECT_DOUBLE_EQ(run.loc.model().options().detection_probability,
                   running.model.detection_probability);
  EXPECT_EQ(run.loc.hypotheses().options().fault_tolerance, running.hypotheses.fault_tolerance);
  EXPECT_EQ(run.drive(6), 6);
}

TEST(LocalizerLive, GridOptionsAreRefusedAsNotLiveTunableNamingTheKey) {
  Drive run;
  ASSERT_EQ(run.drive(4), 4);
  const Snapshot before = snapshot(run.loc);
  const LocalizerOptions running = run.loc.options();
  struct Case {
    const char* key;
    void (*change)(LocalizerOptions&);
  };
  const Case cases[] = {
      {"score.sigma_global", [](LocalizerOptions& o) { o.score.sigma_global = 0.08; }},
      {"score.max_building_size", [](LocalizerOptions& o) { o.score.max_building_size = 900; }},
      {"registration.window_xy", [](LocalizerOptions& o) { o.registration.window_xy = 0.5; }},
      {"global.resolution", [](LocalizerOptions& o) { o.global.resolution = 0.1; }},
      {"changes.promote_after", [](LocalizerOptions& o) { o.changes.promote_after = 5; }},
      {"model.robot_radius", [](LocalizerOptions& o) { o.model.robot_radius = 0.25; }},
      {"model.door_close_radius", [](LocalizerOptions& o) { o.model.door_close_radius = 0.4; }},
      {"model.free_space_resolution",
       [](LocalizerOptions& o) { o.model.free_space_resolution = 0.1; }},
  };
  for (const Case& c : cases) {
    LocalizerOptions o = running;
    o.tracker.odom_noise_xy = 0.07;  // a live change in the same call is not applied either
    c.change(o);
    const std::string what = refusal(run.loc, o);
    EXPECT_NE(what.find(c.key), std::string::npos) << c.key << ": " << what;
    EXPECT_NE(what.find("not live-tunable"), std::string::npos) << what;
  }
  expectSame(before, snapshot(run.loc));
  EXPECT_DOUBLE_EQ(run.loc.options().tracker.odom_noise_xy, running.tracker.odom_noise_xy);
  EXPECT_DOUBLE_EQ(run.loc.model().options().robot_radius, running.model.robot_radius);
  EXPECT_EQ(run.drive(4), 4);
  // The same options again are no change at all (what the nodelet's first callback sends).
  run.loc.setOptions(running);
  EXPECT_EQ(run.drive(2), 2);
}

TEST(LocalizerLive, SearchingBankOfTwinPlacesIsKeptAcrossAChange) {
  // A point-symmetric corridor: the global search holds both twin places and cannot commit.
  const GlobalMap map = synthetic::corridor(12.0, 2.4, 8, true);
  Localizer loc(map);
  std::mt19937 rng(4);
  synthetic::ViewOptions vo = wideView();
  vo.clutter = 0;
  vo.dropout = 0.0;
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 6, &truth));
  auto view = [&](double t) {
    MatureMap m;
    m.stamp = t;
    m.maps_merged = 3;
    m.points = synthetic::view(map, truth, vo, rng);
    m.views.assign(2, synthetic::viewCone(vo));
    return m;
  };
  Pose2 odom;
  ASSERT_GE(loc.update(view(0.0), odom).hypotheses, 2);
  const Snapshot before = snapshot(loc);
  ASSERT_EQ(before.state, LocalizerState::GlobalSearch);

  LocalizerOptions o = loc.options();
  o.commit_posterior = 0.99;
  o.global_confirm_cycles = 4;
  o.hypotheses.prune_log_ratio = 20.0;
  o.model.position_sigma = 0.04;
  loc.setOptions(o);
  expectSame(before, snapshot(loc));

  // Still searching on the same two places: they are followed, not searched afresh.
  const Pose2 step(0.3, 0.0, 0.0);
  if (!map.crossesWall(truth.translation(), (truth * step).translation())) {
    truth = truth * step;
    odom = odom * step;
  }
  const LocalizationResult r = loc.update(view(1.0), odom);
  EXPECT_EQ(r.state, LocalizerState::GlobalSearch) << r.message;
  EXPECT_EQ(r.hypotheses, 2);
  EXPECT_EQ(loc.diagnostics().global_searches, 1u) << "the bank was searched afresh";
  EXPECT_EQ(loc.hypotheses().hypotheses().front().id, before.ids.front());
}

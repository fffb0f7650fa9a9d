// Score grids (thesis eq. 1, 2, 6): the literal grid product (reference) and the fast blurred-grid
// sampling agree: same ranking of candidate poses, proportional values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "edgeloc/core/localizer.h"
#include "edgeloc/core/score_grid.h"
#include "edgeloc/core/synthetic_scenes.h"

using namespace edgeloc;

TEST(ScoreGrid, GaussianPeakAndWidth) {
  GlobalMap m;
  MapEdge e;
  e.p = {1.0, 2.0};
  m.edges.push_back(e);
  ScoreGridOptions o;
  const FloatGrid g = globalScoreGrid(m, o);
  EXPECT_NEAR(g.getResolution(), 0.01, 1e-12);
  // Cell centres are half a cell off the edge; bilinear sampling at the edge recovers ~10.
  EXPECT_NEAR(sampleBilinear(g, 1.0, 2.0), 10.0, 0.15);
  EXPECT_NEAR(sampleBilinear(g, 1.0 + o.sigma_global, 2.0), 10.0 * std::exp(-0.5), 0.15);
  EXPECT_NEAR(sampleBilinear(g, 1.5, 2.0), 0.0, 1e-6);
  float mx = 0;
  for (size_t j = 0; j < g.getSizeY(); ++j)
    for (size_t i = 0; i < g.getSizeX(); ++i) mx = std::max(mx, *g.cellByIndex(i, j));
  EXPECT_LE(mx, 10.0f);
}

TEST(ScoreGrid, ValidateNamesField) {
  ScoreGridOptions o;
  o.sigma_local = -1;
  try {
    o.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sigma_local"), std::string::npos) << e.what();
  }
}

TEST(ScoreGrid, ReferenceAndFastAgree) {
  const GlobalMap map = synthetic::corridor(15.0, 2.4, 7);
  ScoreGridOptions o;
  const FloatGrid global = globalScoreGrid(map, o);
  const FastScorer fast(map, o);
  std::mt19937 rng(3);
  synthetic::ViewOptions vo;
  vo.clutter = 1;
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 6, &truth));
  const auto pts = synthetic::view(map, truth, vo, rng);
  ASSERT_GE(pts.size(), 4u);
  std::vector<double> ref, fst;
  std::vector<Pose2> cands;
  for (double dx : {-0.12, -0.05, 0.0, 0.03, 0.1})
    for (double dy : {-0.1, -0.04, 0.0, 0.06})
      for (double dt : {-2.0, 0.0, 1.5})
        cands.emplace_back(truth.x + dx, truth.y + dy, truth.theta + deg2rad(dt));
  for (const auto& c : cands) {
    ref.push_back(referenceScore(global, pts, c, o));
    fst.push_back(fast.score(pts, c));
  }
  // Same best candidate and same ranking of clearly different candidates.
  const size_t ir = std::max_element(ref.begin(), ref.end()) - ref.begin();
  const size_t iff = std::max_element(fst.begin(), fst.end()) - fst.begin();
  EXPECT_EQ(ir, iff);
  int discordant = 0, pairs = 0;
  for (size_t i = 0; i < cands.size(); ++i)
    for (size_t j = i + 1; j < cands.size(); ++j) {
      if (std::abs(fst[i] - fst[j]) < 0.01) continue;
      ++pairs;
      if ((ref[i] - ref[j]) * (fst[i] - fst[j]) < 0) ++discordant;
    }
  EXPECT_GT(pairs, 100);
  EXPECT_EQ(discordant, 0);
  // Proportional values: both are normalised, so the ratio is close to 1.
  for (size_t i = 0; i < cands.size(); ++i)
    if (fst[i] > 0.05) {
      EXPECT_NEAR(ref[i] / fst[i], 1.0, 0.05) << i;
    }
  // And the true pose matches most of the local score mass.
  EXPECT_GT(fast.score(pts, truth), 0.6);
}

TEST(ScoreGrid, LocalGridForDisplay) {
  std::vector<FloorPoint> pts(2);
  pts[0].p = {1.0, 0.0};
  pts[1].p = {2.0, 1.0};
  pts[1].score = 5.0f;
  const FloatGrid g = localScoreGrid(pts, ScoreGridOptions());
  EXPECT_NEAR(sampleBilinear(g, 1.0, 0.0), 10.0, 0.15);
  EXPECT_NEAR(sampleBilinear(g, 2.0, 1.0), 5.0, 0.1);
}

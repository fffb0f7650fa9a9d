// Branch-and-bound global search: exact (equals brute force on the leaf score), finds the true
// pose from anywhere on a non-symmetric map, flags the symmetric corridor as ambiguous.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "edgeloc/core/global_search.h"
#include "edgeloc/core/localizer.h"
#include "edgeloc/core/synthetic_scenes.h"

using namespace edgeloc;

namespace {
struct Stack {
  std::shared_ptr<const GlobalMap> map;
  std::shared_ptr<const FastScorer> scorer;
  std::shared_ptr<const Registrar> reg;
  std::shared_ptr<const GlobalSearcher> search;
  Stack(const GlobalMap& m, bool refine, GlobalSearchOptions go = GlobalSearchOptions()) {
    map = std::make_shared<const GlobalMap>(m);
    scorer = std::make_shared<const FastScorer>(*map, ScoreGridOptions());
    reg = std::make_shared<const Registrar>(map, scorer, RegistrationOptions());
    search = std::make_shared<const GlobalSearcher>(map, refine ? reg : nullptr, go);
  }
};
using synthetic::wideView;
}  // namespace

TEST(GlobalSearch, BranchAndBoundIsExact) {
  const GlobalMap map = synthetic::corridor(6.0, 2.4, 21);
  GlobalSearchOptions go;
  go.depth = 4;
  Stack s(map, false, go);
  std::mt19937 rng(2);
  const auto vo = wideView();
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 5, &truth));
  const auto pts = synthetic::view(map, truth, vo, rng);
  SearchRegion region = SearchRegion::wholeMap(map, 0.3);
  region.angle_centers = {truth.theta + 0.01, truth.theta + 1.3};
  region.angle_half_width = deg2rad(2.0);
  const GlobalSearchResult r = s.search->search(pts, region);
  ASSERT_TRUE(r.found);
  // Brute force over every leaf of the same discretisation.
  double best = 0.0;
  const double res = go.resolution;
  const Eigen::Vector4d b = mapExtent(map);
  const Pose2 h = r.hypotheses[0].pose;  // a leaf: the lattice is h + k res
  const int kx0 = static_cast<int>(std::ceil((b[0] - 0.3 - h.x) / res));
  const int kx1 = static_cast<int>(std::floor((b[2] + 0.3 - h.x) / res));
  const int ky0 = static_cast<int>(std::ceil((b[1] - 0.3 - h.y) / res));
  const int ky1 = static_cast<int>(std::floor((b[3] + 0.3 - h.y) / res));
  for (double c : region.angle_centers)
    for (int k = -2; k <= 2; ++k)
      for (int ky = ky0; ky <= ky1; ++ky)
        for (int kx = kx0; kx <= kx1; ++kx)
          best = std::max(best, s.search->leafScore(pts, Pose2(h.x + kx * res, h.y + ky * res,
                                                               c + k * go.angular_step)));
  EXPECT_NEAR(r.hypotheses[0].score, best, 1e-6);
  // The bound pruned most of the leaves.
  const double all_leaves = 10.0 * ((b[2] - b[0] + 0.6) / res) * ((b[3] - b[1] + 0.6) / res);
  EXPECT_LT(static_cast<double>(r.nodes), all_leaves);
}

TEST(GlobalSearch, FindsTruePoseFromAnywhereOnNonSymmetricMap) {
  const GlobalMap map = synthetic::corridor(15.0, 2.4, 4);
  Stack s(map, true);
  std::mt19937 rng(9);
  const auto vo = wideView();
  int ok = 0, n = 0;
  for (int i = 0; i < 8; ++i) {
    Pose2 truth;
    ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 7, &truth));
    const auto pts = synthetic::view(map, truth, vo, rng);
    const GlobalSearchResult r = s.search->search(pts, SearchRegion::wholeMap(map, 0.3));
    ++n;
    ASSERT_TRUE(r.found) << i;
    const bool right = (r.pose.translation() - truth.translation()).norm() < 0.1 &&
                       std::abs(angleDiff(r.pose.theta, truth.theta)) < deg2rad(2.0);
    EXPECT_TRUE(right) << i << ": truth " << truth.x << " " << truth.y << " " << truth.theta
                       << " found " << r.pose.x << " " << r.pose.y << " " << r.pose.theta;
    EXPECT_FALSE(r.ambiguous) << i;
    ok += right;
  }
  EXPECT_EQ(ok, n);
}

TEST(GlobalSearch, HeadingRestrictsAngles) {
  const GlobalMap map = synthetic::corridor(15.0, 2.4, 4);
  Stack s(map, true);
  std::mt19937 rng(10);
  const auto vo = wideView();
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 7, &truth));
  const auto pts = synthetic::view(map, truth, vo, rng);
  // The heading observation is only known modulo 90 deg.
  const double obs = wrapToManhattan(truth.theta + deg2rad(0.5));
  const GlobalSearchResult r =
      s.search->search(pts, SearchRegion::wholeMapWithHeading(map, 0.3, obs, deg2rad(3.0)));
  ASSERT_TRUE(r.found);
  EXPECT_LT((r.pose.translation() - truth.translation()).norm(), 0.1);
  const GlobalSearchResult full = s.search->search(pts, SearchRegion::wholeMap(map, 0.3));
  EXPECT_LT(r.nodes, full.nodes);
}

TEST(GlobalSearch, SymmetricCorridorIsAmbiguous) {
  const double L = 12.0, W = 2.4;
  const GlobalMap map = synthetic::corridor(L, W, 8, true);
  Stack s(map, true);
  std::mt19937 rng(4);
  auto vo = wideView();
  vo.clutter = 0;
  vo.dropout = 0.0;
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 6, &truth));
  const auto pts = synthetic::view(map, truth, vo, rng);
  const GlobalSearchResult r = s.search->search(pts, SearchRegion::wholeMap(map, 0.3));
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.ambiguous);
  ASSERT_GE(r.hypotheses.size(), 2u);
  const Pose2 mirror(L - truth.x, W - truth.y, truth.theta + kPi);
  auto near = [](const Pose2& a, const Pose2& b) {
    return (a.translation() - b.translation()).norm() < 0.15 &&
           std::abs(angleDiff(a.theta, b.theta)) < deg2rad(2);
  };
  const Pose2 h0 = r.hypotheses[0].pose, h1 = r.hypotheses[1].pose;
  EXPECT_TRUE((near(h0, truth) && near(h1, mirror)) || (near(h1, truth) && near(h0, mirror)))
      << h0.x << " " << h0.y << " / " << h1.x << " " << h1.y;
}

TEST(GlobalSearch, PoseBehindAWallIsRefused) {
  // Edges seen from inside a room must not be matched from outside through its wall.
  GlobalMap m;
  const std::vector<Eigen::Vector2d> pts_map = {{2, 1}, {3, -1}, {2.5, 0.4}, {3.6, 0.8}};
  for (const auto& p : pts_map) {
    MapEdge e;
    e.p = p;
    m.edges.push_back(e);
  }
  MapWall w;
  w.a = {1.0, -5.0};
  w.b = {1.0, 5.0};
  m.walls.push_back(w);
  Stack s(m, true);
  std::vector<FloorPoint> pts;
  for (const auto& p : pts_map) {
    FloorPoint fp;
    fp.p = p - Eigen::Vector2d(0.5, 0.0);  // as seen from (0.5, 0): behind the wall
    pts.push_back(fp);
  }
  EXPECT_GT(s.search->occludedFraction(pts, Pose2(0.5, 0, 0)), 0.9);
  const auto r = s.search->search(pts, SearchRegion::around(Pose2(0.5, 0, 0), 0.3, 0.05));
  EXPECT_FALSE(r.found);
}

TEST(GlobalSearch, ValidateNamesField) {
  GlobalSearchOptions o;
  o.candidate_ratio = 0.95;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("candidate_ratio"), std::string::npos);
  }
}

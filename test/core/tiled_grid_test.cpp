// Bounded memory for big buildings (issue 13): the sparse score grids hold exactly the values of
// the dense grids they replaced (cell for cell, sample for sample, on a small map), their memory
// follows the edges rather than the bounding box, and a map beyond the building-size bound is
// refused naming the stray coordinate.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <random>
#include <string>

#include "edgeloc/core/global_search.h"
#include "edgeloc/core/localizer.h"
#include "edgeloc/core/score_grid.h"
#include "edgeloc/core/synthetic_scenes.h"
#include "edgeloc/core/tiled_grid.h"

using namespace edgeloc;

namespace {

std::vector<Eigen::Vector2d> edgePoints(const GlobalMap& m) {
  std::vector<Eigen::Vector2d> p;
  for (const auto& e : m.edges) p.push_back(e.p);
  return p;
}

// The dense max grids of the branch-and-bound search as GlobalSearcher built them before
// issue 13 (level d over the padded base grid), for the equivalence test.
std::vector<std::vector<float>> denseLevels(const FloatGrid& g, int depth, int* stride_out) {
  const int w = static_cast<int>(g.getSizeX()), h = static_cast<int>(g.getSizeY());
  const int pad = (1 << depth) - 1, stride = w + pad, rows = h + pad;
  std::vector<std::vector<float>> levels(depth + 1);
  levels[0].assign(static_cast<std::size_t>(stride) * rows, 0.0f);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      levels[0][(i + pad) + static_cast<std::size_t>(j + pad) * stride] = *g.cellByIndex(i, j);
  for (int d = 1; d <= depth; ++d) {
    const int off = 1 << (d - 1);
    const auto& p = levels[d - 1];
    auto& v = levels[d];
    v.assign(p.size(), 0.0f);
    for (int jj = 0; jj < rows; ++jj)
      for (int ii = 0; ii < stride; ++ii) {
        auto at = [&](int a, int b) -> float {
          return (a < stride && b < rows) ? p[a + static_cast<std::size_t>(b) * stride] : 0.0f;
        };
        v[ii + static_cast<std::size_t>(jj) * stride] =
            std::max(std::max(at(ii, jj), at(ii + off, jj)),
                     std::max(at(ii, jj + off), at(ii + off, jj + off)));
      }
  }
  *stride_out = stride;
  return levels;
}

}  // namespace

TEST(TiledGrid, NegativeIndicesAndAbsentTiles) {
  TiledGrid g(-1.0, 1.0, -1.0, 1.0, 0.01);
  EXPECT_EQ(g.sizeX(), 200);
  EXPECT_EQ(g.at(-40, 7), 0.0f);
  EXPECT_EQ(g.tileCount(), 0u);
  g.cell(-40, 7) = 3.0f;
  g.cell(-33, -1) = 4.0f;
  g.cell(100, 150) = 5.0f;
  EXPECT_EQ(g.at(-40, 7), 3.0f);
  EXPECT_EQ(g.at(-33, -1), 4.0f);
  EXPECT_EQ(g.at(100, 150), 5.0f);
  EXPECT_EQ(g.at(-39, 7), 0.0f);
  EXPECT_EQ(g.tileCount(), 3u);
  // Many tiles: the index grows and keeps every tile.
  for (int k = 0; k < 5000; ++k) g.cell(k * 32, -k * 32) = static_cast<float>(k);
  for (int k = 0; k < 5000; ++k) ASSERT_EQ(g.at(k * 32, -k * 32), static_cast<float>(k));
  EXPECT_EQ(TiledGrid::floorTile(-1), -1);
  EXPECT_EQ(TiledGrid::floorTile(-32), -1);
  EXPECT_EQ(TiledGrid::floorTile(-33), -2);
  EXPECT_EQ(TiledGrid::floorTile(31), 0);
}

TEST(TiledGrid, FastScorerEqualsTheDenseGridExactly) {
  const GlobalMap map = synthetic::corridor(15.0, 2.4, 7);
  ScoreGridOptions o;
  const FastScorer fast(map, o);
  const std::vector<Eigen::Vector2d> pts = edgePoints(map);
  const std::vector<float> s(pts.size(), static_cast<float>(o.max_score));
  // The dense grid the scorer held before issue 13.
  const FloatGrid dense = gaussianGrid(pts, s, o.combinedSigma(), o.fast_resolution,
                                       o.cutoff_sigmas, mapExtent(map), o.margin);
  const TiledGrid& t = fast.grid();
  ASSERT_EQ(t.sizeX(), static_cast<int>(dense.getSizeX()));
  ASSERT_EQ(t.sizeY(), static_cast<int>(dense.getSizeY()));
  EXPECT_EQ(t.xMin(), dense.getXMin());
  EXPECT_EQ(t.yMin(), dense.getYMin());
  std::size_t nonzero = 0;
  for (int j = 0; j < t.sizeY(); ++j)
    for (int i = 0; i < t.sizeX(); ++i) {
      const float d = *dense.cellByIndex(i, j);
      ASSERT_EQ(t.at(i, j), d) << "cell " << i << ", " << j;
      nonzero += d != 0.0f;
    }
  EXPECT_GT(nonzero, 1000u);
  // The tiles hold only a part of the dense grid.
  EXPECT_LT(t.tileCount() * TiledGrid::kTileCells, dense.getSizeX() * dense.getSizeY());
  // Samples and scores: bit-identical.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> X(dense.getXMin() - 0.5, dense.getXMax() + 0.5),
      Y(dense.getYMin() - 0.5, dense.getYMax() + 0.5);
  for (int k = 0; k < 20000; ++k) {
    const double x = X(rng), y = Y(rng);
    ASSERT_EQ(fast.at({x, y}), sampleBilinear(dense, x, y)) << x << ", " << y;
  }
  for (const auto& e : map.edges) EXPECT_NEAR(fast.at(e.p), 10.0, 0.2);
  const FloatGrid back = toDense(t);
  for (int j = 0; j < t.sizeY(); ++j)
    for (int i = 0; i < t.sizeX(); ++i) ASSERT_EQ(*back.cellByIndex(i, j), t.at(i, j));
}

TEST(TiledGrid, GlobalSearchMaxGridsEqualTheDenseOnesExactly) {
  const GlobalMap map0 = synthetic::corridor(12.0, 2.4, 11);
  const auto map = std::make_shared<const GlobalMap>(map0);
  for (int depth : {3, 6}) {
    GlobalSearchOptions go;
    go.depth = depth;
    const GlobalSearcher gs(map, nullptr, go);
    const std::vector<Eigen::Vector2d> pts = edgePoints(map0);
    const std::vector<float> s(pts.size(), 10.0f);
    const FloatGrid base = gaussianGrid(pts, s, go.sigma, go.resolution, 4.0, mapExtent(map0),
                                        go.margin + 4.0 * go.sigma);
    int stride = 0;
    const auto levels = denseLevels(base, depth, &stride);
    const int w = static_cast<int>(base.getSizeX()), h = static_cast<int>(base.getSizeY());
    ASSERT_EQ(gs.baseWidth(), w);
    ASSERT_EQ(gs.baseHeight(), h);
    const int pad = gs.padding();
    for (int d = 0; d <= depth; ++d)
      for (int j = -pad - 3; j < h + 3; ++j)
        for (int i = -pad - 3; i < w + 3; ++i) {
          const bool inside = i >= -pad && j >= -pad && i < w && j < h;
          const float want =
              inside ? levels[d][(i + pad) + static_cast<std::size_t>(j + pad) * stride] : 0.0f;
          ASSERT_EQ(gs.maxGridValue(d, i, j), want)
              << "depth " << depth << " level " << d << " cell " << i << ", " << j;
        }
  }
}

TEST(TiledGrid, MemoryFollowsTheEdgesNotTheBoundingBox) {
  // Two rooms 400 m apart: the dense grids of the same map were 400 m x 40 m at 1 cm and 5 cm
  // (about 1.6 GB for the scorer alone, 0.5 GB for the search); the tiled ones hold only the
  // places near the edges.
  GlobalMap far = synthetic::corridor(10.0, 2.4, 3);
  const GlobalMap room = synthetic::corridor(10.0, 2.4, 4);
  for (auto e : room.edges) {
    e.p += Eigen::Vector2d(400.0, 30.0);
    far.edges.push_back(e);
  }
  for (auto w : room.walls) {
    w.a += Eigen::Vector2d(400.0, 30.0);
    w.b += Eigen::Vector2d(400.0, 30.0);
    far.walls.push_back(w);
  }
  const Localizer loc(far);
  EXPECT_LT(loc.scorer().memoryBytes(), 40u * 1000 * 1000);
  EXPECT_LT(loc.globalSearcher().memoryBytes(), 40u * 1000 * 1000);
  EXPECT_NEAR(loc.scorer().at(far.edges.back().p), 10.0, 0.2);
}

TEST(TiledGrid, AStrayCoordinateIsRefusedByName) {
  GlobalMap m = synthetic::corridor(10.0, 2.4, 3);
  MapEdge stray;
  stray.p = {-1e5, 1.0};
  m.edges.insert(m.edges.begin() + 2, stray);
  try {
    const Localizer loc(m);
    FAIL() << "a map 1e5 m wide was accepted";
  } catch (const std::exception& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("edges[2].p = (-100000, 1)"), std::string::npos) << w;
    EXPECT_NE(w.find("max_building_size"), std::string::npos) << w;
  }
  // The bound is an option; raised, the same map loads in little memory (sparse grids).
  LocalizerOptions o;
  o.score.max_building_size = 2e5;
  const Localizer loc(m, o);
  EXPECT_LT(loc.scorer().memoryBytes() + loc.globalSearcher().memoryBytes(), 40u * 1000 * 1000);
  o.score.max_building_size = 0.0;
  EXPECT_THROW(o.score.validate(), std::invalid_argument);
}

TEST(TiledGrid, MapFileBeyondTheBoundIsRefusedWithFileAndKey) {
  const std::string path = ::testing::TempDir() + "/edgeloc_stray_map.yaml";
  {
    std::ofstream f(path);
    f << "name: stray\nedges:\n  - {p: [1.0, 1.0]}\n  - {p: [2.0, 1.0]}\n  - {p: [3.0, 1.0]}\n"
         "walls:\n  - {a: [0.0, 0.0], b: [5.0, 0.0]}\n  - {a: [0.0, 2.0], b: [15000.0, 2.0]}\n";
  }
  try {
    loadGlobalMapYaml(path);
    FAIL() << "a 15 km wall was accepted";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(path + ": walls[1].b = (15000, 2)"), std::string::npos) << w;
  }
  EXPECT_NO_THROW(loadGlobalMapYaml(path, 20000.0));
}

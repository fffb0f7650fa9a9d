// Global map: derivation on a tiny hand-made world with known corners, survey perturbation
// statistics, map.yaml round trip and validation, crossesWall.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <Eigen/Geometry>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/world.h"

using namespace edgeloc;
namespace fs = std::filesystem;

namespace {

// Two walls joined in an L (0.2 m thick; A along x visible on +y, B along y visible on -x), an
// open doorway in A with a 0.1 m x 0.02 m frame, a closed door in B and a 0.4 m pillar.
World tinyWorld() {
  World w;
  w.name = "tiny";
  Wall a;
  a.from = {0, 0};
  a.to = {4, 0};
  a.thickness = 0.2;
  a.visible = WallSide::kLeft;
  WallOpening o;
  o.at = 1.0;
  o.width = 1.0;
  o.frame_width = 0.1;
  o.frame_depth = 0.02;
  o.door = false;
  a.openings.push_back(o);
  Wall b;
  b.from = {4, 0};
  b.to = {4, 3};
  b.thickness = 0.2;
  b.visible = WallSide::kLeft;
  WallOpening d;
  d.at = 1.0;
  d.width = 0.8;
  d.frame_width = 0.0;  // no trim: only the jambs and the recessed panel
  d.door = true;
  d.door_recess = 0.05;
  d.door_thickness = 0.04;
  b.openings.push_back(d);
  w.walls = {a, b};
  Box p;
  p.kind = BoxKind::kPillar;
  p.center = {2, 2};
  p.size = {0.4, 0.4};
  p.height = 2.5;
  w.objects.push_back(p);
  Box chair;  // unmapped: must not appear
  chair.kind = BoxKind::kChair;
  chair.center = {1, 2};
  chair.size = {0.4, 0.4};
  w.unmapped.push_back(chair);
  w.validate();
  return w;
}

const MapEdge* findEdge(const GlobalMap& m, double x, double y, double tol = 1e-5) {
  for (const MapEdge& e : m.edges)
    if ((e.p - Eigen::Vector2d(x, y)).norm() < tol) return &e;
  return nullptr;
}

bool hasWall(const GlobalMap& m, Eigen::Vector2d a, Eigen::Vector2d b, double tol = 1e-5) {
  for (const MapWall& w : m.walls)
    if (((w.a - a).norm() < tol && (w.b - b).norm() < tol) ||
        ((w.a - b).norm() < tol && (w.b - a).norm() < tol))
      return true;
  return false;
}

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("edgeloc_gm_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

}  // namespace

TEST(GlobalMapDerivation, TinyWorldCornersExactly) {
  const GlobalMap m = deriveGlobalMap(tinyWorld());
  // Expected vertical edges, on visible faces (A's face y = 0.1, B's face x = 3.9):
  const std::vector<std::pair<Eigen::Vector2d, std::string>> expected = {
      {{0.0, 0.1}, "wall_corner"},   // A's free end, face side
      {{0.0, -0.1}, "wall_corner"},  // A's free end, back (seen round the end)
      {{0.9, 0.12}, "door_frame"},   // frame outer edge at face + frame depth (merged with the
                                     // concave corner 2 cm behind it)
      {{1.0, 0.12}, "door_frame"},   // frame inner edge
      {{1.0, -0.1}, "wall_corner"},  // the doorway's back corners (an open passage)
      {{2.0, -0.1}, "wall_corner"},
      {{2.0, 0.12}, "door_frame"},
      {{2.1, 0.12}, "door_frame"},
      {{3.9, 0.1}, "wall_corner"},  // inside corner of the L
      {{3.9, 1.0}, "wall_corner"},  // B's door jambs (face x = 3.9) ...
      {{3.95, 1.0}, "door"},        // ... and the panel 5 cm behind the face
      {{3.9, 1.8}, "wall_corner"},
      {{3.95, 1.8}, "door"},
      {{3.9, 3.0}, "wall_corner"},  // B's free end
      {{4.1, 3.0}, "wall_corner"},
      {{1.8, 1.8}, "pillar"},
      {{2.2, 1.8}, "pillar"},
      {{2.2, 2.2}, "pillar"},
      {{1.8, 2.2}, "pillar"},
  };
  for (const auto& [p, src] : expected) {
    const MapEdge* e = findEdge(m, p.x(), p.y());
    ASSERT_NE(e, nullptr) << "missing edge at " << p.transpose();
    EXPECT_EQ(e->source, src) << "at " << p.transpose();
  }
  EXPECT_EQ(m.edges.size(), expected.size());
  // Not on the map: the outer corner of the L (both faces invisible), the centre lines, the chair.
  EXPECT_EQ(findEdge(m, 4.1, -0.1), nullptr);
  EXPECT_EQ(findEdge(m, 4.0, 0.0, 0.05), nullptr);
  EXPECT_EQ(findEdge(m, 0.8, 1.8, 0.05), nullptr);

  // Walls are the visible faces.
  EXPECT_TRUE(hasWall(m, {0.0, 0.1}, {0.9, 0.1}));
  EXPECT_TRUE(hasWall(m, {2.1, 0.1}, {3.9, 0.1}));
  EXPECT_TRUE(hasWall(m, {3.9, 0.1}, {3.9, 1.0}));
  EXPECT_TRUE(hasWall(m, {3.95, 1.0}, {3.95, 1.8}));  // the door panel
  EXPECT_TRUE(hasWall(m, {3.9, 1.8}, {3.9, 3.0}));
  EXPECT_TRUE(hasWall(m, {1.8, 1.8}, {2.2, 1.8}));
  // The invisible back of A (y = -0.1 beyond the doorway) and outside of B (x = 4.1) are not.
  for (const MapWall& w : m.walls) {
    EXPECT_FALSE(std::abs(w.a.y() + 0.1) < 1e-6 && std::abs(w.b.y() + 0.1) < 1e-6 &&
                 std::max(w.a.x(), w.b.x()) > 2.0 + 1e-6)
        << w.a.transpose() << " - " << w.b.transpose();
    EXPECT_FALSE(std::abs(w.a.x() - 4.1) < 1e-6 && std::abs(w.b.x() - 4.1) < 1e-6)
        << w.a.transpose() << " - " << w.b.transpose();
  }
}

TEST(GlobalMapDerivation, VisibilityAndOptions) {
  World w = tinyWorld();
  w.walls[1].visible = WallSide::kNone;
  const GlobalMap m = deriveGlobalMap(w);
  EXPECT_EQ(findEdge(m, 3.95, 1.0), nullptr);
  EXPECT_EQ(findEdge(m, 3.9, 1.0), nullptr);
  EXPECT_NE(findEdge(m, 1.8, 1.8), nullptr);
  // With no merging, the trim's concave corner on the face is an edge of its own.
  GlobalMapOptions opt;
  opt.merge_distance = 0.0;
  const GlobalMap all = deriveGlobalMap(tinyWorld(), opt);
  EXPECT_NE(findEdge(all, 0.9, 0.1), nullptr);
  EXPECT_EQ(all.edges.size(), deriveGlobalMap(tinyWorld()).edges.size() + 2);
  opt.merge_distance = -1;
  EXPECT_THROW(opt.validate(), std::invalid_argument);
}

TEST(GlobalMapPerturbation, Statistics) {
  GlobalMap m;
  m.name = "grid";
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 25; ++j) {
      MapEdge e;
      e.p = {0.5 * i, 0.5 * j};
      e.source = std::to_string(i * 25 + j);
      m.edges.push_back(e);
    }
  const std::vector<Eigen::Vector2d> c = {{0, 0}, {20, 0}, {20, 12}, {0, 12}};
  for (int i = 0; i < 4; ++i) m.walls.push_back({c[i], c[(i + 1) % 4]});

  SurveyPerturbation p;
  p.noise_sigma = 0.01;
  p.missing_fraction = 0.1;
  p.extra_fraction = 0.05;
  p.seed = 3;
  const GlobalMap q = perturbGlobalMap(m, p);
  EXPECT_EQ(q.edges.size(), 1000u - 100u + 50u);
  std::size_t extra = 0;
  double sum = 0, sum2 = 0;
  int n = 0;
  std::set<std::string> kept;
  for (const MapEdge& e : q.edges) {
    if (e.source == "extra") {
      ++extra;
      // On a wall, up to the survey noise.
      double d = 1e9;
      for (const MapWall& w : m.walls) {
        const Eigen::Vector2d ab = w.b - w.a;
        const double t = std::clamp((e.p - w.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        d = std::min(d, (w.a + t * ab - e.p).norm());
      }
      EXPECT_LT(d, 0.06);
      continue;
    }
    kept.insert(e.source);
    const Eigen::Vector2d diff = e.p - m.edges[std::stoi(e.source)].p;
    sum += diff.x() + diff.y();
    sum2 += diff.squaredNorm();
    n += 2;
  }
  EXPECT_EQ(extra, 50u);
  EXPECT_EQ(kept.size(), 900u);
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.001);
  // Joined walls stay joined, and moved by about sigma.
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(q.walls[i].b, q.walls[(i + 1) % 4].a);
    EXPECT_LT((q.walls[i].a - m.walls[i].a).norm(), 0.06);
    EXPECT_GT((q.walls[i].a - m.walls[i].a).norm(), 0.0);
  }
  // Deterministic for a seed, different for another.
  const GlobalMap q2 = perturbGlobalMap(m, p);
  ASSERT_EQ(q2.edges.size(), q.edges.size());
  for (std::size_t i = 0; i < q.edges.size(); ++i) EXPECT_EQ(q.edges[i].p, q2.edges[i].p);
  p.seed = 4;
  const GlobalMap q3 = perturbGlobalMap(m, p);
  bool differs = false;
  for (std::size_t i = 0; i < std::min(q.edges.size(), q3.edges.size()); ++i)
    differs = differs || q.edges[i].p != q3.edges[i].p;
  EXPECT_TRUE(differs);
  // No perturbation is the identity.
  const GlobalMap id = perturbGlobalMap(m, SurveyPerturbation{});
  ASSERT_EQ(id.edges.size(), m.edges.size());
  for (std::size_t i = 0; i < m.edges.size(); ++i) EXPECT_EQ(id.edges[i].p, m.edges[i].p);
  p.missing_fraction = 1.0;
  EXPECT_THROW(perturbGlobalMap(m, p), std::invalid_argument);
}

TEST(GlobalMapYaml, SaveLoadRoundTrip) {
  const GlobalMap m = deriveGlobalMap(tinyWorld());
  const std::string path = tempPath("map.yaml");
  saveGlobalMapYaml(path, m);
  const GlobalMap r = loadGlobalMapYaml(path);
  fs::remove(path);
  EXPECT_EQ(r.name, m.name);
  ASSERT_EQ(r.edges.size(), m.edges.size());
  ASSERT_EQ(r.walls.size(), m.walls.size());
  for (std::size_t i = 0; i < m.edges.size(); ++i) {
    EXPECT_NEAR((r.edges[i].p - m.edges[i].p).norm(), 0.0, 1e-9);
    EXPECT_EQ(r.edges[i].source, m.edges[i].source);
  }
  for (std::size_t i = 0; i < m.walls.size(); ++i) {
    EXPECT_NEAR((r.walls[i].a - m.walls[i].a).norm(), 0.0, 1e-9);
    EXPECT_NEAR((r.walls[i].b - m.walls[i].b).norm(), 0.0, 1e-9);
  }
}

TEST(GlobalMapYaml, BundledMapsMatchTheirWorlds) {
  std::set<std::string> sites;
  for (const auto& d : fs::directory_iterator(std::string(EDGELOC_SOURCE_DIR) + "/maps"))
    if (fs::exists(d.path() / "world.yaml")) sites.insert(d.path().filename().string());
  EXPECT_GE(sites.size(), 6u);
  for (const std::string& site : sites) {
    SCOPED_TRACE(site);
    const std::string dir = std::string(EDGELOC_SOURCE_DIR) + "/maps/" + site;
    const GlobalMap stored = loadGlobalMapYaml(dir + "/map.yaml");
    const GlobalMap derived = deriveGlobalMap(loadWorldYaml(dir + "/world.yaml"));
    ASSERT_EQ(stored.edges.size(), derived.edges.size()) << "re-run make_map (maps/README.md)";
    ASSERT_EQ(stored.walls.size(), derived.walls.size()) << "re-run make_map (maps/README.md)";
    for (std::size_t i = 0; i < stored.edges.size(); ++i)
      EXPECT_NEAR((stored.edges[i].p - derived.edges[i].p).norm(), 0.0, 1e-6);
  }
}

TEST(GlobalMapYaml, RefusesMalformedFiles) {
  struct Case {
    std::string text, key;
  };
  const std::vector<Case> cases = {
      {"edges: []\nwalls: []\n", "name"},
      {"name: x\nwalls: []\n", "edges"},
      {"name: x\nedges: [{p: [1, 2]}, {p: [1]}]\nwalls: []\n", "edges[1].p"},
      {"name: x\nedges: [{p: [1, .nan]}]\nwalls: []\n", "edges[0].p[1]"},
      {"name: x\nedges: [{p: [1, 2], sauce: a}]\nwalls: []\n", "edges[0].sauce"},
      {"name: x\nedges: []\nwalls: [{a: [0, 0], b: [0, 0]}]\n", "walls[0].b"},
      {"name: x\nedges: []\nwalls: [{a: [0, 0]}]\n", "walls[0].b"},
      {"name: x\nedges: []\nwalls: []\nwals: []\n", "wals"},
      {"name: x\nedges: [\n", "not valid YAML"},
  };
  const std::string path = tempPath("bad_map.yaml");
  for (const Case& c : cases) {
    std::ofstream(path) << c.text;
    try {
      loadGlobalMapYaml(path);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.key), std::string::npos) << "expected '" << c.key << "' in: " << msg;
    }
  }
  fs::remove(path);
  EXPECT_THROW(loadGlobalMapYaml("/nonexistent/map.yaml"), std::runtime_error);
}

TEST(GlobalMapGeometry, CrossesWallAndBounds) {
  const GlobalMap m = deriveGlobalMap(tinyWorld());
  EXPECT_TRUE(m.crossesWall({3.0, 1.0}, {3.0, -1.0}));   // through wall A
  EXPECT_FALSE(m.crossesWall({1.5, 1.0}, {1.5, -1.0}));  // through the open doorway
  EXPECT_TRUE(m.crossesWall({1.0, 2.0}, {3.0, 2.0}));    // through the pillar
  EXPECT_FALSE(m.crossesWall({1.0, 1.0}, {3.0, 1.5}));
  EXPECT_TRUE(m.crossesWall({3.0, 2.5}, {5.0, 2.5}));  // through wall B
  EXPECT_FALSE(m.crossesWall({1.0, 1.0}, {1.0, 1.0}));
  GlobalMap g;
  g.walls.push_back({{0, 0}, {1, 0}});
  EXPECT_TRUE(g.crossesWall({1.0, -1.0}, {1.0, 1.0}));  // touching the end counts
  EXPECT_FALSE(g.crossesWall({0.0, 0.5}, {1.0, 0.5}));  // parallel
  EXPECT_TRUE(g.crossesWall({0.5, 0.0}, {2.0, 0.0}));   // collinear overlap
  const Eigen::Vector4d b = m.bounds();
  EXPECT_NEAR(b[0], 0.0, 1e-9);
  EXPECT_NEAR(b[1], -0.1, 1e-9);
  EXPECT_NEAR(b[2], 4.1, 1e-9);
  EXPECT_NEAR(b[3], 3.0, 1e-9);
}

TEST(GlobalMapDerivation, DoorInAWallVisibleOnBothSides) {
  World w;
  w.name = "both";
  Wall a;
  a.from = {0, 0};
  a.to = {2, 0};
  a.thickness = 0.2;
  a.visible = WallSide::kBoth;
  WallOpening d;
  d.at = 0.5;
  d.width = 0.8;
  d.frame_width = 0.0;
  d.door = true;
  d.door_recess = 0.03;
  a.openings.push_back(d);
  w.walls = {a};
  w.validate();
  const GlobalMap m = deriveGlobalMap(w);
  // Jamb corners on both faces (the panel corners 3 cm behind them merge into them).
  for (double x : {0.0, 0.5, 1.3, 2.0})
    for (double y : {-0.1, 0.1}) EXPECT_NE(findEdge(m, x, y), nullptr) << x << ", " << y;
  EXPECT_EQ(m.edges.size(), 8u);
  // The panel is recessed 3 cm behind both faces.
  EXPECT_TRUE(hasWall(m, {0.5, 0.07}, {1.3, 0.07}));
  EXPECT_TRUE(hasWall(m, {0.5, -0.07}, {1.3, -0.07}));
  w.walls[0].openings[0].door_recess = 0.1;
  EXPECT_THROW(w.validate(), std::runtime_error);
}

// The derivation does not depend on how the building lies in the map frame: the tiny world turned
// about the origin every 15 degrees gives the same edges (turned) and walls, none shorter than
// 0.1 mm, and a map file that loads again. (Session 17: maps/angled_wing's 45 degree wing gave a
// wall of zero length, which the loader refused; BundledMapsMatchTheirWorlds catches that one.)
TEST(GlobalMapDerivation, TurnedWorldGivesTheTurnedMap) {
  const World w0 = tinyWorld();
  const GlobalMap m0 = deriveGlobalMap(w0);
  double length0 = 0.0;
  for (const MapWall& wall : m0.walls) length0 += (wall.b - wall.a).norm();
  for (double deg = -165.0; deg < 180.0; deg += 15.0) {
    SCOPED_TRACE(deg);
    const Eigen::Rotation2Dd R(deg2rad(deg));
    World w = w0;
    for (Wall& wall : w.walls) {
      wall.from = R * wall.from;
      wall.to = R * wall.to;
    }
    for (std::vector<Box>* boxes : {&w.objects, &w.unmapped})
      for (Box& b : *boxes) {
        b.center = R * b.center;
        b.yaw += R.angle();
      }
    w.validate();
    const GlobalMap m = deriveGlobalMap(w);
    ASSERT_EQ(m.edges.size(), m0.edges.size());
    for (const MapEdge& e : m0.edges) {
      const Eigen::Vector2d p = R * e.p;
      EXPECT_NE(findEdge(m, p.x(), p.y(), 1e-4), nullptr) << p.transpose();
    }
    EXPECT_EQ(m.walls.size(), m0.walls.size());
    double length = 0.0;
    for (const MapWall& wall : m.walls) {
      EXPECT_GE((wall.b - wall.a).norm(), 1e-4) << wall.a.transpose() << " " << wall.b.transpose();
      length += (wall.b - wall.a).norm();
    }
    EXPECT_NEAR(length, length0, 1e-3);
    const std::string path = tempPath("turned.yaml");
    saveGlobalMapYaml(path, m);
    EXPECT_NO_THROW(loadGlobalMapYaml(path));
    fs::remove(path);
  }
}

// World description loader: the bundled sites load and give plausible global maps and grids; every
// kind of malformed file is refused with a message naming the file and the key.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "edgeloc/core/wall_grid.h"
#include "edgeloc/core/world.h"

using namespace edgeloc;
namespace fs = std::filesystem;

namespace {

std::string site(const std::string& name) {
  return std::string(EDGELOC_SOURCE_DIR) + "/maps/" + name + "/world.yaml";
}

// A small valid world; tests break one thing in it.
const char* kGood = R"(name: tiny
ceiling: {height: 2.5}
walls:
  - from: [0, 0]
    to: [4, 0]
    thickness: 0.2
    visible: left
    surface: plaster
    openings:
      - {at: 1.0, width: 0.8}
      - {at: 2.5, width: 0.8, door: open}
  - {from: [4, 0], to: [4, 3], thickness: 0.2, visible: left}
objects:
  - {kind: pillar, center: [2, 2], size: [0.4, 0.4], height: 2.5}
unmapped:
  - {kind: chair, center: [1, 2], size: [0.4, 0.4], height: 0.9}
)";

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("edgeloc_world_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

 private:
  fs::path path_;
  static int counter_;
};
int TempDir::counter_ = 0;

std::string replaceOnce(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in the good world";
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

// Loads `text` from a temp file and expects a std::runtime_error whose message names the file and
// contains every one of `needles`.
void expectRefused(const std::string& text, const std::vector<std::string>& needles) {
  TempDir dir;
  const std::string path = dir.write("world.yaml", text);
  try {
    loadWorldYaml(path);
    FAIL() << "accepted a malformed world; expected an error containing " << needles[0];
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << "message does not name the file: " << msg;
    for (const auto& n : needles)
      EXPECT_NE(msg.find(n), std::string::npos) << "message lacks '" << n << "': " << msg;
  }
}

}  // namespace

TEST(World, GoodTinyWorldLoads) {
  TempDir dir;
  const World w = loadWorldYaml(dir.write("world.yaml", kGood));
  EXPECT_EQ(w.name, "tiny");
  ASSERT_EQ(w.walls.size(), 2u);
  EXPECT_EQ(w.walls[0].openings.size(), 2u);
  EXPECT_TRUE(w.walls[0].openings[0].door);
  EXPECT_FALSE(w.walls[0].openings[1].door);
  EXPECT_DOUBLE_EQ(w.walls[1].height, 2.5);  // defaults to the ceiling height
  EXPECT_EQ(w.walls[0].visible, WallSide::kLeft);
  EXPECT_EQ(w.walls[0].surface.texture, "plaster");
  EXPECT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.unmapped.size(), 1u);
  EXPECT_EQ(w.unmapped[0].kind, BoxKind::kChair);
}

TEST(World, BundledSitesLoadAndGiveRichGlobalMaps) {
  for (const std::string name : {"mmw4f", "office_l"}) {
    SCOPED_TRACE(name);
    const World w = loadWorldYaml(site(name));
    EXPECT_EQ(w.name, name);
    EXPECT_GE(w.walls.size(), 8u);
    EXPECT_GE(w.objects.size(), 8u);
    EXPECT_GE(w.unmapped.size(), 2u);
    EXPECT_GE(w.lights.size(), 5u);
    const GlobalMap m = deriveGlobalMap(w);
    EXPECT_GE(m.edges.size(), 80u);
    EXPECT_LE(m.edges.size(), 400u);
    EXPECT_GE(m.walls.size(), 50u);
    for (const MapEdge& e : m.edges) EXPECT_FALSE(e.source.empty());
    // Every edge lies inside the world's bounds.
    const Eigen::Vector4d wb = w.bounds();
    for (const MapEdge& e : m.edges) {
      EXPECT_GE(e.p.x(), wb[0] - 1e-9);
      EXPECT_LE(e.p.x(), wb[2] + 1e-9);
      EXPECT_GE(e.p.y(), wb[1] - 1e-9);
      EXPECT_LE(e.p.y(), wb[3] + 1e-9);
    }
    // The wall grid has occupied cells on the walls and mostly free space.
    const auto grid = makeWallGrid(m);
    const std::size_t occ = countOccupiedCells(grid);
    const std::size_t cells = static_cast<std::size_t>(grid.getSizeX()) * grid.getSizeY();
    EXPECT_GT(occ, 500u);
    EXPECT_LT(occ, cells / 4);
  }
}

TEST(World, Mmw4fCorridorHasEdgesEveryTwoMetresOnBothSides) {
  const GlobalMap m = deriveGlobalMap(loadWorldYaml(site("mmw4f")));
  // The main corridor: faces at y = 0 (x in [0, 10.5]) and y = 2 (x in [2, 10.5], west of it the
  // side corridor opens).
  for (double x0 = 0.0; x0 < 10.5; x0 += 2.0) {
    int south = 0, north = 0;
    for (const MapEdge& e : m.edges) {
      if (e.p.x() < x0 || e.p.x() >= x0 + 2.0) continue;
      if (std::abs(e.p.y()) < 0.2) ++south;
      if (std::abs(e.p.y() - 2.0) < 0.2) ++north;
    }
    EXPECT_GE(south, 1) << "no edge on the south wall in x [" << x0 << ", " << x0 + 2 << ")";
    if (x0 >= 2.0) {
      EXPECT_GE(north, 1) << "no edge on the north wall in x [" << x0 << ", " << x0 + 2 << ")";
    }
  }
  // Unmapped furniture is skipped: the chair at (4.8, 0.3) gives no edge near it.
  for (const MapEdge& e : m.edges) EXPECT_GT((e.p - Eigen::Vector2d(4.8, 0.3)).norm(), 0.2);
  // The thesis' paths do not cross a wall: the 23 m hallway run and the 14.5 m rectangle.
  EXPECT_FALSE(m.crossesWall({1.0, 1.0}, {12.0, 1.0}));
  const std::vector<Eigen::Vector2d> loop = {{11.1, 0.65}, {14.3, 0.65}, {14.3, 4.7}, {11.1, 4.7}};
  double perimeter = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const auto& a = loop[i];
    const auto& b = loop[(i + 1) % loop.size()];
    perimeter += (b - a).norm();
    EXPECT_FALSE(m.crossesWall(a, b)) << "loop side " << i;
  }
  EXPECT_NEAR(perimeter, 14.5, 0.01);
  // ...while leaving the corridor does.
  EXPECT_TRUE(m.crossesWall({5.0, 1.0}, {5.0, -1.0}));
}

// ---- malformed files: one test per kind of error ----

TEST(WorldMalformed, UnreadableFile) {
  try {
    loadWorldYaml("/nonexistent/edgeloc/world.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/edgeloc/world.yaml"), std::string::npos);
  }
}

TEST(WorldMalformed, NotYaml) {
  expectRefused("walls: [\n  - {from: [0, 0]\n", {"not valid YAML", "line"});
}

TEST(WorldMalformed, MissingKey) {
  expectRefused(replaceOnce(kGood, "{from: [4, 0], to: [4, 3],", "{to: [4, 3],"),
                {"walls[1].from", "missing"});
  expectRefused(replaceOnce(kGood, "name: tiny\n", ""), {"name", "missing"});
}

TEST(WorldMalformed, NegativeSize) {
  expectRefused(replaceOnce(kGood, "thickness: 0.2\n", "thickness: -0.2\n"),
                {"walls[0].thickness", "> 0"});
  expectRefused(
      replaceOnce(kGood, "size: [0.4, 0.4], height: 2.5", "size: [0.4, -0.4], height: 2.5"),
      {"objects[0].size[1]", "> 0"});
}

TEST(WorldMalformed, OpeningOutsideWall) {
  expectRefused(
      replaceOnce(kGood, "{at: 2.5, width: 0.8, door: open}", "{at: 2.5, width: 1.8, door: open}"),
      {"walls[0].openings[1].width", "past the wall"});
  expectRefused(replaceOnce(kGood, "{at: 1.0, width: 0.8}", "{at: 0.0, width: 0.8}"),
                {"walls[0].openings[0].at", "before the wall"});
}

TEST(WorldMalformed, OverlappingOpenings) {
  expectRefused(
      replaceOnce(kGood, "{at: 2.5, width: 0.8, door: open}", "{at: 1.7, width: 0.8, door: open}"),
      {"walls[0].openings[1].at", "overlaps openings[0]"});
}

TEST(WorldMalformed, UnknownTexture) {
  expectRefused(replaceOnce(kGood, "surface: plaster", "surface: plastre"),
                {"walls[0].surface", "unknown texture 'plastre'"});
}

TEST(WorldMalformed, BadColour) {
  expectRefused(replaceOnce(kGood, "surface: plaster", "surface: [0.5, 1.5, 0.2]"),
                {"walls[0].surface[1]", "[0, 1]"});
}

TEST(WorldMalformed, NonFiniteNumber) {
  expectRefused(replaceOnce(kGood, "center: [2, 2]", "center: [2, .nan]"),
                {"objects[0].center[1]", "finite"});
  expectRefused(replaceOnce(kGood, "center: [2, 2]", "center: [2, .inf]"),
                {"objects[0].center[1]", "finite"});
}

TEST(WorldMalformed, NotANumber) {
  expectRefused(replaceOnce(kGood, "{at: 1.0, width: 0.8}", "{at: one, width: 0.8}"),
                {"walls[0].openings[0].at", "number"});
}

TEST(WorldMalformed, UnknownKey) {
  expectRefused(replaceOnce(kGood, "thickness: 0.2\n", "thikness: 0.2\n"),
                {"walls[0].thikness", "unknown key"});
  expectRefused(std::string(kGood) + "extras: 1\n", {"extras", "unknown key"});
}

TEST(WorldMalformed, UnknownEnumValue) {
  expectRefused(replaceOnce(kGood, "visible: left\n", "visible: up\n"), {"walls[0].visible"});
  expectRefused(replaceOnce(kGood, "kind: chair", "kind: sofa"), {"unmapped[0].kind", "sofa"});
}

TEST(WorldMalformed, ZeroLengthWall) {
  expectRefused(replaceOnce(kGood, "to: [4, 3]", "to: [4, 0]"), {"walls[1].to", "zero length"});
}

// Loads every calibration, world and map file the package ships, with the loaders the launch
// files and tools use, so a broken shipped file fails the build's tests rather than a user's run.
#include <gtest/gtest.h>

#include <filesystem>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/world.h"

namespace fs = std::filesystem;
using namespace edgeloc;

namespace {
std::vector<fs::path> filesNamed(const std::string& dir, const std::string& name) {
  std::vector<fs::path> out;
  const fs::path root = fs::path(EDGELOC_SOURCE_DIR) / dir;
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().filename() == name) out.push_back(e.path());
  return out;
}
}  // namespace

TEST(ShippedFiles, CalibrationsLoad) {
  int cameras = 0, heads = 0;
  for (const auto& dir : fs::directory_iterator(fs::path(EDGELOC_SOURCE_DIR) / "calib")) {
    if (!dir.is_directory()) continue;
    for (const char* side : {"left.yaml", "right.yaml"}) {
      const fs::path p = dir.path() / side;
      if (!fs::exists(p)) continue;
      EXPECT_NO_THROW(loadCameraInfoYaml(p.string())) << p;
      ++cameras;
    }
    const fs::path l = dir.path() / "left.yaml", r = dir.path() / "right.yaml";
    if (fs::exists(l) && fs::exists(r)) {
      EXPECT_NO_THROW(StereoModel::fromCameraInfos(loadCameraInfoYaml(l.string()),
                                                   loadCameraInfoYaml(r.string())))
          << dir.path() << ": left.yaml and right.yaml must form a rectified pair";
    }
    const fs::path h = dir.path() / "head.yaml";
    if (fs::exists(h)) {
      EXPECT_NO_THROW(loadHeadYaml(h.string())) << h;
      ++heads;
    }
  }
  EXPECT_GE(cameras, 2) << "calib/b21/left.yaml and right.yaml are expected";
  EXPECT_GE(heads, 1) << "calib/b21/head.yaml is expected";
}

TEST(ShippedFiles, WorldsAndMapsLoad) {
  const auto worlds = filesNamed("maps", "world.yaml");
  const auto maps = filesNamed("maps", "map.yaml");
  EXPECT_GE(worlds.size(), 2u) << "two bundled sites are expected";
  EXPECT_GE(maps.size(), 2u);
  for (const auto& w : worlds) {
    World world;
    ASSERT_NO_THROW(world = loadWorldYaml(w.string())) << w;
    const GlobalMap derived = deriveGlobalMap(world);
    EXPECT_GT(derived.edges.size(), 20u) << w;
    EXPECT_GT(derived.walls.size(), 4u) << w;
  }
  for (const auto& m : maps) {
    GlobalMap map;
    ASSERT_NO_THROW(map = loadGlobalMapYaml(m.string())) << m;
    EXPECT_GT(map.edges.size(), 20u) << m;
  }
}

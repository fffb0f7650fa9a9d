// Loader hardening (issue 13): every loader refuses a duplicate YAML key (yaml-cpp silently keeps
// the first) naming the file and the key, and the world and map loaders refuse a building beyond
// the building-size bound naming the file and the key of the stray coordinate (make_map dropped a
// wall ending at 1e7 and accepted a 15 km wall).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "edgeloc/core/calibration/wheel_eye.h"
#include "edgeloc/core/camera.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/map_source.h"
#include "edgeloc/core/world.h"
#include "edgeloc/sim/scenario.h"

namespace fs = std::filesystem;
using namespace edgeloc;

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(::testing::TempDir()) / ("edgeloc_" + name);
  std::ofstream f(p);
  f << text;
  return p.string();
}

// The first top-level "key: value" line of a YAML file, appended again at the end.
std::string withDuplicateFirstKey(const std::string& text, std::string* key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == ' ' || line[0] == '-') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    *key = line.substr(0, colon);
    // A block value (key: followed by indented lines) is repeated as a scalar: still a
    // duplicate key.
    const std::string value = line.substr(colon + 1);
    const bool block = value.find_first_not_of(" \t") == std::string::npos;
    return text + "\n" + *key + ":" + (block ? " 0" : value) + "\n";
  }
  return text;
}

void expectDuplicateRefused(const fs::path& shipped,
                            const std::function<void(const std::string&)>& load) {
  SCOPED_TRACE(shipped.string());
  std::string key;
  const std::string path = writeTemp(
      "dup_" + shipped.parent_path().filename().string() + "_" + shipped.filename().string(),
      withDuplicateFirstKey(readFile(shipped), &key));
  ASSERT_FALSE(key.empty());
  try {
    load(path);
    FAIL() << "a duplicate '" << key << "' was accepted";
  } catch (const std::exception& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(path), std::string::npos) << w;
    EXPECT_NE(w.find(key + ": duplicate key"), std::string::npos) << w;
  }
}

std::vector<fs::path> shipped(const std::string& dir, const std::string& ext_or_name) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(EDGELOC_SOURCE_DIR) / dir))
    if (e.is_regular_file() &&
        (e.path().filename() == ext_or_name || e.path().extension() == ext_or_name))
      out.push_back(e.path());
  return out;
}

}  // namespace

TEST(LoaderHardening, DuplicateKeysRefusedInWorldsAndMaps) {
  int n = 0;
  for (const auto& p : shipped("maps", "world.yaml")) {
    expectDuplicateRefused(p, [](const std::string& f) { loadWorldYaml(f); });
    expectDuplicateRefused(p, [](const std::string& f) { loadMapSource(f); });
    ++n;
  }
  for (const auto& p : shipped("maps", "map.yaml")) {
    expectDuplicateRefused(p, [](const std::string& f) { loadGlobalMapYaml(f); });
    expectDuplicateRefused(p, [](const std::string& f) { loadMapSource(f); });
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(LoaderHardening, DuplicateKeysRefusedInScenarios) {
  int n = 0;
  for (const auto& p : shipped("maps", ".yaml")) {
    if (p.parent_path().filename() != "scenarios") continue;
    expectDuplicateRefused(p, [](const std::string& f) { sim::loadScenarioYaml(f); });
    ++n;
  }
  EXPECT_GE(n, 5);
}

TEST(LoaderHardening, DuplicateKeysRefusedInCalibrations) {
  int n = 0;
  for (const char* name : {"left.yaml", "right.yaml"})
    for (const auto& p : shipped("calib", name)) {
      expectDuplicateRefused(p, [](const std::string& f) { loadCameraInfoYaml(f); });
      ++n;
    }
  for (const auto& p : shipped("calib", "head.yaml")) {
    expectDuplicateRefused(p, [](const std::string& f) { loadHeadYaml(f); });
    ++n;
  }
  EXPECT_GE(n, 3);
  // A ViSP pose file (calibrate_wheel_eye's input).
  const std::string pose = writeTemp("dup_pose.yaml",
                                     "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [0.2]\n  - [0.3]\n"
                                     "  - [0]\n  - [0]\n  - [0]\nrows: 7\n");
  try {
    calib::loadVispPoseYaml(pose);
    FAIL() << "duplicate rows accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(pose + ": rows: duplicate key (line 10, first at line 1)"),
              std::string::npos)
        << e.what();
  }
}

TEST(LoaderHardening, NestedDuplicateNamesItsPath) {
  const std::string text = readFile(fs::path(EDGELOC_SOURCE_DIR) / "maps/mmw4f/map.yaml");
  // The first edge written as a mapping with p twice.
  const auto at = text.find("{p: [");
  ASSERT_NE(at, std::string::npos);
  std::string dup = text;
  dup.insert(at + 1, "p: [0.0, 0.0], ");
  const std::string path = writeTemp("dup_nested_map.yaml", dup);
  try {
    loadGlobalMapYaml(path);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": edges[0].p: duplicate key"), std::string::npos)
        << e.what();
  }
}

TEST(LoaderHardening, WorldBeyondTheBuildingBoundIsRefused) {
  const std::string base =
      "name: box\nwalls:\n  - {from: [0, 0], to: [10, 0]}\n  - {from: [10, 0], to: [10, 5]}\n"
      "  - {from: [10, 5], to: [0, 5]}\n";
  // A wall end at 1e7 (make_map dropped that wall: 106 edges instead of 128).
  const std::string far = writeTemp("world_far.yaml", base + "  - {from: [0, 5], to: [1e7, 0]}\n");
  try {
    loadWorldYaml(far);
    FAIL() << "a wall end at 1e7 was accepted";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(far + ": walls[3].to = (10000000, 0)"), std::string::npos) << w;
    EXPECT_NE(w.find("--max-building-size"), std::string::npos) << w;
  }
  // A millimetre typo: 15000 for 15.000, a 15 km wall.
  const std::string typo =
      writeTemp("world_typo.yaml", base + "  - {from: [0, 5], to: [15000, 0]}\n");
  try {
    loadMapSource(typo);
    FAIL() << "a 15 km wall was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(typo + ": walls[3].to = (15000, 0)"), std::string::npos)
        << e.what();
  }
  // Within a raised bound it loads.
  EXPECT_NO_THROW(loadWorldYaml(typo, 20000.0));
  // A closed box well inside the bound loads and keeps every wall.
  const std::string ok = writeTemp("world_ok.yaml", base + "  - {from: [0, 5], to: [0, 0]}\n");
  const GlobalMap m = deriveGlobalMap(loadWorldYaml(ok));
  EXPECT_GE(m.walls.size(), 4u);
  EXPECT_FALSE(m.edges.empty());
}

// Inputs the fuzzers found (test/fuzz/regressions): the error escaped as a bare yaml-cpp message
// without the file name ("yaml-cpp: error at line 9, column 5: bad conversion"; "operator[]
// call on a scalar (key: "base_to_ptu")"). Every loader must name the file.
TEST(LoaderHardening, FuzzFindingsNameTheFile) {
  const fs::path dir = fs::path(EDGELOC_SOURCE_DIR) / "test/fuzz/regressions";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string path = e.path().string();
    SCOPED_TRACE(path);
    const std::vector<std::function<void()>> loaders = {
        [&] { sim::loadScenarioYaml(path); },  [&] { loadWorldYaml(path); },
        [&] { loadGlobalMapYaml(path); },      [&] { loadMapSource(path); },
        [&] { loadCameraInfoYaml(path); },     [&] { loadHeadYaml(path); },
        [&] { calib::loadVispPoseYaml(path); }};
    for (const auto& load : loaders) {
      try {
        load();
      } catch (const std::exception& ex) {
        EXPECT_EQ(std::string(ex.what()).rfind(path, 0), 0u) << ex.what();
      }
    }
    ++n;
  }
  EXPECT_GE(n, 2);
}

TEST(LoaderHardening, PoseWithNanIsRefused) {
  const std::string pose = writeTemp("nan_pose.yaml",
                                     "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [.nan]\n  - [0.3]\n"
                                     "  - [0]\n  - [0]\n  - [0]\n");
  try {
    calib::loadVispPoseYaml(pose);
    FAIL() << "a NaN pose was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(pose + ": 'data' values must be finite"),
              std::string::npos)
        << e.what();
  }
}

TEST(LoaderHardening, ScenarioKidnapAfterTheRunIsRefusedByTheLoader) {
  // scenario_fuzzer: a kidnap at 36 s of a 26.6 s run was accepted by the loader and refused
  // later by the path, without the file name.
  const std::string path =
      (fs::path(EDGELOC_SOURCE_DIR) / "test/fuzz/regressions/scenario_kidnap_after_end.yaml")
          .string();
  try {
    sim::loadScenarioYaml(path);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": kidnap", 0), 0u) << e.what();
  }
}

TEST(LoaderHardening, ScenarioSeedBeyondUint64IsRefused) {
  // scenario_fuzzer (session 5): seed 2e49 was cast to uint64_t unchecked (undefined; UBSan's
  // float-cast-overflow). Seeds up to 2^53 are exact and accepted, larger ones refused by name.
  const std::string path =
      (fs::path(EDGELOC_SOURCE_DIR) / "test/fuzz/regressions/scenario_seed_too_large.yaml")
          .string();
  try {
    sim::loadScenarioYaml(path);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": seed: must be an integer from 0 to 2^53", 0),
              0u)
        << e.what();
  }
}

// Parameter files (launch/params/*.yaml, read by localize_bag through ParamReader): a duplicate
// key is refused naming the file and the key (yaml-cpp silently kept the first; issue 13), and
// the shipped files load with every key known.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "edgeloc/ros/options.h"
#include "edgeloc/ros/param_reader.h"

namespace fs = std::filesystem;
using namespace edgeloc;

namespace {
std::string params(const std::string& name) {
  return (fs::path(EDGELOC_SOURCE_DIR) / "launch/params" / name).string();
}
std::string readFile(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
}  // namespace

TEST(ParamFile, ShippedFilesLoadWithKnownKeys) {
  ParamReader pe(params("edge_stereo.yaml"), "edge_stereo");
  ParamReader pf(params("map_fusion.yaml"), "map_fusion");
  ParamReader pl(params("localization.yaml"), "localization");
  loadEdgeStereoOptions(pe);
  loadMapFuserOptions(pf);
  ParamReader pm(params("mapping.yaml"), "mapping");
  const LocalizerOptions lo = loadLocalizerOptions(pl);
  EXPECT_GT(lo.score.max_building_size, 100.0);
  // mapping.yaml states the defaults.
  const MapperOptions mo = loadMapperOptions(pm);
  const MapperOptions md;
  EXPECT_EQ(mo.keyframe_distance, md.keyframe_distance);
  EXPECT_EQ(mo.min_sightings, md.min_sightings);
  EXPECT_EQ(mo.max_sigma, md.max_sigma);
  EXPECT_TRUE(pm.finish().empty()) << pm.where();
  for (ParamReader* p : {&pe, &pf, &pl}) {
    allowRosKeys(*p);
    EXPECT_TRUE(p->finish().empty()) << p->where();
  }
}

TEST(ParamFile, DuplicateKeyIsRefused) {
  for (const char* name :
       {"edge_stereo.yaml", "map_fusion.yaml", "localization.yaml", "mapping.yaml"}) {
    const std::string text = readFile(params(name));
    // The first key line repeated at the end.
    std::istringstream in(text);
    std::string line, key, first;
    while (std::getline(in, line))
      if (!line.empty() && line[0] != '#' && line.find(':') != std::string::npos) {
        key = line.substr(0, line.find(':'));
        first = line;
        break;
      }
    ASSERT_FALSE(key.empty()) << name;
    const std::string path = ::testing::TempDir() + "/edgeloc_dup_" + name;
    std::ofstream(path) << text << "\n" << first << "\n";
    try {
      ParamReader p(path, "x");
      FAIL() << name << ": a duplicate '" << key << "' was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": " + key + ": duplicate key"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(ParamFile, MaxBuildingSizeIsValidated) {
  const std::string path = ::testing::TempDir() + "/edgeloc_bad_building.yaml";
  std::ofstream(path) << "max_building_size: -5\n";
  ParamReader p(path, "localization");
  try {
    loadLocalizerOptions(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_building_size"), std::string::npos) << e.what();
  }
}

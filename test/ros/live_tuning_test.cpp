// Live tuning (cfg/*.cfg, live_tuning.h): the .cfg defaults are the options' defaults, a change
// reaches the options struct through the parameter-file loader, and what validate() refuses
// is refused with a message naming the field (the caller keeps the old options). No master.
#include <edgeloc/EdgeStereoConfig.h>
#include <edgeloc/MapFusionConfig.h>
#include <gtest/gtest.h>

#include <string>

#include "edgeloc/core/fusion.h"
#include "edgeloc/ros/live_tuning.h"
#include "edgeloc/ros/options.h"

using namespace edgeloc;

namespace {

template <class Config>
dynamic_reconfigure::Config msgOf(const Config& c) {
  dynamic_reconfigure::Config m;
  c.__toMessage__(m);
  return m;
}

// Every value of the options as the loader records it ("key=value"), for comparing structs.
template <class Options, class Load>
std::vector<std::string> valuesOf(const Options& o, Load load) {
  ParamReader p(YAML::Node(YAML::NodeType::Map), "test", "test");
  load(p, o);
  return p.effective();
}

const std::function<EdgeStereoOptions(ParamReader&, const EdgeStereoOptions&)> kEdge =
    [](ParamReader& p, const EdgeStereoOptions& s) { return loadEdgeStereoOptions(p, s); };
const std::function<MapFuserOptions(ParamReader&, const MapFuserOptions&)> kFusion =
    [](ParamReader& p, const MapFuserOptions& s) { return loadMapFuserOptions(p, s); };

}  // namespace

TEST(LiveTuning, CfgDefaultsAreTheOptionsDefaults) {
  const EdgeStereoOptions e =
      applyLive(kEdge, EdgeStereoOptions(), msgOf(EdgeStereoConfig::__getDefault__()), "e", "t");
  EXPECT_EQ(valuesOf(e, kEdge), valuesOf(EdgeStereoOptions(), kEdge));
  const MapFuserOptions f =
      applyLive(kFusion, MapFuserOptions(), msgOf(MapFusionConfig::__getDefault__()), "f", "t");
  EXPECT_EQ(valuesOf(f, kFusion), valuesOf(MapFuserOptions(), kFusion));
}

TEST(LiveTuning, AChangeReachesTheOptionsAndKeysOutsideTheCfgKeepTheirValue) {
  EdgeStereoOptions running;
  running.stereo.merge_sigma = 2.5;  // not a live key: set from the parameter file, kept
  EdgeStereoConfig c = EdgeStereoConfig::__getDefault__();
  c.canny_low = 12.0;
  c.max_depth = 6.0;
  c.detector = "lsd";
  const EdgeStereoOptions o = applyLive(kEdge, running, msgOf(c), "edge_stereo", "/edgeloc/es");
  EXPECT_DOUBLE_EQ(o.edges.canny_low, 12.0);
  EXPECT_DOUBLE_EQ(o.stereo.max_depth, 6.0);
  EXPECT_EQ(o.edges.detector, lineDetectorFromString("lsd"));
  EXPECT_DOUBLE_EQ(o.stereo.merge_sigma, 2.5);

  MapFusionConfig f = MapFusionConfig::__getDefault__();
  f.gate_euclidean_max = 0.2;
  f.max_maps = 5;
  const MapFuserOptions fo = applyLive(kFusion, MapFuserOptions(), msgOf(f), "map_fusion", "/m");
  EXPECT_DOUBLE_EQ(fo.gate_euclidean_max, 0.2);
  EXPECT_EQ(fo.max_maps, 5u);
}

TEST(LiveTuning, InvalidValuesAreRefusedWithTheFieldNamed) {
  auto refused = [](auto load, const auto& running, const auto& cfg, const std::string& field) {
    try {
      applyLive(load, running, msgOf(cfg), "comp", "/ns");
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(field), std::string::npos) << what;
      EXPECT_NE(what.find("/ns (dynamic_reconfigure)"), std::string::npos) << what;
      return true;
    }
    return false;
  };
  EdgeStereoConfig c = EdgeStereoConfig::__getDefault__();
  c.min_depth = 5.0;  // beyond max_depth 4
  EXPECT_TRUE(refused(kEdge, EdgeStereoOptions(), c, "max_depth"));
  c = EdgeStereoConfig::__getDefault__();
  c.detector = "hough";
  EXPECT_TRUE(refused(kEdge, EdgeStereoOptions(), c, "detector"));
  c = EdgeStereoConfig::__getDefault__();
  c.canny_high = 10.0;  // below canny_low 25
  EXPECT_TRUE(refused(kEdge, EdgeStereoOptions(), c, "canny_high"));
  MapFusionConfig f = MapFusionConfig::__getDefault__();
  f.max_maps = 0;
  EXPECT_TRUE(refused(kFusion, MapFuserOptions(), f, "max_maps"));
  f = MapFusionConfig::__getDefault__();
  f.min_observations = -1;
  EXPECT_TRUE(refused(kFusion, MapFuserOptions(), f, "min_observations"));
}

TEST(LiveTuning, MapFuserKeepsItsMapsAndRefusesInvalidOptions) {
  MapFuser fuser;
  LocalMap m;
  m.stamp = 1.0;
  fuser.addLocalMap(m, Pose2());
  m.stamp = 2.0;
  fuser.addLocalMap(m, Pose2(0.1, 0, 0));
  MapFuserOptions o;
  o.max_maps = 1;
  fuser.setOptions(o);
  EXPECT_EQ(fuser.mapsHeld(), 2u);  // applies from the next local map
  m.stamp = 3.0;
  fuser.addLocalMap(m, Pose2(0.2, 0, 0));
  EXPECT_EQ(fuser.mapsHeld(), 1u);
  MapFuserOptions bad;
  bad.gate_euclidean_max = -1.0;
  EXPECT_THROW(fuser.setOptions(bad), std::invalid_argument);
  EXPECT_EQ(fuser.options().max_maps, 1u);
}

TEST(LiveTuning, ChangesAreListedKeyByKey) {
  EdgeStereoConfig a = EdgeStereoConfig::__getDefault__(), b = a;
  b.min_contrast = 9.0;
  const auto ch = configChanges(msgOf(a), msgOf(b));
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_EQ(ch[0], "min_contrast 6 -> 9");
}

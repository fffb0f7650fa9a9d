// Live tuning (cfg/*.cfg, live_tuning.h): the .cfg defaults are the options' defaults, a change
// reaches the options struct through the parameter-file loader, and what validate() refuses
// is refused with a message naming the field (the caller keeps the old options). No master.
#include <edgeloc/EdgeStereoConfig.h>
#include <edgeloc/LocalizationConfig.h>
#include <edgeloc/MapFusionConfig.h>
#include <gtest/gtest.h>

#include <filesystem>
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
const std::function<LocalizerOptions(ParamReader&, const LocalizerOptions&)> kLoc =
    [](ParamReader& p, const LocalizerOptions& s) { return loadLocalizerOptions(p, s); };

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

// Localization.cfg: its defaults are launch/params/localization.yaml's values (which round a few
// radians: the file is what runs), every key is one the loader reads (an unread key would look
// live and do nothing), a change reaches the options and what validate() refuses is refused.
TEST(LiveTuning, LocalizationCfgIsTheParameterFilesLiveSubset) {
  ParamReader file(
      (std::filesystem::path(EDGELOC_SOURCE_DIR) / "launch/params/localization.yaml").string(),
      "localization");
  const LocalizerOptions running = loadLocalizerOptions(file);
  const dynamic_reconfigure::Config defaults = msgOf(LocalizationConfig::__getDefault__());
  EXPECT_EQ(valuesOf(applyLive(kLoc, running, defaults, "l", "t"), kLoc), valuesOf(running, kLoc));
  ParamReader cfg(configToYaml(defaults), "localization", "cfg");
  loadLocalizerOptions(cfg);
  EXPECT_TRUE(cfg.finish().empty()) << "a Localization.cfg key the loader does not read";
  // The keys left out of the .cfg (read once at start: docs/live_tuning.md).
  for (const char* k : {"sigma_global", "sigma_local", "max_building_size", "window_xy",
                        "step_initial", "step_final", "window_theta", "robot_radius",
                        "door_close_radius", "map_axis_offset", "global_on_start"})
    EXPECT_FALSE(configToYaml(defaults)[k]) << k << " is in Localization.cfg";

  LocalizationConfig c = LocalizationConfig::__getDefault__();
  c.innovation_gate = 20.0;
  c.fault_tolerance = 2;
  c.kidnap_check = false;
  const LocalizerOptions o = applyLive(kLoc, running, msgOf(c), "localization", "/l");
  EXPECT_DOUBLE_EQ(o.tracker.innovation_gate, 20.0);
  EXPECT_EQ(o.hypotheses.fault_tolerance, 2u);
  EXPECT_FALSE(o.kidnap_check);
  EXPECT_DOUBLE_EQ(o.registration.window_theta, running.registration.window_theta);

  auto refused = [&](const LocalizationConfig& bad, const std::string& field) {
    try {
      applyLive(kLoc, running, msgOf(bad), "localization", "/l");
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  c = LocalizationConfig::__getDefault__();
  c.detection_probability = 1.5;
  EXPECT_TRUE(refused(c, "detection_probability"));
  c = LocalizationConfig::__getDefault__();
  c.switch_posterior = 0.0005;  // below ambiguous_posterior
  EXPECT_TRUE(refused(c, "switch_posterior"));
  c = LocalizationConfig::__getDefault__();
  c.lost_after = -1;
  EXPECT_TRUE(refused(c, "lost_after"));
}

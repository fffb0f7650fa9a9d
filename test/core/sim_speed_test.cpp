// The renderer's speed options (issue 14 item 4): with blending off the bundled worlds render
// byte-identical along their scenarios, people included; back-face culling changes only a few
// silhouette pixels (samples on an edge shared with a culled back face); a one-sided quad seen
// from behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/world.h"
#include "edgeloc/sim/motion.h"
#include "edgeloc/sim/people.h"
#include "edgeloc/sim/renderer.h"
#include "edgeloc/sim/scenario.h"
#include "edgeloc/sim/world_scene.h"

#include "sim_test_camera.h"

using namespace edgeloc;
using namespace edgeloc::sim;
namespace fs = std::filesystem;

namespace {

RenderOptions referenceOptions(RenderOptions o) {
  o.cull_back_faces = false;
  o.opaque_no_blend = false;
  o.grey_target = false;
  return o;
}

struct Diff {
  double max = 0.0, sum = 0.0;
  long long differing = 0, pixels = 0;
};

void accumulate(const cv::Mat& a, const cv::Mat& b, Diff* out) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  double mx = 0.0;
  cv::minMaxLoc(d, nullptr, &mx);
  out->max = std::max(out->max, mx);
  out->sum += cv::sum(d)[0];
  out->differing += cv::countNonZero(d);
  out->pixels += static_cast<long long>(d.total());
}

// Renders `frames` stereo pairs spread over the scenario with the default options (culling
// switched off unless `cull`) and with all speed options off.
Diff diffAlongScenario(const std::string& site, const std::string& scenario, int frames,
                       bool cull) {
  const fs::path root(EDGELOC_SOURCE_DIR);
  const World world = loadWorldYaml((root / "maps" / site / "world.yaml").string());
  const Scenario sc =
      loadScenarioYaml((root / "maps" / site / "scenarios" / (scenario + ".yaml")).string());
  const HeadGeometry head = loadHeadYaml((root / "calib" / "b21" / "head.yaml").string());
  const CameraInfo cam = testCamera(320, 240, 210.0);
  WorldSceneOptions so;
  so.include_unmapped = sc.include_unmapped;
  so.seed = sc.seed;
  const Scene scene = buildWorldScene(world, so);
  RenderOptions fast;
  fast.width = cam.width;
  fast.height = cam.height;
  fast.cull_back_faces = cull;
  const PathFollower path(sc.start, sc.start_pan, sc.start_tilt, sc.segments, sc.motion, sc.kidnap);
  // One renderer alive at a time: MRPT's CFBORender makes its EGL context current only when it
  // is built, and its destructor terminates the display that all of them share.
  auto renderAll = [&](const RenderOptions& ro) {
    Renderer r(scene, cam, ro);
    std::vector<cv::Mat> out;
    for (int k = 0; k < frames; ++k) {
      const double t = path.duration() * k / std::max(1, frames - 1);
      const RobotState st = path.stateAt(t);
      std::vector<Part> people;
      for (const PersonSpec& ps : sc.people) {
        const PersonState s = personStateAt(ps, t);
        if (!s.visible) continue;
        const auto parts = personParts(ps, s);
        people.insert(people.end(), parts.begin(), parts.end());
      }
      r.setDynamicParts(people);
      for (int c = 0; c < 2; ++c)
        out.push_back(r.render(st.pose.toIsometry(0.0) *
                               (c == 0 ? head.baseToLeftOptical(st.pan, st.tilt)
                                       : head.baseToRightOptical(st.pan, st.tilt))));
    }
    return out;
  };
  const std::vector<cv::Mat> a = renderAll(fast), b = renderAll(referenceOptions(fast));
  Diff diff;
  for (size_t i = 0; i < a.size(); ++i) accumulate(a[i], b[i], &diff);
  return diff;
}

void expectIdentical(const std::string& site, const std::string& scenario, int frames) {
  const Diff d = diffAlongScenario(site, scenario, frames, false);
  EXPECT_EQ(d.max, 0.0) << site << " " << scenario << ": " << d.differing << " pixels differ";
}

// Culling: at most 1 pixel in 10^4 differs, by at most a quarter of the scene's contrast.
void expectNearlyIdentical(const std::string& site, const std::string& scenario, int frames) {
  const Diff d = diffAlongScenario(site, scenario, frames, true);
  EXPECT_LT(static_cast<double>(d.differing) / d.pixels, 1e-4) << site << " " << scenario;
  EXPECT_LT(d.sum / d.pixels, 0.01) << site << " " << scenario;
  EXPECT_LE(d.max, 64.0) << site << " " << scenario;
}

}  // namespace

TEST(SimSpeed, HallwayRendersByteIdenticalWithoutBlending) {
  expectIdentical("mmw4f", "hallway_people", 12);
}

TEST(SimSpeed, OfficeRendersByteIdenticalWithoutBlending) {
  expectIdentical("office_l", "l_corridor_people", 8);
}

TEST(SimSpeed, LookAlikeWingsRenderByteIdenticalWithoutBlending) {
  expectIdentical("twin_wings", "loop_people", 8);
}

TEST(SimSpeed, CullingChangesOnlyAFewSilhouettePixels) {
  expectNearlyIdentical("mmw4f", "hallway_people", 12);
  expectNearlyIdentical("office_l", "l_corridor_people", 8);
  expectNearlyIdentical("twin_wings", "loop_people", 8);
}

// In a one-sided scene a quad's back face is not drawn with the culling on (the bundled worlds
// never show a quad's back face: their walls have a quad on each side); in a scene not marked so
// (most test scenes show quads from behind) it is drawn.
TEST(SimSpeed, BackFaceOfAQuadIsCulledInAOneSidedScene) {
  Scene s;
  s.background = 0.0;
  s.one_sided = true;
  TexturedQuad q = wallQuad(Eigen::Vector2d(4, 3), Eigen::Vector2d(4, -3), 0.0, 3.0);
  q.texture = cv::Mat(64, 64, CV_8U, cv::Scalar(200));
  s.quads.push_back(q);
  const CameraInfo cam = testCamera(160, 120, 105.0);
  RenderOptions ro;
  ro.width = cam.width;
  ro.height = cam.height;
  // wallQuad((4, 3), (4, -3)) faces the left of that direction: +x.
  const Eigen::Isometry3d front = opticalPose(8.0, 0.0, 1.5, kPi);
  const Eigen::Isometry3d behind = opticalPose(0.0, 0.0, 1.5, 0.0);
  auto centre = [&](const Scene& scene, const RenderOptions& o, const Eigen::Isometry3d& T) {
    Renderer r(scene, cam, o);
    return static_cast<int>(r.render(T).at<uint8_t>(60, 80));
  };
  EXPECT_NEAR(centre(s, ro, front), 200, 1);
  EXPECT_EQ(centre(s, ro, behind), 0);
  EXPECT_NEAR(centre(s, referenceOptions(ro), behind), 200, 1);
  s.one_sided = false;
  EXPECT_NEAR(centre(s, ro, front), 200, 1);
  EXPECT_NEAR(centre(s, ro, behind), 200, 1);
}

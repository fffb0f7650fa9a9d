// Renderer fixes (issue 14): the ceiling lights' downward lobe shows in the pixels, depth order of
// faces a few centimetres apart (a box behind a wall face, a door casing proud of it), and large
// sites stay within the software renderer's texture units (an atlas).
#include <gtest/gtest.h>

#include <cmath>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/world.h"
#include "edgeloc/sim/renderer.h"
#include "edgeloc/sim/scene.h"
#include "edgeloc/sim/world_scene.h"

#include "sim_test_camera.h"

using namespace edgeloc;
using namespace edgeloc::sim;

namespace {

// Pixel of a world point seen from an optical pose with the test camera.
Eigen::Vector2d project(const CameraInfo& c, const Eigen::Isometry3d& map_T_opt,
                        const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = map_T_opt.inverse() * p;
  return Eigen::Vector2d(c.K(0, 0) * q.x() / q.z() + c.K(0, 2),
                         c.K(1, 1) * q.y() / q.z() + c.K(1, 2));
}

double patchMean(const cv::Mat& img, const Eigen::Vector2d& px, int half = 3) {
  const int c = static_cast<int>(std::round(px.x())), r = static_cast<int>(std::round(px.y()));
  return cv::mean(img(cv::Rect(c - half, r - half, 2 * half + 1, 2 * half + 1)))[0];
}

// A plain wall x = wall_x, y in [-4, 4], z in [0, 3], facing -x (towards the cameras below).
TexturedQuad plainWall(double wall_x, int grey) {
  TexturedQuad q = wallQuad(Eigen::Vector2d(wall_x, -4), Eigen::Vector2d(wall_x, 4), 0.0, 3.0);
  q.texture = cv::Mat(3 * 64, 8 * 64, CV_8U, cv::Scalar(grey));
  return q;
}

// The light model as documented in docs/simulator.md: a point fixture whose radiant intensity is
// I (a + b cos(theta)) / (a + b / 2), theta from its downward axis, with a = 0.3, b = 0.7 (the
// same flux into the lower half-space as an isotropic lamp of intensity I), inverse square and
// Lambert at the surface, plus the ambient term.
double expectedIrradiance(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const SceneLight& l,
                          double ambient) {
  const Eigen::Vector3d d = l.p - p;
  const double r = d.norm();
  const double cos_surface = std::max(0.0, n.dot(d) / r);
  const double cos_down = std::max(0.0, d.z() / r);
  return ambient + l.intensity * cos_surface * (0.3 + 0.7 * cos_down) / (0.3 + 0.35) / (r * r);
}

}  // namespace

TEST(SimScene, CeilingLightLobeShowsInThePixels) {
  const CameraInfo cam = testCamera(320, 240, 210.0);
  const Eigen::Isometry3d T = opticalPose(-1.0, 0.0, 1.25, 0.0);  // 5 m from the wall
  const double ambient = 0.05;
  const Eigen::Vector3d under(4.0, 0.0, 1.25), away(4.0, 3.0, 1.25), n(-1, 0, 0);
  auto renderWith = [&](double intensity, SceneLight* light_out) {
    Scene s;
    SceneLight l;
    l.p = Eigen::Vector3d(3.0, 0.0, 2.7);  // a fixture 1 m from the wall, at the ceiling
    l.intensity = intensity;
    s.lights.push_back(l);
    TexturedQuad w = plainWall(4.0, 150);
    shadeTexture(w, s.lights, ambient);
    s.quads.push_back(w);
    if (light_out) *light_out = l;
    Renderer r(s, cam, optionsFor(cam));
    return r.render(T);
  };
  SceneLight l;
  const cv::Mat img = renderWith(4.0, &l);
  const double e_under = expectedIrradiance(under, n, l, ambient),
               e_away = expectedIrradiance(away, n, l, ambient);
  const double g_under = patchMean(img, project(cam, T, under)),
               g_away = patchMean(img, project(cam, T, away));
  RecordProperty("grey_under", std::to_string(g_under));
  RecordProperty("grey_3m_away", std::to_string(g_away));
  // The texture is 150 grey: the pixels are 150 x irradiance (about 156 and 20 here), within the
  // baked shading's sampling (every 12.5 cm, linear in between; the irradiance changes by 20 %
  // over 12 cm of height here) and a grey level.
  EXPECT_NEAR(g_under, 150.0 * e_under, 0.05 * 150.0 * e_under);
  EXPECT_NEAR(g_away, 150.0 * e_away, 0.05 * 150.0 * e_away + 1.0);
  EXPECT_NEAR(g_under / g_away, e_under / e_away, 0.08 * e_under / e_away);
  // With the lobe's sign inverted (session 3) only the lobe's constant part was left: the light
  // term was 0.3 I cos / r^2, and this patch about 150 x 0.27.
  const Eigen::Vector3d d = l.p - under;
  const double e_under_bug = ambient + l.intensity * 0.3 * (n.dot(d) / d.norm()) / d.squaredNorm();
  EXPECT_GT(g_under, 2.0 * 150.0 * e_under_bug);
  // Halving the light darkens the patch under it as the model says (here by about 48 %; 15 % on the
  // sites with the inverted lobe).
  const cv::Mat half = renderWith(2.0, nullptr);
  const double g_half = patchMean(half, project(cam, T, under));
  const double expected_ratio = (ambient + 0.5 * (e_under - ambient)) / e_under;
  EXPECT_NEAR(g_half / g_under, expected_ratio, 0.03);
  EXPECT_LT(g_half / g_under, 0.6);
}

namespace {

// A wall face (uniform grey 120, facing -x at x = 4) and optionally a box whose front (-x) face is
// at x = 4 + behind (behind < 0: proud of the face), size along x `depth`.
Scene wallAndBox(bool with_box, double behind, const Eigen::Vector3d& size, double y,
                 double z_centre, double gray) {
  Scene s;
  s.background = 0.0;
  s.quads.push_back(plainWall(4.0, 120));
  if (with_box) {
    SolidBox b;
    b.size = size;
    b.pose = Eigen::Translation3d(4.0 + behind + 0.5 * size.x(), y, z_centre) *
             Eigen::Isometry3d::Identity();
    b.gray = gray;
    s.boxes.push_back(b);
  }
  return s;
}

}  // namespace

TEST(SimScene, BoxFiveCentimetresBehindAWallFaceIsHidden) {
  const CameraInfo cam = testCamera(640, 480, 420.0);
  const Eigen::Vector3d size(0.5, 1.0, 1.5);
  const Scene wall = wallAndBox(false, 0.05, size, 0.0, 1.0, 1.0);
  const Scene both = wallAndBox(true, 0.05, size, 0.0, 1.0, 1.0);
  Renderer rw(wall, cam, optionsFor(cam)), rb(both, cam, optionsFor(cam));
  // Head-on and obliquely, from 1 m to 8 m.
  for (const Eigen::Isometry3d& T :
       {opticalPose(1.0, 0.0, 1.25, 0.0), opticalPose(3.0, 0.3, 1.25, 0.0),
        opticalPose(-4.0, 0.0, 1.25, 0.0), opticalPose(1.0, -2.5, 1.25, 0.7),
        opticalPose(0.0, 3.0, 1.8, -0.6)}) {
    cv::Mat dw, db;
    const cv::Mat iw = rw.render(T, &dw), ib = rb.render(T, &db);
    double maxdiff = 0.0;
    cv::minMaxLoc(cv::abs(iw - ib) + cv::abs(ib - iw), nullptr, &maxdiff);
    EXPECT_EQ(maxdiff, 0.0) << "from " << T.translation().transpose();
    cv::minMaxLoc(cv::abs(dw - db), nullptr, &maxdiff);
    EXPECT_EQ(maxdiff, 0.0) << "depth, from " << T.translation().transpose();
  }
}

TEST(SimScene, DoorCasingTwoCentimetresProudShowsHeadOn) {
  const CameraInfo cam = testCamera(640, 480, 420.0);
  // A 7 cm wide casing, 2 cm proud of the face, 2.1 m tall; dark against the wall.
  const Eigen::Vector3d size(0.02, 0.07, 2.1);
  const Scene s = wallAndBox(true, -0.02, size, 0.0, 1.05, 0.2);
  Renderer r(s, cam, optionsFor(cam));
  const Eigen::Isometry3d T = opticalPose(1.0, 0.0, 1.25, 0.0);  // 3 m from the face, head-on
  cv::Mat depth;
  const cv::Mat img = r.render(T, &depth);
  const int row = 240;
  // The casing's edges at y = +-0.035 m project at u = cx -+ 420 * 0.035 / 2.98.
  const double half_px = 420.0 * 0.035 / 2.98;
  const double cx = 319.5;
  int dark0 = -1, dark1 = -1;
  for (int c = 0; c < img.cols; ++c)
    if (img.at<uint8_t>(row, c) < 80) {
      if (dark0 < 0) dark0 = c;
      dark1 = c;
    }
  ASSERT_GE(dark0, 0) << "the casing is not in the image";
  EXPECT_NEAR(dark0, cx - half_px, 1.0);
  EXPECT_NEAR(dark1, cx + half_px, 1.0);
  EXPECT_NEAR(depth.at<float>(row, 320), 2.98, 0.003);  // the casing's front
  EXPECT_NEAR(depth.at<float>(row, 200), 3.00, 0.003);  // the wall beside it
  // Also from 6 m and slightly off-axis.
  const Eigen::Isometry3d T6 = opticalPose(-2.0, 0.2, 1.25, 0.0);
  const cv::Mat img6 = r.render(T6, &depth);
  const Eigen::Vector2d c6 = project(cam, T6, Eigen::Vector3d(3.98, 0.0, 1.25));
  EXPECT_LT(img6.at<uint8_t>(row, static_cast<int>(std::round(c6.x()))), 80);
  EXPECT_NEAR(depth.at<float>(row, static_cast<int>(std::round(c6.x()))), 5.98, 0.005);
}

TEST(SimScene, LargeSiteStaysWithinTheTextureUnits) {
  // A 28 m x 18 m hall with three partitions, lights and a tiled floor: over 192 textured quads
  // (floor and ceiling pieces of 3 m, wall faces), more than Mesa's software renderer has texture
  // units. Before the atlas each quad was a texture and MRPT warned once per extra texture.
  const std::string yaml =
      "name: big\n"
      "ceiling: {height: 3.0, surface: [0.85, 0.85, 0.85]}\n"
      "floor: {tile_size: 0.5, origin: [0.0, 0.0], a: tiles, b: [0.3, 0.3, 0.3]}\n"
      "baseboard: {height: 0.1, depth: 0.015, surface: dark_wood}\n"
      "walls:\n"
      "  - {from: [0, 0], to: [28, 0], thickness: 0.2, visible: left, surface: plaster}\n"
      "  - {from: [28, 0], to: [28, 18], thickness: 0.2, visible: left, surface: plaster}\n"
      "  - {from: [28, 18], to: [0, 18], thickness: 0.2, visible: left, surface: brick}\n"
      "  - {from: [0, 18], to: [0, 0], thickness: 0.2, visible: left, surface: plaster}\n"
      "  - {from: [9, 2], to: [9, 16], thickness: 0.15, surface: concrete}\n"
      "  - {from: [19, 2], to: [19, 16], thickness: 0.15, surface: concrete}\n"
      "  - {from: [2, 5], to: [8, 5], thickness: 0.15, surface: wood}\n"
      "lights:\n"
      "  - {from: [2, 9], to: [26, 9], width: 0.15, intensity: 0.8}\n";
  const World w = parseWorldYaml(yaml, "big.yaml");
  const Scene s = buildWorldScene(w);
  ASSERT_GT(s.quads.size(), 192u);
  const CameraInfo cam = testCamera(320, 240, 210.0);
  testing::internal::CaptureStderr();
  std::vector<cv::Mat> imgs;
  {
    Renderer r(s, cam, optionsFor(cam));
    EXPECT_LE(r.textureCount(), 8);
    RecordProperty("quads", static_cast<int>(s.quads.size()));
    RecordProperty("textures", r.textureCount());
    for (double x : {2.0, 14.0, 25.0}) imgs.push_back(r.render(opticalPose(x, 9.5, 1.25, 0.3)));
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.find("maximum number of allowed"), std::string::npos) << err.substr(0, 400);
  for (const cv::Mat& img : imgs) EXPECT_GT(cv::mean(img)[0], 20.0);  // walls and floor drawn
}

TEST(SimScene, AtlasGivesEachQuadItsOwnTexture) {
  // 300 small quads side by side on a wall, each a uniform grey of its own: each pixel shows its
  // quad's grey (no tile mixed up or bleeding into a neighbour at the centre).
  Scene s;
  std::vector<int> grey;
  const int nx = 30, ny = 10;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double y0 = 1.5 - 0.1 * i, z0 = 0.5 + 0.1 * j;
      TexturedQuad q =
          wallQuad(Eigen::Vector2d(4.0, y0 - 0.1), Eigen::Vector2d(4.0, y0), z0, z0 + 0.1);
      const int g = 20 + (i * 7 + j * 13) % 220;
      q.texture = cv::Mat(6 + (i % 3), 6 + (j % 4), CV_8U, cv::Scalar(g));
      grey.push_back(g);
      s.quads.push_back(q);
    }
  const CameraInfo cam = testCamera(640, 480, 420.0);
  Renderer r(s, cam, optionsFor(cam));
  EXPECT_EQ(r.textureCount(), 1);
  const Eigen::Isometry3d T = opticalPose(0.0, 0.0, 1.0, 0.0);
  const cv::Mat img = r.render(T);
  int bad = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double y = 1.5 - 0.1 * i - 0.05, z = 0.5 + 0.1 * j + 0.05;
      const Eigen::Vector2d px = project(cam, T, Eigen::Vector3d(4.0, y, z));
      if (std::abs(patchMean(img, px, 2) - grey[static_cast<size_t>(j * nx + i)]) > 1.0) ++bad;
    }
  EXPECT_EQ(bad, 0);
}

TEST(SimScene, PeoplePartsKeepTheirDepthOrder) {
  // Seen from 5 m: a leg-sized cylinder mostly inside the wall, its front 3 cm proud of the face,
  // and a sphere 2 cm behind the face. The first shows as a sliver with its depth, the second
  // stays hidden (drawn by MRPT's lit shader their depth was 10 cm off at 5 m).
  const CameraInfo cam = testCamera(640, 480, 420.0);
  Renderer r(wallAndBox(false, 0.0, Eigen::Vector3d::Ones(), 0.0, 1.0, 1.0), cam, optionsFor(cam));
  const Eigen::Isometry3d T = opticalPose(-1.0, 0.0, 1.25, 0.0);
  const cv::Mat wall_only = r.render(T);
  Part leg;
  leg.kind = Part::Kind::Cylinder;
  leg.r0 = leg.r1 = 0.08;
  leg.length = 1.7;
  leg.gray = 0.1;
  leg.pose = Eigen::Translation3d(4.0 - 0.03 + 0.08, 0.0, 0.0) * Eigen::Isometry3d::Identity();
  Part head;
  head.kind = Part::Kind::Sphere;
  head.r0 = 0.11;
  head.gray = 1.0;
  head.pose = Eigen::Translation3d(4.0 + 0.02 + 0.11, 1.0, 1.25) * Eigen::Isometry3d::Identity();
  r.setDynamicParts({leg, head});
  cv::Mat depth;
  const cv::Mat img = r.render(T, &depth);
  const Eigen::Vector2d c = project(cam, T, Eigen::Vector3d(3.97, 0.0, 1.25));
  const int u = static_cast<int>(std::round(c.x())), v = static_cast<int>(std::round(c.y()));
  EXPECT_LT(img.at<uint8_t>(v, u), 60);
  EXPECT_NEAR(depth.at<float>(v, u), 4.97, 0.005);
  // The sliver is where the cylinder is in front of the face: +-6.2 cm, 5.3 px at 4.99 m.
  int dark = 0;
  for (int col = u - 20; col <= u + 20; ++col) dark += img.at<uint8_t>(v, col) < 60 ? 1 : 0;
  EXPECT_NEAR(dark, 2 * 420.0 * 0.0624 / 4.99, 2.0);
  // The sphere behind the face: the image is the wall's wherever the leg is not.
  const Eigen::Vector2d h = project(cam, T, Eigen::Vector3d(4.0, 1.0, 1.25));
  const cv::Rect around(static_cast<int>(h.x()) - 20, static_cast<int>(h.y()) - 20, 41, 41);
  double maxdiff = 0.0;
  cv::minMaxLoc(cv::abs(img(around) - wall_only(around)) + cv::abs(wall_only(around) - img(around)),
                nullptr, &maxdiff);
  EXPECT_EQ(maxdiff, 0.0);
  r.setDynamicParts({});
  EXPECT_EQ(cv::norm(r.render(T), wall_only, cv::NORM_INF), 0.0);
}

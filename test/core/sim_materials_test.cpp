// The renderer's materials and geometry of issue 14 item 3: brick with mortar courses, marble
// with veins, see-through glass panes (and the evaluator's truth behind them), per-region ceiling
// heights, floor tiles at any size and angle, and the world keys' error messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/perception_eval.h"
#include "edgeloc/core/world.h"
#include "edgeloc/sim/renderer.h"
#include "edgeloc/sim/scene.h"
#include "edgeloc/sim/world_scene.h"

#include "sim_test_camera.h"

using namespace edgeloc;
using namespace edgeloc::sim;

namespace {

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

// The message parseWorldYaml throws for `text` ("" when it parses).
std::string worldError(const std::string& text) {
  try {
    parseWorldYaml(text, "test_world.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// A single 6 m wall along y at x = 3 (its -x face at 2.94 m, towards a camera at the origin)
// with `surface`, and the given extra top-level YAML.
std::string wallWorld(const std::string& surface, const std::string& extra = "") {
  return "name: t\n" + extra + "walls:\n  - {from: [3, 3], to: [3, -3], surface: " + surface +
         ", baseboard: false}\n";
}

// The texture of the first wall-face piece (vertical, facing -x) of a scene, lit by ambient 1.
struct FaceTexture {
  cv::Mat tex;
  TexelFrame frame;
};
FaceTexture wallFaceTexture(const std::string& world_text) {
  const World w = parseWorldYaml(world_text, "t.yaml");
  WorldSceneOptions o;
  o.ambient = 1.0;  // no lights: the texture is the pattern itself
  const Scene s = buildWorldScene(w, o);
  for (const TexturedQuad& q : s.quads) {
    const Eigen::Vector3d n = q.u.cross(q.v);
    if (std::abs(q.v.z() - 1.0) < 1e-9 && n.x() < -0.99 && q.height > 2.0)
      return {q.texture, texelFrameOf(q, q.texture.cols, q.texture.rows)};
  }
  ADD_FAILURE() << "no wall face in the scene";
  return {};
}

// Mean of each texture row (a profile over the height t).
std::vector<double> rowProfile(const cv::Mat& tex) {
  std::vector<double> p(tex.rows);
  for (int r = 0; r < tex.rows; ++r) p[r] = cv::mean(tex.row(r))[0];
  return p;
}

// Normalised autocorrelation of a profile at an integer lag.
double autocorrelation(const std::vector<double>& p, int lag) {
  double m = 0.0;
  for (double v : p) m += v;
  m /= p.size();
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    den += (p[i] - m) * (p[i] - m);
    if (i + lag < p.size()) num += (p[i] - m) * (p[i + lag] - m);
  }
  return den > 0.0 ? num / den * p.size() / (p.size() - lag) : 0.0;
}

// Periodicity at period p [texels]: autocorrelation at p minus at p / 2. A pattern repeating
// every p is in phase at p and out of phase at p / 2 (close to 2 for a square wave); stationary
// noise correlates less the longer the lag, so it scores <= 0 whatever its grain.
double periodicity(const std::vector<double>& prof, double p) {
  return autocorrelation(prof, static_cast<int>(std::round(p))) -
         autocorrelation(prof, static_cast<int>(std::round(p / 2)));
}

// Indices of the profile's minima that are the lowest within +-half_window.
std::vector<int> minima(const std::vector<double>& p, int half_window) {
  std::vector<int> out;
  for (int i = half_window; i + half_window < static_cast<int>(p.size()); ++i) {
    bool lowest = true;
    for (int k = -half_window; k <= half_window && lowest; ++k)
      if (k != 0 && p[i + k] < p[i]) lowest = false;
    if (lowest && (out.empty() || i - out.back() > half_window)) out.push_back(i);
  }
  return out;
}

// The dark, thin, elongated structure of a texture: texels darker than (1 - drop) x the median,
// grouped in 8-connected components; returns the fraction of all texels that lie in components
// at least min_length long (major axis, 4 sigma of the second moments) and at least
// min_elongation times as long as wide, and the mean width (area / length) of those components
// [texels].
struct DarkStructure {
  double dark_fraction = 0.0;       ///< of all texels
  double elongated_fraction = 0.0;  ///< of all texels
  double mean_width_px = 0.0;
};
DarkStructure darkStructure(const cv::Mat& tex, double drop, double min_length_px,
                            double min_elongation) {
  std::vector<uint8_t> v(tex.begin<uint8_t>(), tex.end<uint8_t>());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  const double median = v[v.size() / 2];
  cv::Mat mask = tex < (1.0 - drop) * median;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  std::vector<double> sxx(n, 0), syy(n, 0), sxy(n, 0);
  for (int r = 0; r < labels.rows; ++r)
    for (int c = 0; c < labels.cols; ++c) {
      const int l = labels.at<int>(r, c);
      if (l == 0) continue;
      const double dx = c - centroids.at<double>(l, 0), dy = r - centroids.at<double>(l, 1);
      sxx[l] += dx * dx;
      syy[l] += dy * dy;
      sxy[l] += dx * dy;
    }
  DarkStructure d;
  double widths = 0.0, elongated_area = 0.0, total_dark = 0.0;
  for (int l = 1; l < n; ++l) {
    const double area = stats.at<int>(l, cv::CC_STAT_AREA);
    total_dark += area;
    const double a = sxx[l] / area, b = syy[l] / area, c = sxy[l] / area;
    const double tr = a + b, det = a * b - c * c;
    const double l1 = 0.5 * tr + std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
    const double l2 = std::max(1e-3, tr - l1);
    const double length = 4.0 * std::sqrt(l1);
    if (length >= min_length_px && std::sqrt(l1 / l2) >= min_elongation) {
      elongated_area += area;
      widths += area * (area / length);
    }
  }
  const double texels = static_cast<double>(tex.total());
  d.dark_fraction = total_dark / texels;
  d.elongated_fraction = elongated_area / texels;
  d.mean_width_px = elongated_area > 0 ? widths / elongated_area : 0.0;
  return d;
}

}  // namespace

// Brick: the mean over a row is periodic in height with the course (65 mm brick + 10 mm joint),
// its minima (the bed joints) every 75 mm starting at the floor, and along a course the head
// joints every 225 mm, staggered by half a brick in the next course. Concrete, the old look of
// brick, has none of it: its noise is isotropic and stationary, so its row means are not periodic.
// The statistic that tells them apart is the row profile's normalised autocorrelation at one
// course: a wall of courses repeats itself there (close to 1), stationary noise does not (near 0).
TEST(SimMaterials, BrickShowsMortarCoursesEvery75mm) {
  const FaceTexture brick = wallFaceTexture(wallWorld("brick", "materials: {brick: {}}\n"));
  ASSERT_FALSE(brick.tex.empty());
  const double dt = brick.frame.dt;  // metres per texel row (4 x the density of other surfaces)
  EXPECT_NEAR(dt, 1.0 / 256, 1e-3);
  const std::vector<double> prof = rowProfile(brick.tex);
  const int course_px = static_cast<int>(std::round(0.075 / dt));
  // The default mortar (0.64) is lighter than the brick (0.40): the joints are the profile's
  // maxima, i.e. the minima of its negative.
  std::vector<double> neg(prof.size());
  for (size_t i = 0; i < prof.size(); ++i) neg[i] = -prof[i];
  // Extremes within +-0.6 courses: one per course, the joint (not a brick's shade).
  const std::vector<int> mins = minima(neg, static_cast<int>(std::round(0.6 * course_px)));
  ASSERT_GE(mins.size(), 30u);  // 2.8 m of wall: 37 courses
  std::vector<double> gaps;
  for (size_t i = 1; i < mins.size(); ++i) gaps.push_back((mins[i] - mins[i - 1]) * dt);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  EXPECT_NEAR(gaps[gaps.size() / 2], 0.075, 0.5 * dt);
  for (size_t i = 0; i < mins.size(); ++i) {
    // Each minimum is a bed joint: its height mod 75 mm within the 10 mm joint at the course's
    // bottom (t = 0 is the floor).
    const double t = brick.frame.t0 - (mins[i] + 0.5) * dt;
    const double m = t - 0.075 * std::floor(t / 0.075);
    EXPECT_LT(m, 0.010 + dt) << "minimum " << i << " at t = " << t;
  }
  // Head joints: along the middle of two successive courses.
  auto headJoints = [&](double t_mid) {
    const int r = static_cast<int>(std::round((brick.frame.t0 - t_mid) / brick.frame.dt - 0.5));
    std::vector<double> col(brick.tex.cols);
    for (int c = 0; c < brick.tex.cols; ++c) col[c] = brick.tex.at<uint8_t>(r, c);
    std::vector<double> s;
    const double mean = cv::mean(brick.tex.row(r))[0];
    for (int c = 0; c < brick.tex.cols; ++c)  // the joint texels: well below the row's mean
      if (col[c] > mean + 20 &&
          (s.empty() || brick.frame.s0 + (c + 0.5) * brick.frame.ds - s.back() > 0.05))
        s.push_back(brick.frame.s0 + (c + 0.5) * brick.frame.ds);
    return s;
  };
  const std::vector<double> a = headJoints(1.0 * 0.075 * 10 + 0.045),
                            b = headJoints(1.0 * 0.075 * 11 + 0.045);
  ASSERT_GE(a.size(), 5u);
  ASSERT_GE(b.size(), 5u);
  for (size_t i = 1; i < a.size(); ++i) EXPECT_NEAR(a[i] - a[i - 1], 0.225, 3 * dt);
  double off = b[0] - a[0];
  off -= 0.225 * std::floor(off / 0.225);
  EXPECT_NEAR(off, 0.1125, 3 * dt) << "head joints of successive courses are staggered";

  const double p_brick = periodicity(prof, 0.075 / dt);
  const FaceTexture concrete = wallFaceTexture(wallWorld("concrete"));
  const double p_concrete = periodicity(rowProfile(concrete.tex), 0.075 / concrete.frame.dt);
  // Without materials.brick a brick wall is still the concrete pattern in brick's colour.
  const FaceTexture legacy = wallFaceTexture(wallWorld("brick"));
  EXPECT_EQ(legacy.tex.rows, concrete.tex.rows);
  const double p_legacy = periodicity(rowProfile(legacy.tex), 0.075 / legacy.frame.dt);
  std::printf("periodicity at 75 mm: brick %.3f, concrete %.3f, brick without the key %.3f\n",
              p_brick, p_concrete, p_legacy);
  EXPECT_GT(p_brick, 1.0);
  EXPECT_LT(p_concrete, 0.2);
  EXPECT_LT(p_legacy, 0.2);
}

// The sizes are keys: 240 x 50 mm bricks with 12 mm joints put the bed joints every 62 mm.
TEST(SimMaterials, BrickSizesAreWorldKeys) {
  const FaceTexture f = wallFaceTexture(wallWorld(
      "brick",
      "materials: {brick: {length: 0.24, height: 0.05, joint: 0.012, mortar: [0.3, 0.3, 0.3]}}\n"));
  const double dt = f.frame.dt;
  const std::vector<double> prof = rowProfile(f.tex);
  // A dark mortar (0.3, the brick 0.40): the joints are the profile's minima.
  std::vector<double> neg(prof.size());
  for (size_t i = 0; i < prof.size(); ++i) neg[i] = -prof[i];
  (void)neg;
  const std::vector<int> mins = minima(prof, static_cast<int>(std::round(0.6 * 0.062 / dt)));
  ASSERT_GE(mins.size(), 40u);  // 2.8 m / 62 mm: 45 courses
  std::vector<double> gaps;
  for (size_t i = 1; i < mins.size(); ++i) gaps.push_back((mins[i] - mins[i - 1]) * dt);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  EXPECT_NEAR(gaps[gaps.size() / 2], 0.062, 0.5 * dt);
}

// Marble: dark veins that are sparse (a few per cent of the surface), thin (about vein_width)
// and elongated (far longer than wide). The statistic against concrete: the fraction of the
// surface in dark (15 % below the median), elongated (length/width >= 4), long (>= 5 cm)
// connected structures. Concrete's dark texels are the tails of stationary noise: rare,
// isolated or blob-like, so that fraction is about 0; marble's veins put a few per cent there.
TEST(SimMaterials, MarbleVeinsAreThinSparseAndElongated) {
  const FaceTexture marble = wallFaceTexture(wallWorld("marble", "materials: {marble: {}}\n"));
  ASSERT_FALSE(marble.tex.empty());
  const double texel = marble.frame.ds;
  const DarkStructure m = darkStructure(marble.tex, 0.15, 0.05 / texel, 4.0);
  EXPECT_GT(m.elongated_fraction, 0.005) << "veins";
  EXPECT_LT(m.dark_fraction, 0.10) << "sparse";
  EXPECT_GT(m.elongated_fraction, 0.6 * m.dark_fraction) << "the dark texels are veins";
  EXPECT_LT(m.mean_width_px * texel, 3.0 * 0.004) << "thin";
  const FaceTexture concrete = wallFaceTexture(wallWorld("concrete"));
  const DarkStructure c = darkStructure(concrete.tex, 0.15, 0.05 / concrete.frame.ds, 4.0);
  EXPECT_LT(c.elongated_fraction, 0.0005);
  const FaceTexture legacy = wallFaceTexture(wallWorld("marble"));
  const DarkStructure l = darkStructure(legacy.tex, 0.15, 0.05 / legacy.frame.ds, 4.0);
  std::printf(
      "marble: dark %.4f elongated %.4f width %.1f mm; concrete: dark %.4f elongated "
      "%.4f; marble without the key: elongated %.4f\n",
      m.dark_fraction, m.elongated_fraction, 1000 * m.mean_width_px * texel, c.dark_fraction,
      c.elongated_fraction, l.elongated_fraction);
  EXPECT_LT(l.elongated_fraction, 0.0005) << "without materials.marble: the old pattern";
}

namespace {

// A wall along y at x = 3 (its -x face at 2.94 m) with a 1.2 m opening around y = 0: a glass
// pane (`glass` YAML of the opening), an opaque glass-coloured panel ("") or no opening (wall =
// concrete); behind it, a bright box at x = 4 when `box`.
std::string glassWorld(const std::string& opening, bool box, bool mapped = false) {
  // The walls at x = 6 and x = -1 close the view and fix the floor's extent (with or without box).
  std::string w =
      "name: g\nwalls:\n  - {from: [6, 3], to: [6, -3]}\n  - {from: [-1, -3], to: [-1, 3]}\n"
      "  - {from: [3, 3], to: [3, -3], baseboard: false";
  if (opening == "concrete")
    w += ", surface: concrete}\n";
  else
    w += ", openings: [{at: 2.4, width: 1.2, height: 2.1, door_surface: glass" +
         (opening.empty() ? std::string() : ", glass: " + opening) + "}]}\n";
  if (box)
    w += std::string(mapped ? "objects" : "unmapped") +
         ":\n  - {kind: box, center: [4.0, 0.0], size: [0.4, 0.4], height: 1.6, surface: [0.95, "
         "0.95, 0.95]}\n";
  return w;
}

cv::Mat renderWorld(const std::string& text, const Eigen::Isometry3d& T, const CameraInfo& cam,
                    cv::Mat* depth = nullptr) {
  const World w = parseWorldYaml(text, "g.yaml");
  const Scene s = buildWorldScene(w);
  Renderer r(s, cam, optionsFor(cam));
  return r.render(T, depth);
}

double patchAt(const cv::Mat& img, int u, int v, int half = 2) {
  return cv::mean(img(cv::Rect(u - half, v - half, 2 * half + 1, 2 * half + 1)))[0];
}

}  // namespace

// A box behind a glass pane shows in the render (attenuated by the transmission), behind a
// concrete wall or an opaque panel it does not; the pane's frame renders as before.
TEST(SimMaterials, BoxBehindGlassShowsThroughAndFrameStays) {
  const CameraInfo cam = testCamera(320, 240, 210.0);
  const Eigen::Isometry3d T = opticalPose(0.5, 0.0, 1.25, 0.0);
  // The box at (3.8 .. 4.2, -0.2 .. 0.2), 0 .. 1.6 m: the point (3.8, 0, 1.0) projects to
  const int u = 160, v = static_cast<int>(std::round(119.5 + 210.0 * 0.25 / 3.3));
  const double T_glass = 0.7;
  const std::string glass = "{transmission: 0.7, reflection: 0.05}";
  const cv::Mat g_box = renderWorld(glassWorld(glass, true), T, cam);
  const cv::Mat g_none = renderWorld(glassWorld(glass, false), T, cam);
  const cv::Mat open_box =
      renderWorld(replaceAll(glassWorld(glass, true), ", glass: " + glass, ", door: open"), T, cam);
  const cv::Mat open_none = renderWorld(
      replaceAll(glassWorld(glass, false), ", glass: " + glass, ", door: open"), T, cam);
  const double seen = patchAt(g_box, u, v) - patchAt(g_none, u, v);
  const double behind = patchAt(open_box, u, v) - patchAt(open_none, u, v);
  EXPECT_GT(behind, 60.0) << "the box is brighter than what is behind it";
  EXPECT_NEAR(seen, T_glass * behind, 2.5) << "seen through the pane, attenuated";
  // Opaque panel (door_surface glass without the glass key) and a concrete wall: not a pixel
  // of the box.
  for (const std::string& o : {std::string(), std::string("concrete")}) {
    const cv::Mat with = renderWorld(glassWorld(o, true), T, cam);
    const cv::Mat without = renderWorld(glassWorld(o, false), T, cam);
    EXPECT_EQ(cv::norm(with, without, cv::NORM_INF), 0.0) << (o.empty() ? "opaque panel" : o);
  }
  // The frame trims (y in [0.6, 0.66] and [-0.66, -0.6], 2 cm proud of the face): the same
  // pixels as with the opaque panel, and the pane differs from the opaque panel.
  const cv::Mat opaque = renderWorld(glassWorld("", false), T, cam);
  const int u_frame = static_cast<int>(std::round(159.5 + 210.0 * 0.63 / 2.42));
  const int v_mid = static_cast<int>(std::round(119.5 + 210.0 * 0.25 / 2.42));
  EXPECT_NEAR(patchAt(g_none, u_frame, v_mid, 1), patchAt(opaque, u_frame, v_mid, 1), 0.01);
  EXPECT_GT(std::abs(patchAt(g_none, u, v) - patchAt(opaque, u, v)), 5.0);
}

// The evaluator's truth agrees with the render: the corners of a mapped box behind a glass
// pane are visible true edges (an edge seen through glass is a real edge to the stereo), behind
// the same opening with an opaque panel they are hidden; the pane is no wall of the truth but
// stays one of the localizer's map (the robot cannot pass it).
TEST(SimMaterials, TrueEdgesBehindGlassAreVisible) {
  PerceptionView view;
  view.map_to_base = Pose2(0.5, 0.0, 0.0);
  view.base_to_left_optical = opticalPose(0.0, 0.0, 1.25, 0.0);
  view.left = testCamera(320, 240, 210.0);
  view.baseline = 0.2;
  auto visibleBoxCorners = [&](const std::string& opening) {
    const World w = parseWorldYaml(glassWorld(opening, true, true), "g.yaml");
    const PerceptionTruth t = perceptionTruthFromWorld(w);
    const std::vector<double> r = visibleEdgeRanges(t, view, PerceptionEvalOptions());
    int n = 0;
    for (size_t i = 0; i < t.map.edges.size(); ++i)
      if (t.map.edges[i].p.x() > 3.5 && r[i] > 0) ++n;
    return n;
  };
  EXPECT_EQ(visibleBoxCorners("{}"), 2);  // the two corners facing the camera
  EXPECT_EQ(visibleBoxCorners(""), 0);
  const World w = parseWorldYaml(glassWorld("{}", true, true), "g.yaml");
  const GlobalMap m = deriveGlobalMap(w);
  EXPECT_TRUE(m.crossesWall(Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(3.7, 0.0)));
  EXPECT_FALSE(perceptionTruthFromWorld(w).map.crossesWall(Eigen::Vector2d(0.5, 0.0),
                                                           Eigen::Vector2d(3.7, 0.0)));
}

// A room under a 3.6 m ceiling (a ceiling region) in a site of 2.8 m: the wall's top and the
// ceiling meet at the row the pinhole predicts for 3.6 m, seen in the depth image (the wall at
// its face distance, the ceiling nearer); without the region at the row of 2.8 m.
TEST(SimMaterials, CeilingRegionPutsTheWallTopAtThePredictedRow) {
  const CameraInfo cam = testCamera(320, 240, 210.0);
  const Eigen::Isometry3d T = opticalPose(0.0, 0.0, 1.25, 0.0);
  const double face = 5.94;  // wall centre line x = 6, 0.12 m thick
  auto junctionRow = [&](const std::string& regions) {
    const std::string text = "name: c\nceiling: {height: 2.8" + regions +
                             "}\nwalls:\n  - {from: [6, 4], to: [6, -4], baseboard: false}\n"
                             "  - {from: [-1, -4], to: [-1, 4]}\n";
    const World w = parseWorldYaml(text, "c.yaml");
    cv::Mat depth;
    renderWorld(text, T, cam, &depth);
    // Going up the centre column from the wall at the camera's height: the first row whose depth
    // is not the wall's (the ceiling, nearer).
    int r = 119;
    EXPECT_NEAR(depth.at<float>(r, 160), face, 0.01);
    while (r > 0 && std::abs(depth.at<float>(r, 160) - face) < 0.02) --r;
    EXPECT_LT(depth.at<float>(r, 160), face - 0.02) << "the ceiling above the wall";
    return std::make_pair(r + 1, w.walls[0].height);  // the top row of the wall
  };
  // The depth sample of pixel row r is at r + 0.25 (2 x 2 supersampling, the sample below the
  // centre): the first wall row is the first r with r + 0.25 >= v(top).
  auto predicted = [&](double H) {
    return static_cast<int>(std::ceil(119.5 - 210.0 * (H - 1.25) / face - 0.25));
  };
  const auto high = junctionRow(", regions: [{min: [-1, -5], max: [7, 5], height: 3.6}]");
  EXPECT_DOUBLE_EQ(high.second, 3.6) << "the wall's default height follows its ceiling";
  EXPECT_NEAR(high.first, predicted(3.6), 1);
  const auto low = junctionRow("");
  EXPECT_DOUBLE_EQ(low.second, 2.8);
  EXPECT_NEAR(low.first, predicted(2.8), 1);
  EXPECT_GT(low.first - high.first, 20);
  // A region elsewhere leaves this wall and its ceiling alone.
  const auto other = junctionRow(", regions: [{min: [-1, 5], max: [7, 9], height: 3.6}]");
  EXPECT_DOUBLE_EQ(other.second, 2.8);
  EXPECT_EQ(other.first, low.first);
}

namespace {

// The grout of a floor seen straight down from 1.25 m: each dark texel's floor point [m].
std::vector<Eigen::Vector2d> groutPoints(const std::string& floor_yaml) {
  const CameraInfo cam = testCamera(320, 240, 210.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(1, 0, 0);   // x right = world x
  R.col(1) = Eigen::Vector3d(0, -1, 0);  // y down = world -y
  R.col(2) = Eigen::Vector3d(0, 0, -1);  // looking down
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0, 0, 1.25);
  const std::string text =
      "name: f\nfloor: " + floor_yaml +
      "\nwalls:\n  - {from: [-5, 5], to: [5, 5]}\n  - {from: [5, -5], to: [-5, -5]}\n";
  const cv::Mat img = renderWorld(text, T, cam);
  std::vector<uint8_t> v(img.begin<uint8_t>(), img.end<uint8_t>());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  const double thr = 0.85 * v[v.size() / 2];
  std::vector<Eigen::Vector2d> pts;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c)
      if (img.at<uint8_t>(r, c) < thr)
        pts.emplace_back((c - 159.5) / 210.0 * 1.25, -(r - 119.5) / 210.0 * 1.25);
  return pts;
}

// How sharply the points line up across direction theta: the sum of squared counts of their
// offsets along the normal, in 5 mm bins.
double lineSharpness(const std::vector<Eigen::Vector2d>& pts, double theta) {
  const Eigen::Vector2d n(-std::sin(theta), std::cos(theta));
  std::vector<int> bins(800, 0);
  for (const auto& p : pts) {
    const int b = static_cast<int>(std::floor(p.dot(n) / 0.005)) + 400;
    if (b >= 0 && b < 800) ++bins[b];
  }
  double s = 0;
  for (int c : bins) s += static_cast<double>(c) * c;
  return s;
}

// The best line direction in [0, 180) deg [rad]: a 0.5 deg scan, then 0.01 deg around the best.
double bestDirection(const std::vector<Eigen::Vector2d>& pts, double lo_deg = 0,
                     double hi_deg = 180) {
  double best = lo_deg, best_s = -1;
  for (double a = lo_deg; a < hi_deg; a += 0.5) {
    const double s = lineSharpness(pts, deg2rad(a));
    if (s > best_s) best_s = s, best = a;
  }
  const double c = best;
  for (double a = c - 0.5; a <= c + 0.5; a += 0.01) {
    const double s = lineSharpness(pts, deg2rad(a));
    if (s > best_s) best_s = s, best = a;
  }
  return best;
}

}  // namespace

// Rectangular 0.6 x 0.3 m tiles at 27.5 deg: the grout lines of a downward render run at 27.5
// and 117.5 deg (within 0.2 deg), spaced 0.3 m and 0.6 m; the default stays axis-aligned.
TEST(SimMaterials, FloorTilesAtTheGivenSizeAndAngle) {
  const std::string plain = "a: [0.7, 0.7, 0.7], b: [0.7, 0.7, 0.7]";
  const std::vector<Eigen::Vector2d> pts =
      groutPoints("{tile_size: [0.6, 0.3], angle_deg: 27.5, " + plain + "}");
  ASSERT_GT(pts.size(), 1000u);
  const double a1 = bestDirection(pts);
  const double d1 = std::min(std::abs(a1 - 27.5), std::abs(a1 - 117.5));
  EXPECT_LT(d1, 0.2) << "best direction " << a1;
  const double other = a1 < 90 ? a1 + 90 : a1 - 90;
  const double a2 = bestDirection(pts, other - 5, other + 5);
  EXPECT_NEAR(a2, other, 0.2);
  // Spacing across the lines along 27.5 deg: 0.3 m (tile_size_y); along 117.5: 0.6 m.
  auto spacing = [&](double theta_deg) {
    const Eigen::Vector2d n(-std::sin(deg2rad(theta_deg)), std::cos(deg2rad(theta_deg)));
    std::vector<int> bins(400, 0);  // 5 mm bins over 2 m
    for (const auto& p : pts) {
      const int b = static_cast<int>(std::floor(p.dot(n) / 0.005)) + 200;
      if (b >= 0 && b < 400) ++bins[b];
    }
    int best_lag = 0;
    double best = -1;
    for (int lag = 40; lag <= 160; ++lag) {  // 0.2 .. 0.8 m
      double s = 0;
      for (int i = 0; i + lag < 400; ++i) s += static_cast<double>(bins[i]) * bins[i + lag];
      if (s > best) best = s, best_lag = lag;
    }
    return best_lag * 0.005;
  };
  EXPECT_NEAR(spacing(27.5), 0.3, 0.01);
  EXPECT_NEAR(spacing(117.5), 0.6, 0.01);
  const std::vector<Eigen::Vector2d> def = groutPoints("{" + plain + "}");
  const double a0 = bestDirection(def);
  EXPECT_LT(std::min({std::abs(a0), std::abs(a0 - 90), std::abs(a0 - 180)}), 0.2) << a0;
}

// Malformed new keys: the message names the file and the key, and what is wrong.
TEST(SimMaterials, MalformedKeysNameTheFileAndKey) {
  const std::string walls = "walls:\n  - {from: [0, 0], to: [4, 0]}\n";
  const std::string door_walls =
      "walls:\n  - {from: [0, 0], to: [4, 0], openings: [{at: 1, width: 1, OPEN}]}\n";
  auto door = [&](const std::string& extra) {
    return "name: x\n" + replaceAll(door_walls, "OPEN", extra);
  };
  struct Case {
    std::string text, needle;
  };
  const std::vector<Case> cases = {
      {"name: x\nmaterials: {brick: {length: -1}}\n" + walls,
       "test_world.yaml: materials.brick.length: must be > 0, got -1"},
      {"name: x\nmaterials: {brick: {joint: 0}}\n" + walls,
       "test_world.yaml: materials.brick.joint: must be > 0, got 0"},
      {"name: x\nmaterials: {brick: {mortar: [2, 0, 0]}}\n" + walls,
       "test_world.yaml: materials.brick.mortar[0]: colour component must be in [0, 1]"},
      {"name: x\nmaterials: {brik: {}}\n" + walls, "test_world.yaml: materials.brik: unknown key"},
      {"name: x\nmaterials: {marble: {vein_width: 0.2}}\n" + walls,
       "test_world.yaml: materials.marble.vein_width: must be at most half of vein_spacing"},
      {"name: x\nmaterials: {marble: {vein_depth: 1.5}}\n" + walls,
       "test_world.yaml: materials.marble.vein_depth: must be in (0, 1], got 1.5"},
      {"name: x\nmaterials: {marble: 3}\n" + walls,
       "test_world.yaml: materials.marble: must be a mapping"},
      {door("door: open, glass: {}"),
       "test_world.yaml: walls[0].openings[0].glass: needs a pane to be see-through"},
      {door("glass: {transmission: 1.5}"),
       "test_world.yaml: walls[0].openings[0].glass.transmission: must be in [0, 1], got 1.5"},
      {door("glass: {reflection: -0.1}"),
       "test_world.yaml: walls[0].openings[0].glass.reflection: must be >= 0, got -0.1"},
      {door("glass: {tint: 1}"), "test_world.yaml: walls[0].openings[0].glass.tint: unknown key"},
      {door("glass: true"), "test_world.yaml: walls[0].openings[0].glass: must be a mapping"},
      {"name: x\nceiling: {regions: [{min: [0, 0], max: [-1, 2], height: 3}]}\n" + walls,
       "test_world.yaml: ceiling.regions[0].max[0]: must be > min[0] (0), got -1"},
      {"name: x\nceiling: {regions: [{min: [0, 0], max: [1, 2]}]}\n" + walls,
       "test_world.yaml: ceiling.regions[0].height: missing (required)"},
      {"name: x\nceiling: {regions: [{min: [0, 0], max: [1, 2], height: 0}]}\n" + walls,
       "test_world.yaml: ceiling.regions[0].height: must be > 0, got 0"},
      {"name: x\nceiling: {regions: {min: [0, 0]}}\n" + walls,
       "test_world.yaml: ceiling.regions: must be a list"},
      {"name: x\nfloor: {tile_size: [0.6, -1]}\n" + walls,
       "test_world.yaml: floor.tile_size[1]: must be > 0, got -1"},
      {"name: x\nfloor: {tile_size: [0.6]}\n" + walls,
       "test_world.yaml: floor.tile_size: must be a list [x, y] of two numbers"},
      {"name: x\nfloor: {angle: 0.1, angle_deg: 5}\n" + walls,
       "test_world.yaml: floor.angle_deg: give either angle or angle_deg"},
      {"name: x\nfloor: {angle_deg: abc}\n" + walls,
       "test_world.yaml: floor.angle_deg: must be a number, got 'abc'"},
  };
  for (const Case& c : cases) {
    const std::string msg = worldError(c.text);
    EXPECT_NE(msg.find(c.needle), std::string::npos) << "got: '" << msg << "'\nfor:\n" << c.text;
  }
  // And the good forms parse.
  const World w = parseWorldYaml(
      "name: x\nmaterials: {brick: {}, marble: {turbulence: 0}}\nfloor: {tile_size: [0.6, 0.3], "
      "angle: 0.5}\nceiling: {height: 2.5, regions: [{min: [0, 0], max: [2, 2], height: 3.2}]}\n" +
          replaceAll(door_walls, "OPEN", "glass: {}"),
      "ok.yaml");
  EXPECT_TRUE(w.materials.brick_enabled);
  EXPECT_TRUE(w.materials.marble_enabled);
  EXPECT_DOUBLE_EQ(w.floor.tileSizeY(), 0.3);
  EXPECT_DOUBLE_EQ(w.floor.angle, 0.5);
  EXPECT_DOUBLE_EQ(w.ceilingHeightAt(Eigen::Vector2d(1, 1)), 3.2);
  EXPECT_DOUBLE_EQ(w.ceilingHeightAt(Eigen::Vector2d(3, 1)), 2.5);
  EXPECT_DOUBLE_EQ(w.walls[0].height, 3.2);  // it runs under the 3.2 m region
  EXPECT_TRUE(w.walls[0].openings[0].glass);
  EXPECT_DOUBLE_EQ(w.walls[0].openings[0].glass_transmission, 0.8);
}

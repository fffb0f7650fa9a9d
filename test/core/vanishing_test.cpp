// Vanishing points, Manhattan frames and the heading, on synthetic lines and real York images.
#include "edgeloc/core/vanishing.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "edgeloc/core/geometry.h"
#include "test_util.h"

using namespace edgeloc;

namespace {

using edgeloc::test::dataDir;

const Intrinsics kK{500, 500, 319.5, 239.5};

// Segments towards the vanishing points of the columns of R (camera frame), with end-point noise,
// plus `outliers` random segments.
std::vector<Segment> syntheticLines(const Eigen::Matrix3d& R, int per_axis, int outliers,
                                    double noise_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N(0, noise_px);
  std::vector<Segment> out;
  auto push = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    a += Eigen::Vector2d(N(rng), N(rng));
    b += Eigen::Vector2d(N(rng), N(rng));
    Segment s;
    s.p1 = a, s.p2 = b;
    if (s.p2.y() < s.p1.y()) std::swap(s.p1, s.p2);
    s.length = (s.p2 - s.p1).norm();
    s.contrast = 50;
    s.contrast_sign = 1;
    out.push_back(s);
  };
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d vp = kK.project(R.col(k));
    for (int i = 0; i < per_axis; ++i) {
      const Eigen::Vector2d m(40 + 560 * U(rng), 40 + 400 * U(rng));
      Eigen::Vector2d d = std::abs(vp.z()) > 1e-9
                              ? Eigen::Vector2d(vp.x() / vp.z() - m.x(), vp.y() / vp.z() - m.y())
                              : Eigen::Vector2d(vp.x(), vp.y());
      d.normalize();
      const double L = 30 + 120 * U(rng);
      push(m - 0.5 * L * d, m + 0.5 * L * d);
    }
  }
  for (int i = 0; i < outliers; ++i) {
    const Eigen::Vector2d m(40 + 560 * U(rng), 40 + 400 * U(rng));
    const double a = kPi * U(rng), L = 30 + 80 * U(rng);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    push(m - 0.5 * L * d, m + 0.5 * L * d);
  }
  return out;
}

// Camera looking along a corridor: world x along, y left, z up; robot yaw, camera pan/tilt/roll.
Eigen::Matrix3d baseToCamera(double pan, double tilt, double roll) {
  // Optical axes from a body frame (x forward, y left, z up).
  Eigen::Matrix3d body_to_opt;
  body_to_opt << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  const Eigen::Matrix3d R_base_body = rotationRPY(roll, tilt, pan);
  return R_base_body * body_to_opt.transpose();  // optical -> base
}

}  // namespace

TEST(Vanishing, OptionsValidateNamesField) {
  HeadingOptions h;
  EXPECT_NO_THROW(h.validate());
  h.min_inlier_fraction = 1.5;
  try {
    h.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_inlier_fraction"), std::string::npos);
  }
  ManhattanFrameOptions m;
  m.ransac_iterations = 0;
  EXPECT_THROW(m.validate(), std::invalid_argument);
}

TEST(Vanishing, FrameErrorsUsePermutationAndAreSignFree) {
  const Eigen::Matrix3d T = rotationRPY(0.1, -0.2, 0.3);
  Eigen::Matrix3d E;
  E.col(0) = -T.col(2), E.col(1) = T.col(0), E.col(2) = T.col(1);
  for (double e : manhattanFrameErrors(E, T)) EXPECT_NEAR(e, 0.0, 1e-7);
  const Eigen::Matrix3d T2 = Eigen::AngleAxisd(deg2rad(2.0), T.col(0)).toRotationMatrix() * T;
  const auto e2 = manhattanFrameErrors(T2, T);
  EXPECT_NEAR(rad2deg(e2[0]), 0.0, 1e-6);
  EXPECT_NEAR(rad2deg(e2[1]), 2.0, 1e-6);
  EXPECT_NEAR(rad2deg(e2[2]), 2.0, 1e-6);
}

TEST(Vanishing, ManhattanFrameWithoutPriorOnNoisyLinesAndOutliers) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d R = baseToCamera(0.6 * U(rng), 0.3 * U(rng), 0.1 * U(rng)).transpose();
    const auto segs = syntheticLines(R, 25, 40, 0.5, 100 + trial);
    const ManhattanFrame f = estimateManhattanFrame(segs, kK, ManhattanFrameOptions());
    ASSERT_TRUE(f.valid);
    for (double e : manhattanFrameErrors(f.R, R)) EXPECT_LT(rad2deg(e), 0.5) << "trial " << trial;
    EXPECT_NEAR(f.R.determinant(), 1.0, 1e-9);
  }
}

// A building that is not exactly orthogonal (York Urban's true triplets are up to 4 deg off):
// the orthogonal frame cannot fit all three directions, each direction refined on its own lines
// can.
TEST(Vanishing, EachDirectionRefinedOnNonOrthogonalFrame) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Matrix3d R = baseToCamera(0.6 * U(rng), 0.3 * U(rng), 0.1 * U(rng)).transpose();
    // Third direction turned 2 deg about the first, second 1.5 deg about the third.
    Eigen::Matrix3d T = R;
    T.col(2) = Eigen::AngleAxisd(deg2rad(2.0), R.col(0)) * R.col(2);
    T.col(1) = Eigen::AngleAxisd(deg2rad(1.5), R.col(2)) * R.col(1);
    const auto segs = syntheticLines(T, 30, 30, 0.3, 200 + trial);
    ManhattanFrameOptions o;
    o.refine_each_direction = false;
    const ManhattanFrame f0 = estimateManhattanFrame(segs, kK, o);
    const ManhattanFrame f = estimateManhattanFrame(segs, kK, ManhattanFrameOptions());
    ASSERT_TRUE(f0.valid && f.valid);
    EXPECT_TRUE(f0.directions.isApprox(f0.R));
    EXPECT_TRUE(f.R.isApprox(f0.R));  // the orthogonal frame is unchanged
    double worst0 = 0, worst = 0;
    for (double e : manhattanFrameErrors(f0.directions, T)) worst0 = std::max(worst0, e);
    for (double e : manhattanFrameErrors(f.directions, T)) worst = std::max(worst, e);
    std::printf("trial %d: orthogonal %.3f deg, each %.3f deg, support %d %d %d\n", trial,
                rad2deg(worst0), rad2deg(worst), f.support[0], f.support[1], f.support[2]);
    EXPECT_GT(rad2deg(worst0), 0.6) << "trial " << trial;
    EXPECT_LT(rad2deg(worst), 0.4) << "trial " << trial;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.directions.col(c).norm(), 1.0, 1e-9);
  }
}

TEST(Vanishing, HeadingOfTiltedPannedCamera) {
  // Robot yaw 7 deg in a corridor along world x; camera panned 0.3 rad, tilted 0.1 rad down.
  const double yaw = deg2rad(7.0), pan = 0.3, tilt = 0.1;
  const Eigen::Matrix3d R_base_cam = baseToCamera(pan, tilt, 0.0);
  const Eigen::Matrix3d R_world_cam = rotationRPY(0, 0, yaw) * R_base_cam;
  const Eigen::Matrix3d R_cam_manh = R_world_cam.transpose();  // columns x, y, z of the world
  Eigen::Matrix3d R;
  R.col(0) = R_cam_manh.col(2), R.col(1) = R_cam_manh.col(0), R.col(2) = R_cam_manh.col(1);
  const auto segs = syntheticLines(R, 20, 15, 0.4, 9);
  const HeadingEstimate h = estimateHeading(segs, kK, R_base_cam, HeadingOptions());
  ASSERT_TRUE(h.valid) << h.reason;
  EXPECT_NEAR(rad2deg(h.heading), 7.0, 0.15);
  EXPECT_GT(h.variance, 0.0);
  EXPECT_LT(std::sqrt(h.variance), deg2rad(0.5));
  EXPECT_NEAR(h.camera_pitch, tilt, deg2rad(0.2));
  EXPECT_NEAR(h.camera_roll, 0.0, deg2rad(0.2));
  EXPECT_GE(h.supporting_lines, 50);
  // The non-orthogonal final step gives the same heading on an orthogonal scene.
  HeadingOptions alone;
  alone.refine_along_alone = true;
  const HeadingEstimate ha = estimateHeading(segs, kK, R_base_cam, alone);
  ASSERT_TRUE(ha.valid) << ha.reason;
  EXPECT_NEAR(rad2deg(ha.heading), 7.0, 0.15);
  // A tf prior that is off by 1 deg in tilt is corrected by the image.
  const HeadingEstimate h2 =
      estimateHeading(segs, kK, baseToCamera(pan, tilt + deg2rad(1.0), 0.0), HeadingOptions());
  ASSERT_TRUE(h2.valid) << h2.reason;
  EXPECT_NEAR(rad2deg(h2.heading), 7.0, 0.3);
  EXPECT_NEAR(h2.camera_pitch, tilt, deg2rad(0.3));
}

TEST(Vanishing, NoHeadingFromClutterOrTooFewEdges) {
  const Eigen::Matrix3d R_base_cam = baseToCamera(0, 0, 0);
  // People and clutter: random segments only.
  const auto clutter = syntheticLines(Eigen::Matrix3d::Identity(), 0, 150, 0.3, 4);
  const HeadingEstimate h = estimateHeading(clutter, kK, R_base_cam, HeadingOptions());
  EXPECT_FALSE(h.valid);
  EXPECT_FALSE(h.reason.empty());
  // Two segments are not evidence.
  const HeadingEstimate h2 = estimateHeading(
      std::vector<Segment>(clutter.begin(), clutter.begin() + 2), kK, R_base_cam, HeadingOptions());
  EXPECT_FALSE(h2.valid);
  EXPECT_FALSE(estimateHeading({}, kK, R_base_cam, HeadingOptions()).valid);
}

TEST(Vanishing, YorkUrbanImagesLooseBound) {
  const std::filesystem::path dir = std::filesystem::path(dataDir()) / "yud_train";
  ASSERT_TRUE(std::filesystem::exists(dir / "ground_truth.yaml"))
      << "York Urban data missing: " << dir
      << " (set EDGELOC_DATA_DIR to the shared data directory, see ../shared/data/README.md)";
  const YAML::Node gt = YAML::LoadFile((dir / "ground_truth.yaml").string());
  const Intrinsics K{gt["camera"]["fx"].as<double>(), gt["camera"]["fy"].as<double>(),
                     gt["camera"]["cx"].as<double>(), gt["camera"]["cy"].as<double>()};
  std::vector<double> errs, errs_each;
  int n = 0;
  for (const auto& im : gt["images"]) {
    if (n++ >= 6) break;
    const cv::Mat img =
        cv::imread((dir / (im["name"].as<std::string>() + ".jpg")).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(img.empty()) << im["name"].as<std::string>();
    Eigen::Matrix3d T;
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) T(r, k) = im["vp_dirs"][k][r].as<double>();
    const ManhattanFrame f =
        estimateManhattanFrame(detectSegments(img, EdgeOptions()), K, ManhattanFrameOptions());
    ASSERT_TRUE(f.valid);
    for (double e : manhattanFrameErrors(f.R, T)) errs.push_back(rad2deg(e));
    for (double e : manhattanFrameErrors(f.directions, T)) errs_each.push_back(rad2deg(e));
  }
  for (auto* v : {&errs, &errs_each}) {
    std::sort(v->begin(), v->end());
    EXPECT_LT((*v)[v->size() / 2], 2.0);  // the benchmark's median on all 51 is far lower
    EXPECT_LT((*v)[v->size() * 8 / 10], 5.0);
  }
}

// Edges and their Manhattan groups on real photos: York Urban's hand-labelled segments say which
// vanishing point each structural line belongs to. Each detected segment lying on a labelled one
// (both ends within 1.5 px of its line, at least half of it inside the labelled extent) must be
// grouped with the labelled vanishing point, by the frame estimated from the image itself.
TEST(Vanishing, YorkUrbanEdgeGroupsAgreeWithLabels) {
  const std::filesystem::path dir = std::filesystem::path(dataDir()) / "yud_train";
  ASSERT_TRUE(std::filesystem::exists(dir / "ground_truth.yaml")) << dir;
  const YAML::Node gt = YAML::LoadFile((dir / "ground_truth.yaml").string());
  const Intrinsics K{gt["camera"]["fx"].as<double>(), gt["camera"]["fy"].as<double>(),
                     gt["camera"]["cx"].as<double>(), gt["camera"]["cy"].as<double>()};
  int on_label = 0, agree = 0, grouped = 0;
  double labelled_len = 0, covered_len = 0;
  for (const auto& im : gt["images"]) {
    const std::string name = im["name"].as<std::string>();
    const cv::Mat img = cv::imread((dir / (name + ".jpg")).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(img.empty()) << name;
    Eigen::Matrix3d T;
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) T(r, k) = im["vp_dirs"][k][r].as<double>();
    struct Label {
      Eigen::Vector2d a, b;
      int vp;
    };
    std::vector<Label> labels;
    std::ifstream csv((dir / (name + ".segments.csv")).string());
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) {
      Label l;
      if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%d", &l.a.x(), &l.a.y(), &l.b.x(), &l.b.y(),
                      &l.vp) == 5)
        labels.push_back(l);
    }
    ASSERT_FALSE(labels.empty()) << name;
    const std::vector<Segment> segs = detectSegments(img, EdgeOptions());
    const ManhattanFrame f = estimateManhattanFrame(segs, K, ManhattanFrameOptions());
    ASSERT_TRUE(f.valid) << name;
    // Estimated directions in the ground truth's order (nearest direction per true one).
    Eigen::Matrix3d D;
    for (int k = 0; k < 3; ++k) {
      int best = 0;
      for (int c = 1; c < 3; ++c)
        if (std::abs(f.directions.col(c).dot(T.col(k))) >
            std::abs(f.directions.col(best).dot(T.col(k))))
          best = c;
      D.col(k) = f.directions.col(best);
    }
    for (const auto& l : labels) labelled_len += (l.b - l.a).norm();
    std::vector<char> covered(labels.size(), 0);
    for (const Segment& s : segs) {
      int hit = -1;
      for (size_t i = 0; i < labels.size() && hit < 0; ++i) {
        const Eigen::Vector2d a = labels[i].a, d = labels[i].b - labels[i].a;
        const double L = d.norm();
        if (L < 1.0) continue;
        const Eigen::Vector2d u = d / L, n(-u.y(), u.x());
        if (std::abs((s.p1 - a).dot(n)) > 1.5 || std::abs((s.p2 - a).dot(n)) > 1.5) continue;
        const double t1 = (s.p1 - a).dot(u), t2 = (s.p2 - a).dot(u);
        const double inside = std::min(L, std::max(t1, t2)) - std::max(0.0, std::min(t1, t2));
        if (inside >= 0.5 * s.length) hit = static_cast<int>(i);
      }
      if (hit < 0) continue;
      ++on_label;
      if (!covered[hit]) covered[hit] = 1, covered_len += (labels[hit].b - labels[hit].a).norm();
      const GroupedSegments g = groupSegments({s}, K, D, 0.035);
      const int group = !g.vertical.empty() ? 0 : !g.along.empty() ? 1 : !g.across.empty() ? 2 : 3;
      grouped += group < 3;
      agree += group == labels[hit].vp;
    }
  }
  std::printf(
      "York Urban: %d detected segments on labelled lines, %.1f %% grouped, %.1f %% with "
      "the labelled vanishing point; labelled length touched by a detection %.1f %%\n",
      on_label, 100.0 * grouped / on_label, 100.0 * agree / on_label,
      100.0 * covered_len / labelled_len);
  EXPECT_GT(on_label, 2000);
  EXPECT_GT(double(agree) / on_label, 0.9);
  EXPECT_GT(covered_len / labelled_len, 0.6);
}

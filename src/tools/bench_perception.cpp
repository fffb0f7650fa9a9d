// Timing and accuracy of the edge-stereo perception, against OpenCV's StereoSGBM on the same pairs.
//
//   rosrun edgeloc bench_perception [--json] [--pairs N] [--detector fld|lsd|edlines|canny]
//                                   [--yud DIR | --no-yud] [--threads N] [--repeats N]
//
// Stereo input: synthetic 640x480 pairs of a ray-cast corridor with known geometry
// (synthetic_corridor.h), seen through the nominal B21 head at random robot poses (heading
// -10..10 deg), pan (-0.3..0.3 rad) and tilt (0..0.15 rad); the processor takes any pair of
// mono8 cv::Mat, so rendered or recorded pairs can replace renderCorridor() when they exist. Real
// images: the York Urban training images (edges, Manhattan frame without prior, heading with the
// true vertical as the gravity prior). Timings are CPU time of the calling thread (the cost on one
// core; wall-clock on a shared machine measures its load), medians over the pairs of the fastest of
// --repeats runs (default 3) per pair, single-threaded OpenCV by default (--threads 1); the
// wall-clock median of the whole step is reported too (edge_stereo_wall_ms_median).
//
// Wall segments (issue 17, part 1), on a simulated bag instead:
//   rosrun edgeloc bench_perception --bag BAG --world maps/<site>/world.yaml [--json]
//        [--calib DIR] [--params DIR] [--every N] [--max-frames N] [--wall-* options]
// runs the EdgeStereo step with the shipped parameters (launch/params/edge_stereo.yaml) on the
// bag's stereo pairs, the camera pose from head.yaml and /ptu/state, and scores its wall segments
// against the world's true wall faces with the true pose (/ground_truth/pose):
// core/perception_eval.h WallScore.
#include <geometry_msgs/PoseStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "edgeloc/core/edge_stereo.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/perception_eval.h"
#include "edgeloc/core/pose_check.h"
#include "edgeloc/core/synthetic_corridor.h"
#include "edgeloc/core/world.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/image_input.h"
#include "edgeloc/ros/options.h"
#include "edgeloc/ros/param_reader.h"
#include "edgeloc/tools/cli.h"
#include "edgeloc/tools/joint_track.h"

using namespace edgeloc;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_bench_perception {

namespace {

// CPU time of the calling thread [ms]: the cost on one core, not the scheduler's delays on a
// shared machine (OpenCV runs single-threaded here, in the calling thread).
double cpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}
double msSince(double t0) { return cpuMs() - t0; }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(p * (v.size() - 1) + 0.5))];
}

const char* const kUsage =
    "usage: bench_perception [--json] [--pairs N] [--detector fld|lsd|edlines|canny]\n"
    "                        [--yud DIR | --no-yud] [--threads N]\n"
    "                        [--repeats N] [--no-subpixel]\n"
    "Times each edge-stereo stage on synthetic 640x480 corridor stereo pairs with known\n"
    "truth (edges on both images, vanishing point, matching + triangulation), checks their\n"
    "accuracy, runs OpenCV StereoSGBM on the same pairs, and times edges and vanishing\n"
    "points on the York Urban images (default $EDGELOC_DATA_DIR/yud_train, else "
    "../shared/data/yud_train). --no-subpixel: canny segments stay on Canny's pixels.\n"
    "Wall segments (issue 17) on a simulated bag instead of the synthetic pairs:\n"
    "  --bag BAG --world maps/<site>/world.yaml   score the bag's wall segments against the\n"
    "                    world's true wall faces (precision, error along the normal)\n"
    "  --calib DIR       head.yaml [<package>/calib/b21]\n"
    "  --params DIR      edge_stereo.yaml [<package>/launch/params]\n"
    "  --every N         every N-th stereo pair [1]; --max-frames N  at most N pairs\n"
    "  --wall-gate M     correct within M of a face along its normal [0.05]\n"
    "  --wall-min-length M, --wall-max-range M, --wall-behind-max M (0: rule off),\n"
    "  --wall-beyond-min M (0: rule off), --wall-beyond-max-start M,\n"
    "  --wall-no-band (band rule off), --wall-behind-unchecked-only (behind rule as before),\n"
    "  --wall-band-margin F, --wall-band-min-texture G, --wall-band-max-fit F,\n"
    "  --wall-stereo-tolerance PX, --wall-no-stereo (no line is checked),\n"
    "  --wall-require-stereo, --wall-min-contrast G   the WallSegmentOptions\n";

using tools::jnum;
using tools::JointTrack;

struct BagArgs {
  std::string bag, world, calib, params;
  int every = 1, max_frames = 1000000;
  bool json = false, wall_no_stereo = false, wall_no_band = false;
  bool wall_behind_unchecked_only = false;
  WallEvalOptions eval;
};

// The wall-segment benchmark on one simulated bag.
int runBag(const char* argv0, BagArgs a, EdgeStereoOptions overrides,
           const edgeloc::cli::Parser& given, edgeloc::cli::JsonStdout* jout) {
  const std::string pkg = packageDir(argv0);
  if (a.calib.empty()) a.calib = pkg + "/calib/b21";
  if (a.params.empty()) a.params = pkg + "/launch/params";
  ParamReader pe(a.params + "/edge_stereo.yaml", "edge_stereo");
  EdgeStereoOptions opt = loadEdgeStereoOptions(pe);
  allowRosKeys(pe);
  for (const auto& k : pe.finish())
    std::fprintf(stderr, "bench_perception: warning: unknown parameter %s/%s ignored\n",
                 pe.where().c_str(), k.c_str());
  opt.edges.detector = overrides.edges.detector;
  opt.edges.subpixel = overrides.edges.subpixel;
  const WallSegmentOptions& w = overrides.walls;
  if (given.given("--wall-min-length")) opt.walls.min_length = w.min_length;
  if (given.given("--wall-max-range")) opt.walls.max_range = w.max_range;
  if (given.given("--wall-behind-max")) opt.walls.behind_max = w.behind_max;
  if (given.given("--wall-beyond-min")) opt.walls.beyond_min = w.beyond_min;
  if (given.given("--wall-beyond-max-start")) opt.walls.beyond_max_start = w.beyond_max_start;
  if (given.given("--wall-band-margin")) opt.walls.band_margin = w.band_margin;
  if (given.given("--wall-band-max-fit")) opt.walls.band_max_fit = w.band_max_fit;
  if (given.given("--wall-band-min-texture")) opt.walls.band_min_texture = w.band_min_texture;
  if (a.wall_no_band) opt.walls.band_check = false;
  if (a.wall_behind_unchecked_only) opt.walls.behind_checked = false;
  if (given.given("--wall-stereo-tolerance")) opt.walls.stereo_tolerance_px = w.stereo_tolerance_px;
  if (given.given("--wall-min-contrast")) opt.walls.min_contrast = w.min_contrast;
  if (given.given("--wall-require-stereo")) opt.walls.require_stereo = true;
  if (a.wall_no_stereo) opt.walls.stereo_min_angle = kPi / 2;
  opt.validate();
  const EdgeStereoProcessor proc(opt);
  const World world = loadWorldYaml(a.world);
  const PerceptionTruth truth = perceptionTruthFromWorld(world, false);
  const HeadGeometry head = loadHeadYaml(a.calib + "/head.yaml");

  BagReader bag(a.bag);
  PoseChecker truth_poses(PoseCheckOptions{});
  JointTrack joints;
  long n_truth = 0;
  bag.forEach({"/ground_truth/pose", "/ptu/state"}, [&](const rosbag::MessageInstance& m) {
    if (m.getTopic() == "/ground_truth/pose") {
      if (auto ps = bag.as<geometry_msgs::PoseStamped>(m)) {
        truth_poses.addTruth(ps->header.stamp.toSec(), ros_conv::pose2FromPose(ps->pose));
        ++n_truth;
      }
      return;
    }
    auto js = bag.as<sensor_msgs::JointState>(m);
    if (!js) return;
    double pan = 0, tilt = 0;
    for (size_t i = 0; i < js->name.size() && i < js->position.size(); ++i) {
      if (js->name[i] == "ptu_pan") pan = js->position[i];
      if (js->name[i] == "ptu_tilt") tilt = js->position[i];
    }
    const double t = js->header.stamp.toSec();
    if (!std::isfinite(pan) || !std::isfinite(tilt) || (!joints.t.empty() && t <= joints.t.back()))
      return;
    joints.t.push_back(t);
    joints.pan.push_back(pan);
    joints.tilt.push_back(tilt);
  });
  if (n_truth == 0 || joints.t.empty())
    throw std::runtime_error(a.bag + ": needs /ground_truth/pose and /ptu/state (a simulated bag)");

  struct Pending {
    sensor_msgs::ImageConstPtr l, r;
    sensor_msgs::CameraInfoConstPtr lc, rc;
  };
  std::map<double, Pending> pending;
  WallScore score(a.eval);
  WallSegmentStats stats;
  std::vector<double> t_walls, per_frame;
  long pairs_seen = 0, processed = 0, skipped = 0, no_groups = 0;
  const std::string li = "/stereo/left/image_raw", lci = "/stereo/left/camera_info",
                    ri = "/stereo/right/image_raw", rci = "/stereo/right/camera_info";
  auto run = [&](const Pending& q) {
    if (processed >= a.max_frames || pairs_seen++ % a.every != 0) return;
    StereoInput si;
    const std::string err = prepareStereoInput(q.l, q.lc, q.r, q.rc, &si);
    if (!err.empty() || ros_conv::fromMsg(*q.lc).hasDistortion()) {
      ++skipped;
      return;
    }
    const double t = q.l->header.stamp.toSec();
    PerceptionView v;
    v.stamp = t;
    v.left = ros_conv::fromMsg(*q.lc);
    v.baseline = head.baseline;
    double pan = 0, tilt = 0;
    if (!truth_poses.truthAt(t, &v.map_to_base) || !joints.at(t, &pan, &tilt)) {
      ++skipped;
      return;
    }
    v.base_to_left_optical = head.baseToLeftOptical(pan, tilt);
    const EdgeStereoResult r = proc.process(si.left, si.right, si.stereo, v.base_to_left_optical);
    if (!r.ok()) {
      ++skipped;
      return;
    }
    ++processed;
    if (r.heading.supporting_lines == 0) ++no_groups;
    stats += r.wall_stats;
    t_walls.push_back(r.times.walls);
    per_frame.push_back(double(r.walls.size()));
    const WallFrameResult f = evaluateWallFrame(truth, v, r.walls, a.eval);
    if (std::getenv("EDGELOC_BENCH_DEBUG"))
      for (const auto& mt : f.matches) {
        const WallSegment& ws = r.walls[mt.segment];
        std::fprintf(stderr,
                     "wall t %.3f group %d checked %d range %.2f face %d error %+.3f base (%.2f, "
                     "%.2f)-(%.2f, %.2f) length_px %.0f contrast %.0f residual %+.2f\n",
                     t, ws.group, int(ws.stereo_checked), mt.range, mt.wall, mt.error, ws.a.x(),
                     ws.a.y(), ws.b.x(), ws.b.y(), ws.length_px, ws.contrast,
                     ws.disparity_residual_px);
      }
    score.add(f);
  };
  bag.forEach({li, lci, ri, rci}, [&](const rosbag::MessageInstance& m) {
    const std::string& topic = m.getTopic();
    double stamp = 0;
    Pending* q = nullptr;
    if (topic == li || topic == ri) {
      auto im = bag.as<sensor_msgs::Image>(m);
      if (!im) return;
      stamp = im->header.stamp.toSec();
      q = &pending[stamp];
      (topic == li ? q->l : q->r) = im;
    } else {
      auto ci = bag.as<sensor_msgs::CameraInfo>(m);
      if (!ci) return;
      stamp = ci->header.stamp.toSec();
      q = &pending[stamp];
      (topic == lci ? q->lc : q->rc) = ci;
    }
    if (q->l && q->r && q->lc && q->rc) {
      run(*q);
      pending.erase(stamp);
    }
    while (pending.size() > 20) pending.erase(pending.begin());
  });
  if (processed == 0) throw std::runtime_error(a.bag + ": no stereo pair could be scored");

  const double inf = std::numeric_limits<double>::infinity();
  long n_all = 0, n14 = 0, n2 = 0, e14 = 0, e2 = 0;
  const double prec = score.precisionInRange(0, inf, &n_all);
  const double prec14 = score.precisionInRange(1, 4, &n14);
  const double prec2 = score.precisionInRange(a.eval.band_min, a.eval.band_max, &n2);
  const double err14 = score.medianAbsErrorInRange(1, 4, &e14);
  const double err2 = score.medianAbsErrorInRange(a.eval.band_min, a.eval.band_max, &e2);
  const double serr14 = score.medianErrorInRange(1, 4);
  const double serr2 = score.medianErrorInRange(a.eval.band_min, a.eval.band_max);
  const double bands[4][2] = {{1, 2}, {2, 3}, {3, 4}, {0, inf}};
  if (a.json) {
    std::string j = "{\"bag\": " + jsonString(a.bag) + ", \"world\": " + jsonString(world.name) +
                    ", \"wall_frames\": " + std::to_string(processed) +
                    ", \"wall_frames_skipped\": " + std::to_string(skipped) +
                    ", \"wall_frames_without_groups\": " + std::to_string(no_groups) +
                    ", \"wall_segments\": " + std::to_string(n_all) +
                    ", \"wall_segments_per_frame\": " + jnum(double(n_all) / processed, 3) +
                    ", \"wall_precision\": " + jnum(prec) +
                    ", \"wall_precision_1_4m\": " + jnum(prec14) +
                    ", \"wall_segments_1_4m\": " + std::to_string(n14) +
                    ", \"wall_precision_2m\": " + jnum(prec2) +
                    ", \"wall_segments_2m\": " + std::to_string(n2) +
                    ", \"wall_err_median_1_4m_m\": " + jnum(err14, 5) +
                    ", \"wall_signed_err_median_1_4m_m\": " + jnum(serr14, 5) +
                    ", \"wall_with_face_1_4m\": " + std::to_string(e14) +
                    ", \"wall_err_median_2m_m\": " + jnum(err2, 5) +
                    ", \"wall_signed_err_median_2m_m\": " + jnum(serr2, 5) +
                    ", \"wall_with_face_2m\": " + std::to_string(e2);
    const char* names[3] = {"1_2m", "2_3m", "3_4m"};
    for (int b = 0; b < 3; ++b) {
      long n = 0;
      const double pr = score.precisionInRange(bands[b][0], bands[b][1], &n);
      j += std::string(", \"wall_precision_") + names[b] + "\": " + jnum(pr) +
           ", \"wall_err_median_" + names[b] +
           "_m\": " + jnum(score.medianAbsErrorInRange(bands[b][0], bands[b][1]), 5) +
           ", \"wall_segments_" + names[b] + "\": " + std::to_string(n);
    }
    j += ", \"wall_candidates\": " + std::to_string(stats.candidates) +
         ", \"wall_refused_weak\": " + std::to_string(stats.weak) +
         ", \"wall_refused_horizon\": " + std::to_string(stats.horizon) +
         ", \"wall_refused_range\": " + std::to_string(stats.range) +
         ", \"wall_refused_length\": " + std::to_string(stats.length) +
         ", \"wall_refused_stereo\": " + std::to_string(stats.stereo) +
         ", \"wall_refused_unchecked\": " + std::to_string(stats.unchecked) +
         ", \"wall_refused_beyond\": " + std::to_string(stats.beyond) +
         ", \"wall_refused_band\": " + std::to_string(stats.band) +
         ", \"wall_band_unsure\": " + std::to_string(stats.band_unsure) +
         ", \"wall_refused_behind\": " + std::to_string(stats.behind) +
         ", \"wall_accepted\": " + std::to_string(stats.accepted) +
         ", \"wall_accepted_stereo_checked\": " + std::to_string(stats.accepted_checked) +
         ", \"wall_ms_median\": " + jnum(median(t_walls), 3) +
         ", \"wall_ms_p90\": " + jnum(percentile(t_walls, 0.9), 3) + "}";
    jout->print(j);
  } else {
    std::printf("wall segments of %s (%s): %ld pairs scored (%ld skipped, %ld without groups)\n",
                a.bag.c_str(), world.name.c_str(), processed, skipped, no_groups);
    std::printf(
        "  candidates %d: refused weak %d, horizon %d, range %d, length %d, stereo %d, "
        "unchecked %d, beyond %d, band %d (no verdict %d), behind %d; accepted %d "
        "(%d stereo-checked)\n",
        stats.candidates, stats.weak, stats.horizon, stats.range, stats.length, stats.stereo,
        stats.unchecked, stats.beyond, stats.band, stats.band_unsure, stats.behind, stats.accepted,
        stats.accepted_checked);
    std::printf("  %ld segments (%.2f per pair), precision %.1f %% (within %.0f cm of a face)\n",
                n_all, double(n_all) / processed, 100 * prec, 100 * a.eval.gate);
    for (int b = 0; b < 3; ++b) {
      long n = 0;
      const double pr = score.precisionInRange(bands[b][0], bands[b][1], &n);
      std::printf("  %.0f-%.0f m: %ld segments, precision %.1f %%, median |error| %.2f cm\n",
                  bands[b][0], bands[b][1], n, 100 * pr,
                  100 * score.medianAbsErrorInRange(bands[b][0], bands[b][1]));
    }
    std::printf(
        "  1-4 m: precision %.1f %% of %ld, median |error| %.2f cm (signed %+.2f cm) over %ld "
        "with a face within %.0f cm\n",
        100 * prec14, n14, 100 * err14, 100 * serr14, e14, 100 * a.eval.search_gate);
    std::printf(
        "  %.2f-%.2f m: precision %.1f %% of %ld, median |error| %.2f cm (signed %+.2f cm) over "
        "%ld\n",
        a.eval.band_min, a.eval.band_max, 100 * prec2, n2, 100 * err2, 100 * serr2, e2);
    std::printf("  wall step %.3f ms CPU median (p90 %.3f)\n", median(t_walls),
                percentile(t_walls, 0.9));
  }
  return 0;
}

}  // namespace

int run(int argc, char** argv) {
  bool json = false, yud = true;
  int pairs = 20, threads = 1, repeats = 3;
  // The real data: $EDGELOC_DATA_DIR/yud_train, by default ../shared/data/yud_train.
  const char* data_env = std::getenv("EDGELOC_DATA_DIR");
  std::string yud_dir =
      std::string(data_env && *data_env ? data_env : "../shared/data") + "/yud_train";
  EdgeStereoOptions opt;
  BagArgs bag;
  edgeloc::cli::Parser p("bench_perception", kUsage);
  p.json(&json)
      .count("--pairs", &pairs, 1, 1e6)
      .count("--repeats", &repeats, 1, 1e6)
      .count("--threads", &threads, 0, 1024)
      .value("--detector",
             [&](const std::string& v) { opt.edges.detector = lineDetectorFromString(v); })
      .value("--yud", &yud_dir)
      .flag("--no-yud", &yud, false)
      .flag("--no-subpixel", &opt.edges.subpixel, false)
      .value("--bag", &bag.bag)
      .value("--world", &bag.world)
      .value("--calib", &bag.calib)
      .value("--params", &bag.params)
      .count("--every", &bag.every, 1, 1e6)
      .count("--max-frames", &bag.max_frames, 1, 1e9)
      .number("--wall-gate", &bag.eval.gate)
      .number("--wall-min-length", &opt.walls.min_length)
      .number("--wall-max-range", &opt.walls.max_range)
      .number("--wall-behind-max", &opt.walls.behind_max)
      .number("--wall-beyond-min", &opt.walls.beyond_min)
      .number("--wall-beyond-max-start", &opt.walls.beyond_max_start)
      .number("--wall-band-margin", &opt.walls.band_margin)
      .number("--wall-band-max-fit", &opt.walls.band_max_fit)
      .number("--wall-band-min-texture", &opt.walls.band_min_texture)
      .flag("--wall-no-band", &bag.wall_no_band)
      .flag("--wall-behind-unchecked-only", &bag.wall_behind_unchecked_only)
      .number("--wall-stereo-tolerance", &opt.walls.stereo_tolerance_px)
      .number("--wall-min-contrast", &opt.walls.min_contrast)
      .flag("--wall-require-stereo", &opt.walls.require_stereo)
      .flag("--wall-no-stereo", &bag.wall_no_stereo);
  try {
    if (!p.parse(argc, argv)) return 0;
    opt.validate();
    if (bag.bag.empty() != bag.world.empty())
      throw std::invalid_argument("--bag and --world go together");
    bag.eval.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  if (!bag.bag.empty()) {
    bag.json = json;
    // Loggers (the parameter loader's configuration line) write to stdout: --json keeps it for
    // the one object.
    edgeloc::cli::JsonStdout jout(p.jsonRequested());
    p.setJsonStdout(&jout);
    try {
      return runBag(argv[0], bag, opt, p, &jout);
    } catch (const std::exception& e) {
      return p.error(edgeloc::cli::kExitFailed, e.what());
    }
  }
  cv::setNumThreads(threads);
  const bool debug = std::getenv("EDGELOC_BENCH_DEBUG") != nullptr;

  StereoModel model;
  model.fx = model.fy = 500.0;
  model.cx = 319.5;
  model.cy = 239.5;
  model.width = 640;
  model.height = 480;
  const HeadGeometry head = nominalB21Head();
  model.baseline = head.baseline;
  const CorridorWorld world = CorridorWorld::random(7);
  const EdgeStereoProcessor proc(opt);

  // SGBM with the same disparity range (1 m to 4 m -> 25..100 px), rounded to 16.
  const int num_disp = ((int(std::ceil(model.disparityAt(opt.stereo.min_depth))) + 15) / 16) * 16;
  auto sgbm = cv::StereoSGBM::create(0, num_disp, 5, 8 * 25, 32 * 25, 1, 0, 10, 100, 1,
                                     cv::StereoSGBM::MODE_SGBM);

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> t_wall, t_el, t_er, t_vp, t_match, t_total, t_sgbm, head_err, roll_err,
      pitch_err;
  int n_valid = 0, n_match = 0, n_correct = 0, n_truth_visible = 0;
  std::vector<double> floor_err;
  for (int k = 0; k < pairs; ++k) {
    const double x = 1.0 + 8.0 * U(rng), y = -0.4 + 0.8 * U(rng);
    const double yaw = deg2rad(-10 + 20 * U(rng));
    const double pan = -0.3 + 0.6 * U(rng), tilt = 0.15 * U(rng);
    const Eigen::Isometry3d world_base = makeIsometry(x, y, 0, 0, 0, yaw);
    const Eigen::Isometry3d base_left = head.baseToLeftOptical(pan, tilt);
    const Eigen::Isometry3d base_right = head.baseToRightOptical(pan, tilt);
    const cv::Mat L = renderCorridor(world, world_base * base_left, model, 2.0, 100 + k);
    const cv::Mat R = renderCorridor(world, world_base * base_right, model, 2.0, 200 + k);

    // Warm-up on the first pair (allocations, OpenCV lazy init) is not timed.
    if (k == 0) {
      proc.process(L, R, model, base_left);
      cv::Mat d;
      sgbm->compute(L, R, d);
    }
    // Each pair is processed `repeats` times and the fastest run is kept (the machine is shared:
    // this removes scheduling noise, not work); the same is done for SGBM.
    EdgeStereoResult r = proc.process(L, R, model, base_left);
    for (int rep = 1; rep < repeats; ++rep) {
      EdgeStereoResult r2 = proc.process(L, R, model, base_left);
      if (r2.times.total < r.times.total) r = std::move(r2);
    }
    if (!r.ok())
      return p.error(edgeloc::cli::kExitFailed, "pair " + std::to_string(k) + ": " + r.message);
    t_el.push_back(r.times.edges_left);
    t_er.push_back(r.times.edges_right);
    t_vp.push_back(r.times.vanishing);
    t_match.push_back(r.times.matching);
    t_total.push_back(r.times.total);
    t_wall.push_back(r.times.total_wall);
    double best_sgbm = 1e30;
    for (int rep = 0; rep < repeats; ++rep) {
      cv::Mat disp;
      const double ts = cpuMs();
      sgbm->compute(L, R, disp);
      best_sgbm = std::min(best_sgbm, msSince(ts));
    }
    t_sgbm.push_back(best_sgbm);

    if (r.heading.valid) {
      ++n_valid;
      head_err.push_back(rad2deg(std::abs(angleDiff(r.heading.heading, wrapToManhattan(yaw)))));
      const Eigen::Vector3d up_true = base_left.linear().transpose() * Eigen::Vector3d::UnitZ();
      const Eigen::Vector2d rp = cameraRollPitchFromUp(up_true);
      roll_err.push_back(rad2deg(std::abs(r.heading.camera_roll - rp.x())));
      pitch_err.push_back(rad2deg(std::abs(r.heading.camera_pitch - rp.y())));
    }
    // Floor points against the true vertical edges (base_link).
    const Eigen::Isometry3d base_world = world_base.inverse();
    // All true edges count for the error; the visible count (at 1 m height) is for reference.
    std::vector<Eigen::Vector2d> truth;
    for (const auto& e : world.verticalEdges()) {
      const Eigen::Vector3d pb = base_world * Eigen::Vector3d(e.x(), e.y(), 1.0);
      truth.push_back(pb.head<2>());
      const Eigen::Vector3d pc = base_left.inverse() * pb;
      if (pc.z() < opt.stereo.min_depth || pc.z() > opt.stereo.max_depth) continue;
      const double u = model.fx * pc.x() / pc.z() + model.cx;
      if (u < 0 || u >= model.width) continue;
      ++n_truth_visible;
    }
    for (const auto& f : r.floor_points) {
      ++n_match;
      double best = 1e9;
      for (const auto& t : truth) best = std::min(best, (t - f.xy).norm());
      if (debug && best >= 0.10)
        std::fprintf(stderr,
                     "pair %d: floor point (%.2f, %.2f) depth %.2f length %.0f px is %.2f m from a "
                     "true edge\n",
                     k, f.xy.x(), f.xy.y(), f.depth, f.length_px, best);
      if (best < 0.10) {
        ++n_correct;
        floor_err.push_back(best * 100.0);
      }
    }
  }

  // York Urban: real images.
  std::vector<double> y_edges, y_frame, y_heading;
  int y_images = 0;
  if (yud) {
    const std::string gt_path = (std::filesystem::path(yud_dir) / "ground_truth.yaml").string();
    try {
      const YAML::Node gt = YAML::LoadFile(gt_path);
      const auto cam = gt["camera"];
      const Intrinsics K{cam["fx"].as<double>(), cam["fy"].as<double>(), cam["cx"].as<double>(),
                         cam["cy"].as<double>()};
      ManhattanFrameOptions mo;
      for (const auto& im : gt["images"]) {
        const std::string path =
            (std::filesystem::path(yud_dir) / (im["name"].as<std::string>() + ".jpg")).string();
        const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
        if (img.empty()) throw std::runtime_error("cannot read " + path);
        Eigen::Vector3d vert;
        for (int r = 0; r < 3; ++r) vert(r) = im["vp_dirs"][0][r].as<double>();
        if (vert.y() > 0) vert = -vert;  // up is -y in the optical frame
        // A camera rotation whose base z is the true up (for the prior-based heading).
        Eigen::Matrix3d R_base_cam;
        const Eigen::Vector3d zc = vert.normalized();
        Eigen::Vector3d xc = Eigen::Vector3d::UnitZ() - zc * zc.z();
        xc.normalize();
        R_base_cam.row(0) = xc.transpose();
        R_base_cam.row(2) = zc.transpose();
        R_base_cam.row(1) = zc.cross(xc).transpose();
        double te = 1e30, tf = 1e30, th = 1e30;
        std::vector<Segment> segs;
        for (int rep = 0; rep < repeats; ++rep) {
          double t0 = cpuMs();
          segs = detectSegments(img, opt.edges);
          te = std::min(te, msSince(t0));
          t0 = cpuMs();
          estimateManhattanFrame(segs, K, mo);
          tf = std::min(tf, msSince(t0));
          t0 = cpuMs();
          estimateHeading(segs, K, R_base_cam, opt.heading);
          th = std::min(th, msSince(t0));
        }
        y_edges.push_back(te);
        y_frame.push_back(tf);
        y_heading.push_back(th);
        ++y_images;
      }
    } catch (const std::exception& e) {
      return p.error(edgeloc::cli::kExitFailed, "York Urban data " + gt_path + ": " + e.what() +
                                                    " (pass --yud DIR or --no-yud)");
    }
  }

  const double es = median(t_total), sg = median(t_sgbm);
  const double precision = n_match ? double(n_correct) / n_match : 0.0;
  if (json) {
    std::printf(
        "{\"pairs\": %d, \"repeats\": %d, \"detector\": \"%s\", \"threads\": %d, "
        "\"edges_left_ms_median\": %.3f, "
        "\"edges_right_ms_median\": %.3f, \"vanishing_ms_median\": %.3f, "
        "\"matching_ms_median\": %.3f, \"edge_stereo_ms_median\": %.3f, "
        "\"edge_stereo_ms_p90\": %.3f, \"edge_stereo_wall_ms_median\": %.3f, \"sgbm_ms_median\": "
        "%.3f, \"sgbm_ratio\": %.2f, "
        "\"heading_valid_fraction\": %.3f, \"heading_err_deg_median\": %.3f, "
        "\"heading_err_deg_max\": %.3f, \"roll_err_deg_median\": %.3f, "
        "\"pitch_err_deg_median\": %.3f, \"floor_points_per_pair\": %.2f, "
        "\"visible_true_edges_per_pair\": %.2f, \"match_precision\": %.3f, "
        "\"floor_err_cm_median\": %.2f, \"yud_images\": %d, \"yud_edges_ms_median\": %.3f, "
        "\"yud_manhattan_ms_median\": %.3f, \"yud_heading_ms_median\": %.3f}\n",
        pairs, repeats, toString(opt.edges.detector), threads, median(t_el), median(t_er),
        median(t_vp), median(t_match), es, percentile(t_total, 0.9), median(t_wall), sg,
        es > 0 ? sg / es : 0.0, double(n_valid) / pairs, median(head_err),
        head_err.empty() ? 0.0 : *std::max_element(head_err.begin(), head_err.end()),
        median(roll_err), median(pitch_err), double(n_match) / pairs,
        double(n_truth_visible) / pairs, precision, median(floor_err), y_images, median(y_edges),
        median(y_frame), median(y_heading));
  } else {
    std::printf("edge-stereo on %d synthetic 640x480 pairs (detector %s, %d thread(s)), medians:\n",
                pairs, toString(opt.edges.detector), threads);
    std::printf(
        "  edges left %.2f ms, edges right %.2f ms, vanishing point %.2f ms, matching + "
        "triangulation %.2f ms\n",
        median(t_el), median(t_er), median(t_vp), median(t_match));
    std::printf("  wall-clock median of the whole step %.2f ms\n", median(t_wall));
    std::printf("  whole step %.2f ms CPU (p90 %.2f); StereoSGBM %.2f ms: %.1fx faster\n", es,
                percentile(t_total, 0.9), sg, es > 0 ? sg / es : 0.0);
    std::printf(
        "  heading valid %d/%d, error median %.3f deg max %.3f deg; roll err %.3f, pitch "
        "err %.3f deg\n",
        n_valid, pairs, median(head_err),
        head_err.empty() ? 0.0 : *std::max_element(head_err.begin(), head_err.end()),
        median(roll_err), median(pitch_err));
    std::printf(
        "  floor points %.1f per pair (%.1f true edges visible at 1-4 m), %.1f %% within "
        "10 cm of a true edge, median error %.2f cm\n",
        double(n_match) / pairs, double(n_truth_visible) / pairs, 100 * precision,
        median(floor_err));
    if (yud)
      std::printf(
          "York Urban %d images: edges %.2f ms, Manhattan frame (no prior) %.2f ms, "
          "heading (gravity prior) %.2f ms\n",
          y_images, median(y_edges), median(y_frame), median(y_heading));
  }
  return 0;
}

}  // namespace edgeloc_tool_bench_perception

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
#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "edgeloc/core/edge_stereo.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/synthetic_corridor.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;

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
    "../shared/data/yud_train). --no-subpixel: canny segments stay on Canny's pixels.\n";

}  // namespace

int main(int argc, char** argv) {
  bool json = false, yud = true;
  int pairs = 20, threads = 1, repeats = 3;
  // The real data: $EDGELOC_DATA_DIR/yud_train, by default ../shared/data/yud_train.
  const char* data_env = std::getenv("EDGELOC_DATA_DIR");
  std::string yud_dir =
      std::string(data_env && *data_env ? data_env : "../shared/data") + "/yud_train";
  EdgeStereoOptions opt;
  edgeloc::cli::Parser p("bench_perception", kUsage);
  p.json(&json)
      .count("--pairs", &pairs, 1, 1e6)
      .count("--repeats", &repeats, 1, 1e6)
      .count("--threads", &threads, 0, 1024)
      .value("--detector",
             [&](const std::string& v) { opt.edges.detector = lineDetectorFromString(v); })
      .value("--yud", &yud_dir)
      .flag("--no-yud", &yud, false)
      .flag("--no-subpixel", &opt.edges.subpixel, false);
  try {
    if (!p.parse(argc, argv)) return 0;
    opt.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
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

// York Urban benchmark of the Manhattan-frame estimator (no orientation prior).
//
//   rosrun edgeloc vp_benchmark --yud ../shared/data/yud_train [--json] [--detector fld]
//
// Error definition: for each image, the three estimated vanishing directions are matched to the
// three ground-truth directions by the permutation that minimises the sum of the sign-free angles
// acos(|d_est . d_true|); each of the three matched angles is one sample (3 per image). Median,
// mean and the fractions under 1, 2, 5, 10 deg are over all samples. An image where no frame is
// found counts 90 deg for each direction. ms_per_image: CPU time of edge detection plus the
// estimator (single thread).
#include <yaml-cpp/yaml.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include "edgeloc/core/edges.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/vanishing.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_vp_benchmark {

namespace {

// CPU time of the calling thread [ms] (the cost on one core, whatever else runs on the machine).
double cpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

const char* const kUsage =
    "usage: vp_benchmark --yud DIR [--json] [--detector fld|lsd|edlines|canny]\n"
    "                    [--iterations N] [--per-image] [--half even|odd]\n"
    "                    [--orthogonal | --refine-each] [--weight-contrast]\n"
    "                    [--prior-sigma RAD] [--direction-tolerance RAD] [--floor]\n"
    "Estimates the Manhattan frame of each York Urban image (DIR/ground_truth.yaml,\n"
    "DIR/<name>.jpg) without an orientation prior and prints the angular error of the\n"
    "vanishing directions (matched by the best permutation, sign-free): median, mean,\n"
    "fraction under 1, 2, 5, 10 deg, and ms per image.\n"
    "  --half even|odd   only the images at even / odd positions of ground_truth.yaml\n"
    "                    (0-based), to tune on one half and report the other\n"
    "  --refine-each     refine each direction on its own lines (not orthogonal)\n"
    "  --orthogonal      score the orthogonal frame only\n"
    "  --weight-contrast weight the lines by contrast as well as length\n"
    "  --prior-sigma R   --refine-each: prior towards the orthogonal frame [rad]\n"
    "  --direction-tolerance R  --refine-each: inlier angle [rad]\n"
    "  --gt-segments     estimate from the hand-labelled segments (<name>.segments.csv)\n"
    "                    instead of detected ones: what the estimator does on clean lines\n"
    "  --floor           also score the best orthogonal frame for each image's\n"
    "                    ground truth (the floor of any orthogonal estimator)\n";

}  // namespace

int run(int argc, char** argv) {
  std::string dir;
  bool json = false, per_image = false, floor = false, gt_segments = false, heading_mode = false;
  HeadingOptions ho;
  std::string half;
  EdgeOptions eo;
  ManhattanFrameOptions mo;
  edgeloc::cli::Parser p("vp_benchmark", kUsage);
  p.value("--yud", &dir)
      .json(&json)
      .flag("--per-image", &per_image)
      .flag("--floor", &floor)
      .flag("--gt-segments", &gt_segments)
      .flag("--heading", &heading_mode)
      .flag("--along-alone", &ho.refine_along_alone)
      .value("--half",
             [&](const std::string& v) {
               if (v != "even" && v != "odd")
                 throw std::invalid_argument("--half expects even or odd, got '" + v + "'");
               half = v;
             })
      .flag("--refine-each", &mo.refine_each_direction)
      .flag("--orthogonal", &mo.refine_each_direction, false)
      .flag("--weight-contrast", &mo.weight_by_contrast)
      .number("--direction-tolerance", &mo.direction_tolerance)
      .count("--seed", &mo.seed, 0, 4e9)
      .number("--length-exponent", &mo.direction_length_exponent)
      .number("--prior-sigma", &mo.direction_prior_sigma)
      .value("--detector", [&](const std::string& v) { eo.detector = lineDetectorFromString(v); })
      .count("--iterations", &mo.ransac_iterations, 1, 1e8);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (dir.empty()) throw std::invalid_argument("--yud DIR is required");
    eo.validate();
    mo.validate();
    ho.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }

  const std::string gt_path = (std::filesystem::path(dir) / "ground_truth.yaml").string();
  try {  // every failure below (a bad ground_truth.yaml too) ends in p.error()
    cv::setNumThreads(1);
    YAML::Node gt;
    Intrinsics K;
    try {
      gt = YAML::LoadFile(gt_path);
      const auto cam = gt["camera"];
      if (!cam) throw std::runtime_error("missing key 'camera'");
      K.fx = cam["fx"].as<double>();
      K.fy = cam["fy"].as<double>();
      K.cx = cam["cx"].as<double>();
      K.cy = cam["cy"].as<double>();
      if (!gt["images"] || !gt["images"].IsSequence())
        throw std::runtime_error("missing sequence 'images'");
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot read " + gt_path + ": " + e.what() +
                               " (check the path given with --yud)");
    }

    std::vector<double> errs, floor_errs;
    double total_ms = 0;
    int n_img = 0, index = -1;
    for (const auto& im : gt["images"]) {
      ++index;
      if ((half == "even" && index % 2 != 0) || (half == "odd" && index % 2 != 1)) continue;
      const std::string name = im["name"].as<std::string>();
      const std::string path = (std::filesystem::path(dir) / (name + ".jpg")).string();
      const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
      if (img.empty()) throw std::runtime_error("cannot read image " + path);
      Eigen::Matrix3d T;
      const auto d = im["vp_dirs"];
      if (!d || d.size() != 3)
        throw std::runtime_error(gt_path + ": image " + name + " needs 3 vp_dirs");
      for (int k = 0; k < 3; ++k)
        for (int r = 0; r < 3; ++r) T(r, k) = d[k][r].as<double>();
      const double t0 = cpuMs();
      std::vector<Segment> segs;
      if (gt_segments) {
        std::ifstream csv((std::filesystem::path(dir) / (name + ".segments.csv")).string());
        std::string line;
        std::getline(csv, line);  // header
        while (std::getline(csv, line)) {
          Segment g;
          double x1, y1, x2, y2;
          int vp;
          if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%d", &x1, &y1, &x2, &y2, &vp) != 5)
            continue;
          g.p1 = Eigen::Vector2d(x1, y1);
          g.p2 = Eigen::Vector2d(x2, y2);
          if (g.p2.y() < g.p1.y()) std::swap(g.p1, g.p2);
          g.length = (g.p2 - g.p1).norm();
          g.contrast = 30;
          g.contrast_sign = 1;
          segs.push_back(g);
        }
      } else {
        segs = detectSegments(img, eo);
      }
      if (heading_mode) {
        Eigen::Vector3d up = T.col(0).normalized();
        if (up.y() > 0) up = -up;  // up is -y in the optical frame
        // A base whose z is the true up and whose x is the optical axis' horizontal part.
        Eigen::Vector3d xb = Eigen::Vector3d::UnitZ() - up * up.z();
        xb.normalize();
        Eigen::Matrix3d R_base_cam;
        R_base_cam.row(0) = xb.transpose();
        R_base_cam.row(2) = up.transpose();
        R_base_cam.row(1) = up.cross(xb).transpose();
        const HeadingEstimate h = estimateHeading(segs, K, R_base_cam, ho);
        total_ms += cpuMs() - t0;
        ++n_img;
        // The true horizontal directions' azimuths in this base; the estimate's from its heading
        // (heading = wrapToManhattan(-azimuth of along)): error modulo 90 deg.
        double e = 90.0;
        if (h.valid) {
          e = 1e9;
          for (int k = 1; k < 3; ++k) {
            const Eigen::Vector3d b = R_base_cam * T.col(k);
            const double truth = wrapToManhattan(-std::atan2(b.y(), b.x()));
            e = std::min(e, std::abs(rad2deg(wrapToManhattan(h.heading - truth))));
          }
        }
        errs.push_back(e);
        if (per_image && !json)
          std::printf("%-10s segs %4zu lines %3d %3d %3d  heading err %6.2f deg%s\n", name.c_str(),
                      segs.size(), h.vertical_lines, h.along_lines, h.across_lines, e,
                      h.valid ? "" : (" (no heading: " + h.reason + ")").c_str());
        continue;
      }
      const ManhattanFrame f = estimateManhattanFrame(segs, K, mo);
      total_ms += cpuMs() - t0;
      ++n_img;
      std::array<double, 3> e{{kPi / 2, kPi / 2, kPi / 2}};
      if (f.valid) e = manhattanFrameErrors(f.directions, T);
      for (double x : e) errs.push_back(rad2deg(x));
      if (floor) {
        // The orthogonal matrix nearest the true directions (orthogonal Procrustes; the metric is
        // sign-free, so a reflection is as good as a rotation).
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(T, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Eigen::Matrix3d O = svd.matrixU() * svd.matrixV().transpose();
        for (double x : manhattanFrameErrors(O, T)) floor_errs.push_back(rad2deg(x));
      }
      if (per_image && !json)
        std::printf("%-10s segs %4zu support %3d %3d %3d  err %6.2f %6.2f %6.2f deg\n",
                    name.c_str(), segs.size(), f.support[0], f.support[1], f.support[2],
                    rad2deg(e[0]), rad2deg(e[1]), rad2deg(e[2]));
    }
    if (errs.empty()) throw std::runtime_error("no images in " + gt_path);
    struct Stats {
      double median, mean, f1, f2, f5, f10;
    };
    auto stats = [](std::vector<double> s) {
      std::sort(s.begin(), s.end());
      const size_t n = s.size();
      Stats st;
      st.median = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
      st.mean = 0;
      for (double x : s) st.mean += x;
      st.mean /= n;
      auto frac = [&](double t) {
        return double(std::count_if(s.begin(), s.end(), [&](double x) { return x < t; })) / n;
      };
      st.f1 = frac(1), st.f2 = frac(2), st.f5 = frac(5), st.f10 = frac(10);
      return st;
    };
    const size_t n = errs.size();
    const Stats st = stats(errs);
    const double median = st.median, mean = st.mean;
    auto frac = [&](double t) { return t == 1 ? st.f1 : t == 2 ? st.f2 : t == 5 ? st.f5 : st.f10; };
    const double ms = total_ms / n_img;
    if (json) {
      std::printf(
          "{\"images\": %d, \"detector\": \"%s\", \"median_deg\": %.4f, \"mean_deg\": %.4f, "
          "\"frac_under_1\": %.4f, \"frac_under_2\": %.4f, \"frac_under_5\": %.4f, "
          "\"frac_under_10\": %.4f, \"ms_per_image\": %.3f, \"refine_each\": %s, \"heading\": %s",
          n_img, toString(eo.detector), median, mean, frac(1), frac(2), frac(5), frac(10), ms,
          mo.refine_each_direction ? "true" : "false",
          heading_mode ? (ho.refine_along_alone ? "\"along_alone\"" : "\"orthogonal\"") : "null");
      if (floor) {
        const Stats fl = stats(floor_errs);
        std::printf(
            ", \"floor\": {\"median_deg\": %.4f, \"mean_deg\": %.4f, \"frac_under_1\": %.4f, "
            "\"frac_under_2\": %.4f, \"frac_under_5\": %.4f}",
            fl.median, fl.mean, fl.f1, fl.f2, fl.f5);
      }
      std::printf("}\n");
    } else {
      std::printf("York Urban (%s): %d images, %zu %s, detector %s\n", dir.c_str(), n_img, n,
                  heading_mode ? "headings (true vertical as the prior)" : "vanishing directions",
                  toString(eo.detector));
      std::printf("  median %.2f deg  mean %.2f deg\n", median, mean);
      std::printf("  under 1 deg %.1f %%  2 deg %.1f %%  5 deg %.1f %%  10 deg %.1f %%\n",
                  100 * frac(1), 100 * frac(2), 100 * frac(5), 100 * frac(10));
      if (heading_mode)
        std::printf("  %.2f ms per image (edges + heading%s)\n", ms,
                    ho.refine_along_alone ? ", along direction refined alone" : "");
      else
        std::printf("  %.2f ms per image (edges + Manhattan frame%s)\n", ms,
                    mo.refine_each_direction ? ", each direction refined" : ", orthogonal");
      if (floor) {
        const Stats fl = stats(floor_errs);
        std::printf(
            "  orthogonal floor (best orthogonal frame per image): median %.2f deg  mean %.2f deg"
            "  under 1 deg %.1f %%  2 deg %.1f %%  5 deg %.1f %%\n",
            fl.median, fl.mean, 100 * fl.f1, 100 * fl.f2, 100 * fl.f5);
      }
      std::printf(
          "  reference (Dubska et al. 2013, all 102 images): median 1.28 deg, 41 %% < 1 deg, "
          "95 %% < 5 deg\n");
    }
    return 0;
  } catch (const YAML::Exception& e) {  // a key missing or of the wrong type in an image entry
    return p.error(edgeloc::cli::kExitFailed, gt_path + ": " + e.what());
  } catch (const std::exception& e) {
    return p.error(edgeloc::cli::kExitFailed, e.what());
  }
}

}  // namespace edgeloc_tool_vp_benchmark

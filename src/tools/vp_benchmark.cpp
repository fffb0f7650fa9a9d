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

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include "edgeloc/core/cli_args.h"
#include "edgeloc/core/edges.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/vanishing.h"

using namespace edgeloc;

namespace {

// CPU time of the calling thread [ms] (the cost on one core, whatever else runs on the machine).
double cpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

void usage() {
  std::cout << "usage: vp_benchmark --yud DIR [--json] [--detector fld|lsd|edlines|canny]\n"
               "                    [--iterations N] [--per-image]\n"
               "Estimates the Manhattan frame of each York Urban image (DIR/ground_truth.yaml,\n"
               "DIR/<name>.jpg) without an orientation prior and prints the angular error of the\n"
               "vanishing directions (matched by the best permutation, sign-free): median, mean,\n"
               "fraction under 1, 2, 5, 10 deg, and ms per image.\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir;
  bool json = false, per_image = false;
  EdgeOptions eo;
  ManhattanFrameOptions mo;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() { return edgeloc::optionValue(argc, argv, i); };
      if (a == "--yud")
        dir = next();
      else if (a == "--json")
        json = true;
      else if (a == "--per-image")
        per_image = true;
      else if (a == "--detector")
        eo.detector = lineDetectorFromString(next());
      else if (a == "--iterations")
        mo.ransac_iterations = std::stoi(next());
      else if (a == "--help" || a == "-h") {
        usage();
        return 0;
      } else
        throw std::invalid_argument("unknown option '" + a + "' (see --help)");
    }
    if (dir.empty()) throw std::invalid_argument("--yud DIR is required");
    eo.validate();
    mo.validate();
  } catch (const std::exception& e) {
    const std::string m = e.what();
    std::cerr << "vp_benchmark: " << m
              << (m.find("--help") == std::string::npos ? " (see --help)" : "") << "\n";
    return 2;
  }

  cv::setNumThreads(1);
  const std::string gt_path = (std::filesystem::path(dir) / "ground_truth.yaml").string();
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
    std::cerr << "vp_benchmark: cannot read " << gt_path << ": " << e.what()
              << " (check the path given with --yud)\n";
    return 1;
  }

  std::vector<double> errs;
  double total_ms = 0;
  int n_img = 0;
  for (const auto& im : gt["images"]) {
    const std::string name = im["name"].as<std::string>();
    const std::string path = (std::filesystem::path(dir) / (name + ".jpg")).string();
    const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) {
      std::cerr << "vp_benchmark: cannot read image " << path << "\n";
      return 1;
    }
    Eigen::Matrix3d T;
    const auto d = im["vp_dirs"];
    if (!d || d.size() != 3) {
      std::cerr << "vp_benchmark: " << gt_path << ": image " << name << " needs 3 vp_dirs\n";
      return 1;
    }
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) T(r, k) = d[k][r].as<double>();
    const double t0 = cpuMs();
    const auto segs = detectSegments(img, eo);
    const ManhattanFrame f = estimateManhattanFrame(segs, K, mo);
    total_ms += cpuMs() - t0;
    ++n_img;
    std::array<double, 3> e{{kPi / 2, kPi / 2, kPi / 2}};
    if (f.valid) e = manhattanFrameErrors(f.R, T);
    for (double x : e) errs.push_back(rad2deg(x));
    if (per_image && !json)
      std::printf("%-10s segs %4zu support %3d %3d %3d  err %6.2f %6.2f %6.2f deg\n", name.c_str(),
                  segs.size(), f.support[0], f.support[1], f.support[2], rad2deg(e[0]),
                  rad2deg(e[1]), rad2deg(e[2]));
  }
  if (errs.empty()) {
    std::cerr << "vp_benchmark: no images in " << gt_path << "\n";
    return 1;
  }
  std::vector<double> s = errs;
  std::sort(s.begin(), s.end());
  const size_t n = s.size();
  const double median = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  double mean = 0;
  for (double x : s) mean += x;
  mean /= n;
  auto frac = [&](double t) {
    return double(std::count_if(s.begin(), s.end(), [&](double x) { return x < t; })) / n;
  };
  const double ms = total_ms / n_img;
  if (json) {
    std::printf(
        "{\"images\": %d, \"detector\": \"%s\", \"median_deg\": %.4f, \"mean_deg\": %.4f, "
        "\"frac_under_1\": %.4f, \"frac_under_2\": %.4f, \"frac_under_5\": %.4f, "
        "\"frac_under_10\": %.4f, \"ms_per_image\": %.3f}\n",
        n_img, toString(eo.detector), median, mean, frac(1), frac(2), frac(5), frac(10), ms);
  } else {
    std::printf("York Urban (%s): %d images, %zu vanishing directions, detector %s\n", dir.c_str(),
                n_img, n, toString(eo.detector));
    std::printf("  median %.2f deg  mean %.2f deg\n", median, mean);
    std::printf("  under 1 deg %.1f %%  2 deg %.1f %%  5 deg %.1f %%  10 deg %.1f %%\n",
                100 * frac(1), 100 * frac(2), 100 * frac(5), 100 * frac(10));
    std::printf("  %.2f ms per image (edges + Manhattan frame)\n", ms);
    std::printf(
        "  reference (Dubska et al. 2013, all 102 images): median 1.28 deg, 41 %% < 1 deg, "
        "95 %% < 5 deg\n");
  }
  return 0;
}

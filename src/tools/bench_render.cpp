// bench_render: the renderer's speed and what its speed options do to the pixels (issue 14 item
// 4). Renders the stereo pairs of a scenario (clean images: no sensor model, no bag) with the
// default RenderOptions and, with --compare, also with the speed options off (the renderer
// before issue 14 item 4), in alternating blocks of frames so both see the same machine load
// (one renderer alive at a time: MRPT makes a CFBORender's EGL context current only when it is
// built, and its destructor terminates the display all of them share). Prints the
// CPU time per stereo frame (user + system of the whole process, Mesa's rasteriser threads
// included) and the wall time, and the grey-level differences between the two renderers.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/world.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/sim/motion.h"
#include "edgeloc/sim/people.h"
#include "edgeloc/sim/renderer.h"
#include "edgeloc/sim/scenario.h"
#include "edgeloc/sim/world_scene.h"
#include "edgeloc/tools/cli.h"
#include "edgeloc/tools/site_paths.h"

using namespace edgeloc;
namespace fs = std::filesystem;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_bench_render {

namespace {

const char* kUsage =
    "Usage: bench_render --world maps/<site>/world.yaml --scenario maps/<site>/scenarios/X.yaml\n"
    "                    [--calib DIR] [--frames N] [--supersample N] [--width W --height H]\n"
    "                    [--compare] [--reference] [--json]\n"
    "Renders N stereo pairs of the scenario (clean images: no sensor model, no bag writing) and\n"
    "prints the stereo frames/s and the CPU time per stereo frame (user + system of the process,\n"
    "the software rasteriser's threads included).\n"
    "  --calib DIR     left.yaml, right.yaml, head.yaml (default: <repo>/calib/b21)\n"
    "  --frames N      stereo frames, one per camera period from the start (default 100)\n"
    "  --supersample N samples per pixel axis (default 2)\n"
    "  --reference     render with the speed options off (RenderOptions cull_back_faces,\n"
    "                  opaque_no_blend, grey_target): the renderer before issue 14 item 4\n"
    "  --no-cull       the default renderer without back-face culling\n"
    "  --blend         the default renderer with MRPT's blending left on (and so no grey target)\n"
    "  --rgb-target    the default renderer reading MRPT's RGB framebuffer\n"
    "  --compare       render every frame with both (alternating blocks of 10 frames) and\n"
    "                  print the grey-level differences: mean and max |a - b|, differing pixels\n"
    "  --json          one JSON object on stdout\n";

double cpuSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec +
         1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

struct Timing {
  double cpu = 0.0, wall = 0.0;  ///< [s], summed over the frames
  void add(double c, double w) {
    cpu += c;
    wall += w;
  }
};

}  // namespace

int run(int argc, char** argv) {
  std::string world_path, scenario_path, calib_dir;
  int frames = 100, supersample = sim::RenderOptions().supersample, width = 0, height = 0;
  bool compare = false, reference = false, json = false, no_cull = false, no_blend_off = false,
       rgb_target = false;
  cli::JsonStdout json_out(cli::hasFlag(argc, argv, "--json"));
  cli::Parser p("bench_render", kUsage);
  p.setJsonStdout(&json_out);
  p.value("--world", &world_path)
      .value("--scenario", &scenario_path)
      .value("--calib", &calib_dir)
      .count("--frames", &frames, 1, 1e6)
      .count("--supersample", &supersample, 1, 4)
      .count("--width", &width, 0, 20000)
      .count("--height", &height, 0, 20000)
      .flag("--compare", &compare)
      .flag("--reference", &reference)
      .flag("--no-cull", &no_cull)
      .flag("--blend", &no_blend_off)
      .flag("--rgb-target", &rgb_target)
      .json(&json);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (world_path.empty() || scenario_path.empty())
      throw std::invalid_argument("--world and --scenario are required");
    if (compare && reference) throw std::invalid_argument("--compare already renders both");
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  try {
    if (calib_dir.empty()) calib_dir = tools::defaultCalibDir(world_path);
    const World world = loadWorldYaml(world_path);
    const sim::Scenario sc = sim::loadScenarioYaml(scenario_path);
    const CameraInfo left = loadCameraInfoYaml(calib_dir + "/left.yaml");
    const HeadGeometry head = loadHeadYaml(calib_dir + "/head.yaml");
    sim::RenderOptions fast;
    fast.width = width > 0 ? width : left.width;
    fast.height = height > 0 ? height : left.height;
    fast.supersample = supersample;
    sim::RenderOptions ref = fast;
    ref.cull_back_faces = false;
    ref.opaque_no_blend = false;
    ref.grey_target = false;
    if (no_cull) fast.cull_back_faces = false;
    if (no_blend_off) fast.opaque_no_blend = false;
    if (rgb_target) fast.grey_target = false;
    sim::WorldSceneOptions so;
    so.include_unmapped = sc.include_unmapped;
    so.seed = sc.seed;
    const auto t_build = std::chrono::steady_clock::now();
    const sim::Scene scene = sim::buildWorldScene(world, so);
    const CameraInfo cam = sim::scaleCameraInfo(left, fast.width, fast.height);
    const double scene_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_build).count();
    const sim::PathFollower path(sc.start, sc.start_pan, sc.start_tilt, sc.segments, sc.motion,
                                 sc.kidnap);
    Timing t_main, t_ref;
    double sum_diff = 0.0, max_diff = 0.0;
    long long n_px = 0, n_differ = 0;
    int textures = 0;
    // Frames [k0, k1) with a renderer of its own, and their images.
    auto renderBlock = [&](const sim::RenderOptions& ro, int k0, int k1, Timing& acc) {
      sim::Renderer r(scene, cam, ro);
      textures = r.textureCount();
      std::vector<cv::Mat> out;
      bool warm = false;  // the first render (texture upload, shader compilation) is not timed
      for (int k = k0; k < k1; ++k) {
        const double t = std::min(path.duration(), 0.033 + k / sc.camera_rate);
        const sim::RobotState st = path.stateAt(t);
        std::vector<sim::Part> people;
        for (const sim::PersonSpec& ps : sc.people) {
          const sim::PersonState ps_t = sim::personStateAt(ps, t);
          if (!ps_t.visible) continue;
          const auto parts = sim::personParts(ps, ps_t);
          people.insert(people.end(), parts.begin(), parts.end());
        }
        r.setDynamicParts(people);
        const Eigen::Isometry3d map_T_base = st.pose.toIsometry(0.0);
        for (int c = 0; c < 2; ++c) {
          const Eigen::Isometry3d T =
              map_T_base * (c == 0 ? head.baseToLeftOptical(st.pan, st.tilt)
                                   : head.baseToRightOptical(st.pan, st.tilt));
          if (!warm) {
            r.render(T);
            warm = true;
          }
          const double c0 = cpuSeconds();
          const auto w0 = std::chrono::steady_clock::now();
          out.push_back(r.render(T));
          acc.add(cpuSeconds() - c0,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
        }
      }
      return out;
    };
    const int block = compare ? 10 : frames;
    for (int k0 = 0; k0 < frames; k0 += block) {
      const int k1 = std::min(frames, k0 + block);
      const std::vector<cv::Mat> a = renderBlock(reference ? ref : fast, k0, k1, t_main);
      if (!compare) continue;
      const std::vector<cv::Mat> b = renderBlock(ref, k0, k1, t_ref);
      for (size_t i = 0; i < a.size(); ++i) {
        cv::Mat d;
        cv::absdiff(a[i], b[i], d);
        double mx = 0.0;
        cv::minMaxLoc(d, nullptr, &mx);
        max_diff = std::max(max_diff, mx);
        sum_diff += cv::sum(d)[0];
        n_px += static_cast<long long>(d.total());
        n_differ += cv::countNonZero(d);
      }
    }
    auto ms = [&](const Timing& t) { return 1e3 * t.cpu / frames; };
    auto fps = [&](const Timing& t) { return frames / std::max(1e-9, t.wall); };
    const char* mode = reference ? "reference" : "default";
    if (json) {
      std::ostringstream os;
      os.precision(6);
      os << "{\"world\": " << jsonString(world_path)
         << ", \"scenario\": " << jsonString(scenario_path) << ", \"frames\": " << frames
         << ", \"width\": " << fast.width << ", \"height\": " << fast.height
         << ", \"supersample\": " << supersample << ", \"textures\": " << textures
         << ", \"quads\": " << scene.quads.size() << ", \"scene_s\": " << scene_s
         << ", \"mode\": \"" << mode << "\", \"cpu_ms_per_stereo_frame\": " << ms(t_main)
         << ", \"stereo_frames_per_s\": " << fps(t_main);
      if (compare)
        os << ", \"reference\": {\"cpu_ms_per_stereo_frame\": " << ms(t_ref)
           << ", \"stereo_frames_per_s\": " << fps(t_ref)
           << "}, \"diff\": {\"mean\": " << sum_diff / std::max<long long>(1, n_px)
           << ", \"max\": " << max_diff << ", \"differing_pixels\": " << n_differ
           << ", \"pixels\": " << n_px << "}";
      os << "}";
      json_out.print(os.str());
    } else {
      std::printf(
          "%s, %s: %d stereo frames %dx%d, supersample %d; %zu quads in %d textures, "
          "scene %.2f s\n",
          world_path.c_str(), scenario_path.c_str(), frames, fast.width, fast.height, supersample,
          scene.quads.size(), textures, scene_s);
      std::printf("  %-9s  %6.1f ms CPU per stereo frame  %5.1f stereo frames/s (render only)\n",
                  mode, ms(t_main), fps(t_main));
      if (compare) {
        std::printf("  %-9s  %6.1f ms CPU per stereo frame  %5.1f stereo frames/s (render only)\n",
                    "reference", ms(t_ref), fps(t_ref));
        std::printf(
            "  |default - reference|: mean %.5f, max %.0f grey levels; %lld of %lld pixels "
            "differ\n",
            sum_diff / std::max<long long>(1, n_px), max_diff, n_differ, n_px);
      }
    }
    return 0;
  } catch (const std::exception& e) {
    return p.error(cli::kExitFailed, e.what());
  }
}

}  // namespace edgeloc_tool_bench_render

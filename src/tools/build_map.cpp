// build_map: the mapping run (issue 16). From a floor plan's walls (plan_to_map) and one
// recorded drive from a known start, the robot's path and the building's vertical edges are
// estimated together (edgeloc/core/mapper.h) and written as a map.yaml the localizer can use.
// Thin shell: the bag is read here, the estimation is the core's. docs/mapping.md.
//   rosrun edgeloc build_map --bag run.bag --walls maps/mysite/plan_map.yaml --initial 1,1,0
//       --out maps/mysite/map.yaml
// A raw recording (stereo images, camera_info, tf, pan-tilt joint states, as teleop_record.launch
// writes it) first goes through `localize_bag --perception-only` (EdgeStereo and MapFusion with
// the same parameter files); a bag that already holds /edgeloc/local_map is read directly.
#include <geometry_msgs/PoseStamped.h>
#include <sys/wait.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "edgeloc/core/cli_args.h"
#include "edgeloc/core/evaluation.h"
#include "edgeloc/core/map_source.h"
#include "edgeloc/core/mapper.h"
#include "edgeloc/core/tum.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/msg_conversions.h"
#include "edgeloc/ros/options.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;
namespace fs = std::filesystem;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_build_map {

namespace {

const char* const kUsage =
    "usage: build_map --bag RUN.bag --walls PLAN_MAP.yaml --initial X,Y,YAW --out MAP.yaml\n"
    "                 [options]\n"
    "Learns the vertical edges of a building from one drive: the robot's path and the edges are\n"
    "estimated together from the odometry, the vanishing-point heading, the plan's walls and the\n"
    "re-sightings of each edge (include/edgeloc/core/mapper.h). An edge enters the map after\n"
    "min_sightings consistent sightings from camera positions min_baseline apart\n"
    "(launch/params/mapping.yaml). The output is the plan's walls with the learned edges.\n"
    "  --bag FILE         a recorded drive (stereo images + camera_info, /tf, /ptu/state), or a\n"
    "                     bag of `localize_bag --perception-only` (/edgeloc/local_map,\n"
    "                     /edgeloc/heading, /tf)\n"
    "  --walls FILE       the building's walls: a map.yaml (plan_to_map's output; its edges are\n"
    "                     ignored) or a world.yaml\n"
    "  --initial X,Y,YAW  the robot's pose at the bag's start [m, m, rad]\n"
    "  --out FILE         map.yaml to write\n"
    "  --calib DIR        head.yaml of the pan-tilt head [<edgeloc>/calib/b21]\n"
    "  --params DIR       edge_stereo.yaml, map_fusion.yaml, localization.yaml (wall model),\n"
    "                     mapping.yaml [<edgeloc>/launch/params]\n"
    "  --left NS --right NS --odom-frame F --base-frame F  as localize_bag\n"
    "  --keep-perception FILE  keep the perception bag of a raw recording here (default: a\n"
    "                     temporary file, removed)\n"
    "  --png FILE         draw the plan, the path and the learned edges with their 3-sigma\n"
    "                     ellipses (drawn 10x enlarged)\n"
    "  --path-out FILE    the keyframe path as TUM (map -> base_link)\n"
    "  --all-candidates   also write the edges that failed the acceptance (source\n"
    "                     \"candidate\"), to look at\n"
    "  --list             print every candidate edge (seen twice or more) on stderr: position,\n"
    "                     sightings, baseline, std, detection ratio, height, the rules it failed\n"
    "  --json             one JSON summary object on stdout\n"
    "  --quiet            no progress line\n"
    "With /ground_truth/pose in the bag (simulated runs) the path error is printed too.\n"
    "Exit status: 0 map written, 1 input refused or no edge learned, 2 bad arguments.";

struct Args {
  std::string bag, walls, out, calib, params, keep, png, path_out;
  std::string left = "/stereo/left", right = "/stereo/right", odom_frame = "odom",
              base_frame = "base_link";
  bool initial = false, json = false, quiet = false, all = false, list = false;
  Pose2 initial_pose;
};

// Runs argv (no shell); the exit status, -1 when it could not run or was killed.
int runProgram(const std::vector<std::string>& args) {
  std::vector<char*> av;
  for (const auto& s : args) av.push_back(const_cast<char*>(s.c_str()));
  av.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    // The child's stdout goes to stderr: build_map's stdout carries only its own summary.
    dup2(STDERR_FILENO, STDOUT_FILENO);
    execv(av[0], av.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct Drawing {
  double res = 0.02, x0 = 0, y0 = 0;
  int w = 0, h = 0;
  cv::Point px(const Eigen::Vector2d& p) const {
    return cv::Point(static_cast<int>(std::lround((p.x() - x0) / res)),
                     static_cast<int>(std::lround(h - 1 - (p.y() - y0) / res)));
  }
};

void drawPng(const std::string& path, const GlobalMap& plan, const std::vector<LearnedEdge>& edges,
             const std::vector<std::pair<double, Pose2>>& keyframes) {
  Eigen::Vector4d b = plan.bounds();
  for (const auto& k : keyframes) {
    b[0] = std::min(b[0], k.second.x);
    b[1] = std::min(b[1], k.second.y);
    b[2] = std::max(b[2], k.second.x);
    b[3] = std::max(b[3], k.second.y);
  }
  Drawing d;
  d.x0 = b[0] - 0.5;
  d.y0 = b[1] - 0.5;
  d.res = std::max(0.01, std::max(b[2] - b[0] + 1, b[3] - b[1] + 1) / 3000.0);
  d.w = static_cast<int>((b[2] - b[0] + 1) / d.res) + 1;
  d.h = static_cast<int>((b[3] - b[1] + 1) / d.res) + 1;
  cv::Mat img(d.h, d.w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (const MapWall& w : plan.walls) cv::line(img, d.px(w.a), d.px(w.b), cv::Scalar(0, 0, 0), 2);
  for (std::size_t i = 1; i < keyframes.size(); ++i)
    cv::line(img, d.px(keyframes[i - 1].second.translation()),
             d.px(keyframes[i].second.translation()), cv::Scalar(200, 120, 0), 1);
  for (const LearnedEdge& e : edges) {
    const cv::Scalar c = e.accepted ? cv::Scalar(0, 0, 220) : cv::Scalar(160, 160, 160);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(e.cov);
    const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    const Eigen::Vector2d ax = es.eigenvectors().col(1);
    const double ang = -std::atan2(ax.y(), ax.x()) * 180.0 / kPi;
    // 3 sigma, 10x enlarged (a 1 cm std is 0.3 m on the drawing).
    const cv::Size axes(std::max(1, static_cast<int>(30.0 * ev[1] / d.res)),
                        std::max(1, static_cast<int>(30.0 * ev[0] / d.res)));
    if (e.accepted) cv::ellipse(img, d.px(e.p), axes, ang, 0, 360, c, 1);
    cv::circle(img, d.px(e.p), e.accepted ? 3 : 2, c, cv::FILLED);
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write the PNG");
}

}  // namespace

int run(int argc, char** argv) {
  cli::Parser p("build_map", kUsage);
  Args a;
  try {
    p.value("--bag", &a.bag)
        .value("--walls", &a.walls)
        .value("--out", &a.out)
        .value("--calib", &a.calib)
        .value("--params", &a.params)
        .value("--left", &a.left)
        .value("--right", &a.right)
        .value("--odom-frame", &a.odom_frame)
        .value("--base-frame", &a.base_frame)
        .value("--keep-perception", &a.keep)
        .value("--png", &a.png)
        .value("--path-out", &a.path_out)
        .flag("--all-candidates", &a.all)
        .flag("--list", &a.list)
        .json(&a.json)
        .flag("--quiet", &a.quiet)
        .value("--initial", [&a](const std::string& s) {
          const auto v = parseNumbers("--initial", s, 3, "X,Y,YAW");
          a.initial = true;
          a.initial_pose = Pose2(v[0], v[1], v[2]);
        });
    if (!p.parse(argc, argv)) return 0;
    if (a.bag.empty() || a.walls.empty() || a.out.empty())
      throw std::invalid_argument("--bag, --walls and --out are required");
    if (!a.initial)
      throw std::invalid_argument(
          "--initial X,Y,YAW is required: the mapping run starts from a known pose (the plan "
          "alone cannot tell where the robot is)");
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  cli::JsonStdout jout(p.jsonRequested());
  p.setJsonStdout(&jout);
  auto fail = [&](int code, const std::string& msg) { return p.error(code, msg); };
  if (a.calib.empty() || a.params.empty()) {
    const std::string pkg = packageDir(argv[0]);
    if (pkg.empty())
      return fail(2,
                  "cannot find the edgeloc package directory (not on ROS_PACKAGE_PATH, not "
                  "above the executable): give --calib and --params");
    if (a.calib.empty()) a.calib = pkg + "/calib/b21";
    if (a.params.empty()) a.params = pkg + "/launch/params";
  }
  std::string temp_bag;
  try {
    const auto wall0 = std::chrono::steady_clock::now();
    ParamReader pm(a.params + "/mapping.yaml", "mapping");
    ParamReader pl(a.params + "/localization.yaml", "localization");
    const MapperOptions mo = loadMapperOptions(pm);
    const LocalizerOptions lo = loadLocalizerOptions(pl);
    for (const auto& k : pm.finish())
      std::fprintf(stderr, "build_map: warning: unknown parameter %s/%s ignored\n",
                   pm.where().c_str(), k.c_str());
    const GlobalMap plan = loadMapSource(a.walls, lo.score.max_building_size);
    if (plan.walls.empty())
      return fail(1, a.walls +
                         ": no walls (the mapping run needs the building's walls: make them with "
                         "plan_to_map from a floor plan)");
    const std::string start_problem = Mapper::startProblem(plan, a.initial_pose);
    if (!start_problem.empty()) return fail(2, "--initial " + start_problem);
    Mapper mapper(plan, mo, lo.model);

    // The perception bag: the input itself, or localize_bag --perception-only on it.
    std::string pbag = a.bag;
    {
      BagReader probe(a.bag);
      if (!probe.count("/edgeloc/local_map", "edgeloc/LocalEdgeMap")) {
        pbag =
            !a.keep.empty()
                ? a.keep
                : (fs::temp_directory_path() / ("build_map_" + std::to_string(::getpid()) + ".bag"))
                      .string();
        if (a.keep.empty()) temp_bag = pbag;
        const fs::path exe = fs::path(argv[0]).parent_path() / "localize_bag";
        std::vector<std::string> cmd = {
            exe.string(),   "--bag",      a.bag,      "--out",        pbag,
            "--calib",      a.calib,      "--params", a.params,       "--left",
            a.left,         "--right",    a.right,    "--odom-frame", a.odom_frame,
            "--base-frame", a.base_frame, "--map",    a.walls,        "--perception-only"};
        if (a.quiet) cmd.push_back("--quiet");
        if (!a.quiet) std::fprintf(stderr, "build_map: perception: %s\n", exe.c_str());
        const int rc = runProgram(cmd);
        if (rc != 0)
          throw std::runtime_error(a.bag + ": the perception step (" + exe.string() +
                                   " --perception-only) failed with status " + std::to_string(rc) +
                                   " (its messages are above)");
      }
    }
    BagReader in(pbag);
    if (!in.count("/edgeloc/local_map", "edgeloc/LocalEdgeMap"))
      throw std::runtime_error(pbag + ": no edgeloc/LocalEdgeMap on /edgeloc/local_map (" +
                               in.topicReport({{"/edgeloc/local_map", "edgeloc/LocalEdgeMap"}}) +
                               ")");
    tf2::BufferCore tf(ros::Duration(std::min(1e8, 2.0 * in.duration() + 60.0)));
    std::vector<LocalMap> locals;
    std::map<double, HeadingObs> headings;
    Trajectory2 truth;
    double first_odom = std::numeric_limits<double>::infinity();
    long bad_tf = 0;
    in.forEach({"/tf", "/edgeloc/local_map", "/edgeloc/heading", "/ground_truth/pose"},
               [&](const rosbag::MessageInstance& m) {
                 const std::string& t = m.getTopic();
                 if (t == "/tf") {
                   auto tfm = in.as<tf2_msgs::TFMessage>(m);
                   if (!tfm) return;
                   for (const auto& x : tfm->transforms) {
                     if (x.header.frame_id != a.odom_frame || x.child_frame_id != a.base_frame)
                       continue;
                     if (!tf.setTransform(x, "bag", false)) {
                       ++bad_tf;
                       continue;
                     }
                     first_odom = std::min(first_odom, x.header.stamp.toSec());
                   }
                 } else if (t == "/edgeloc/local_map") {
                   if (auto lm = in.as<edgeloc::LocalEdgeMap>(m))
                     locals.push_back(ros_conv::fromMsg(*lm));
                 } else if (t == "/edgeloc/heading") {
                   if (auto h = in.as<edgeloc::HeadingObservation>(m)) {
                     const HeadingObs ho = ros_conv::fromMsg(*h);
                     headings[ho.stamp] = ho;
                   }
                 } else if (auto gt = in.as<geometry_msgs::PoseStamped>(m)) {
                   const Pose2 g = ros_conv::pose2FromPose(gt->pose);
                   if (std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.theta))
                     truth.push_back({gt->header.stamp.toSec(), g});
                 }
               });
    if (!std::isfinite(first_odom))
      throw std::runtime_error(pbag + ": no odometry: no " + a.odom_frame + " -> " + a.base_frame +
                               " on /tf (check --odom-frame, --base-frame)");
    std::sort(locals.begin(), locals.end(),
              [](const LocalMap& x, const LocalMap& y) { return x.stamp < y.stamp; });
    auto odomAt = [&](double t) {
      return ros_conv::pose2FromTransform(
          tf.lookupTransform(a.odom_frame, a.base_frame, ros::Time(t)).transform);
    };
    const Eigen::Matrix3d start_cov = Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal();
    mapper.setStart(a.initial_pose, start_cov, odomAt(first_odom));
    long used = 0, skipped = 0;
    std::map<std::string, long> problems;
    double last = -std::numeric_limits<double>::infinity();
    for (const LocalMap& lm : locals) {
      if (!(lm.stamp > last)) {
        ++skipped;
        ++problems["local map stamp not after the previous one: skipped"];
        continue;
      }
      Pose2 odom;
      try {
        odom = odomAt(lm.stamp);
      } catch (const tf2::TransformException& e) {
        ++skipped;
        ++problems[std::string("no odometry at a local map's stamp: ") + e.what()];
        continue;
      }
      HeadingObs h;
      auto it = headings.find(lm.stamp);
      if (it != headings.end()) h = it->second;
      mapper.addLocalMap(lm, odom, h);
      last = lm.stamp;
      ++used;
      if (!a.quiet && mapper.stats().keyframes % 50 == 0 && mapper.stats().keyframes > 0)
        std::fprintf(stderr, "\rbuild_map: %ld local maps, %zu keyframes, %zu edges seen twice   ",
                     used, mapper.stats().keyframes, mapper.stats().sightings);
    }
    if (!a.quiet) std::fputc('\n', stderr);
    mapper.finish();
    GlobalMap out = mapper.map();
    out.name = plan.name;
    if (a.all)
      for (const LearnedEdge& e : mapper.edges())
        if (!e.accepted) out.edges.push_back({e.p, "candidate"});
    if (a.list) {
      std::fprintf(
          stderr,
          "build_map: candidates:    x [m]    y [m]  seen  expected  baseline [m]  std [m]  "
          "height [m]  rms [sigma]  rejected by\n");
      for (const LearnedEdge& e : mapper.edges()) {
        const double sd = std::sqrt(std::max(e.cov(0, 0), e.cov(1, 1)));
        std::fprintf(
            stderr,
            "build_map:            %8.3f %8.3f  %4u  %8u  %12.2f  %7.3f  %10.2f  %11.2f  %s\n",
            e.p.x(), e.p.y(), e.sightings, e.expected, e.baseline, sd, e.height_span, e.rms_sigma,
            e.accepted ? "-" : e.rejected_by.c_str());
      }
    }
    const auto& st = mapper.stats();
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (st.accepted == 0)
      throw std::runtime_error(a.bag + ": no edge learned (" + std::to_string(st.keyframes) +
                               " keyframes from " + std::to_string(used) +
                               " local maps; did the robot move? are vertical edges in view?)");
    saveGlobalMapYaml(a.out, out);
    const auto path = mapper.path();
    if (!a.png.empty()) drawPng(a.png, plan, mapper.edges(), path);
    if (!a.path_out.empty()) {
      Trajectory2 tp;
      for (const auto& k : path) tp.push_back({k.first, k.second});
      writeTum(a.path_out, tp, "edgeloc build_map: keyframe path (map -> base_link) of " + a.bag);
    }
    // Path error against the bag's ground truth (simulated runs).
    double perr_mean = -1, perr_max = -1;
    if (!truth.empty()) {
      std::sort(truth.begin(), truth.end(),
                [](const StampedPose2& x, const StampedPose2& y) { return x.t < y.t; });
      double sum = 0;
      long n = 0;
      perr_max = 0;
      for (const auto& k : path) {
        auto it = std::lower_bound(truth.begin(), truth.end(), k.first,
                                   [](const StampedPose2& s, double t) { return s.t < t; });
        if (it == truth.end() || std::abs(it->t - k.first) > 0.05) continue;
        const double e = (it->pose.translation() - k.second.translation()).norm();
        sum += e;
        perr_max = std::max(perr_max, e);
        ++n;
      }
      perr_mean = n ? sum / n : -1;
    }
    for (const auto& pr : problems)
      std::fprintf(stderr, "build_map: %ld x %s\n", pr.second, pr.first.c_str());
    const double duration = locals.empty() ? 0.0 : locals.back().stamp - locals.front().stamp;
    if (a.json) {
      char buf[1024];
      std::snprintf(
          buf, sizeof buf,
          "{\"local_maps\": %ld, \"skipped\": %ld, \"keyframes\": %zu, \"sightings\": %zu, "
          "\"outliers\": %zu, \"headings_used\": %zu, \"wall_factors\": %zu, "
          "\"candidates\": %zu, \"edges\": %zu, \"solves\": %zu, \"wall_s\": %.3f, "
          "\"drive_s\": %.3f, \"realtime_factor\": %.1f, \"odom_scale\": %.5f, "
          "\"path_error_mean_m\": %s, \"path_error_max_m\": %s, \"out\": %s}",
          used, skipped, st.keyframes, st.sightings, st.outliers, st.headings_used, st.wall_factors,
          st.candidates, st.accepted, st.solves, wall_s, duration,
          duration / std::max(wall_s, 1e-9), st.odom_scale,
          perr_mean >= 0 ? std::to_string(perr_mean).c_str() : "null",
          perr_max >= 0 ? std::to_string(perr_max).c_str() : "null", jsonString(a.out).c_str());
      jout.print(buf);
    } else {
      std::printf("build_map: %zu edges learned (%zu candidates seen twice or more) -> %s\n",
                  st.accepted, st.candidates, a.out.c_str());
      std::printf("  %ld local maps, %zu keyframes, %zu sightings kept, %zu dropped as outliers\n",
                  used, st.keyframes, st.sightings, st.outliers);
      std::printf("  headings used %zu, wall measurements %zu, %zu solves, %.1f s wall\n",
                  st.headings_used, st.wall_factors, st.solves, wall_s);
      std::printf("  odometry distance scale estimated %.4f\n", st.odom_scale);
      if (perr_mean >= 0)
        std::printf("  path error against the bag's ground truth: mean %.3f m, max %.3f m\n",
                    perr_mean, perr_max);
    }
    if (!temp_bag.empty()) fs::remove(temp_bag);
    return 0;
  } catch (const std::exception& e) {
    if (!temp_bag.empty()) {
      std::error_code ec;
      fs::remove(temp_bag, ec);
    }
    return fail(1, e.what());
  }
}

}  // namespace edgeloc_tool_build_map

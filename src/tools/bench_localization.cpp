// bench_localization: timing and success figures of the localization core (registration 2D/3D
// per cycle, global localization from random starts, scaling with map area, reference vs fast
// score). A benchmark, not a test: it prints figures and is run on purpose.
//
//   rosrun edgeloc bench_localization [--json] [--map maps/mmw4f/map.yaml] [--starts 100]
//                                     [--cycles 200] [--max-side 100] [--seed 1]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "edgeloc/core/fusion.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/localizer.h"
#include "edgeloc/core/synthetic_scenes.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;
using Clock = std::chrono::steady_clock;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_bench_localization {

namespace {
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}
const char* const kUsage =
    "usage: bench_localization [--json] [--map PATH] [--starts N] [--cycles N] [--max-side M]\n"
    "                          [--seed S]\n"
    "  --map PATH     global map YAML (default maps/mmw4f/map.yaml; a synthetic 15 m corridor\n"
    "                 is used when the default is missing)\n"
    "  --starts N     random starts for global localization (default 100)\n"
    "  --cycles N     registration cycles timed (default 200)\n"
    "  --max-side M   largest synthetic Manhattan map side for the scaling run [m] (default "
    "100)\n"
    "  --json         print one JSON object instead of the table\n";
struct GlobalStats {
  double ms_median = 0, ms_p95 = 0, ms_max = 0, success = 0, best_right = 0, ambiguous = 0,
         wrong = 0, points = 0;
};
// Random truths in the building's free space (the localizer's own free-space grid): a robot
// outside the building, or driven through a wall, is no test of the localizer.
std::function<bool(const Eigen::Vector2d&)> insideOf(const Localizer& loc) {
  return [&loc](const Eigen::Vector2d& p) { return loc.model().isFree(p); };
}

GlobalStats globalRun(const Localizer& loc, const GlobalMap& map, int starts, bool heading,
                      std::mt19937& rng, double fov = deg2rad(60.0)) {
  synthetic::ViewOptions vo;  // 60 deg, 1..4 m, 1.5 cm noise, 10 % dropped, 2 clutter points
  vo.fov = fov;
  std::normal_distribution<double> hn(0.0, deg2rad(0.5));
  std::vector<double> t, npts;
  int ok = 0, best_right = 0, amb = 0, wrong = 0, n = 0;
  for (int i = 0; i < starts; ++i) {
    Pose2 truth;
    if (!synthetic::randomPose(map, vo, rng, 3, &truth, 2000, insideOf(loc))) break;
    const auto pts = synthetic::view(map, truth, vo, rng);
    HeadingObs h;
    h.valid = heading;
    h.heading = wrapToManhattan(truth.theta + hn(rng));
    const auto t0 = Clock::now();
    const GlobalSearchResult r = loc.globalLocalize(pts, h);
    const double dt = ms(t0, Clock::now());
    t.push_back(dt);
    npts.push_back(static_cast<double>(pts.size()));
    ++n;
    const bool right = r.found && (r.pose.translation() - truth.translation()).norm() <= 0.2 &&
                       std::abs(angleDiff(r.pose.theta, truth.theta)) <= deg2rad(3.0);
    // Success: committed (not ambiguous) to the right pose within 1 s.
    if (right && !r.ambiguous && dt <= 1000.0) ++ok;
    if (right && dt <= 1000.0) ++best_right;
    if (r.ambiguous) ++amb;
    if (r.found && !r.ambiguous && !right) ++wrong;
  }
  GlobalStats s;
  s.ms_median = median(t);
  s.ms_p95 = pct(t, 0.95);
  s.ms_max = t.empty() ? 0 : *std::max_element(t.begin(), t.end());
  s.success = n ? static_cast<double>(ok) / n : 0;
  s.best_right = n ? static_cast<double>(best_right) / n : 0;
  s.ambiguous = n ? static_cast<double>(amb) / n : 0;
  s.wrong = n ? static_cast<double>(wrong) / n : 0;
  s.points = median(npts);
  return s;
}
struct SweepStats {
  double committed_right = 0, committed_wrong = 0, within_1s = 0, sweep_deg_median = 0,
         total_ms_median = 0, total_ms_max = 0, points_median = 0;
  int runs = 0;
};
// Global localization from a head sweep at a standstill, through the real MapFuser and Localizer:
// the pan-tilt head turns from -150 to +150 deg in 10 deg steps (one 60 deg local map per step,
// 10 Hz), the fuser makes mature maps of the last three, the Localizer merges them into one view
// while the robot stands and searches it.
// Success within 1 s: committed to the right pose with at most 1 s of localization time in all.
SweepStats sweepRun(const GlobalMap& map, int starts, unsigned seed, bool lookalike_check) {
  synthetic::ViewOptions vo;
  std::normal_distribution<double> hn(0.0, deg2rad(0.5));
  SweepStats s;
  std::vector<double> sweep, total, npts;
  int right = 0, wrong = 0, fast = 0;
  LocalizerOptions po;
  po.lookalike_check = lookalike_check;
  const Localizer proto(map, po);
  for (int i = 0; i < starts; ++i) {
    std::mt19937 rng(seed + static_cast<unsigned>(i));  // the same starts with either option
    Pose2 truth;
    if (!synthetic::randomPose(map, vo, rng, 3, &truth, 2000, insideOf(proto))) break;
    Localizer loc = proto;
    MapFuser fuser;
    double spent = 0.0;
    bool done = false;
    for (int k = 0; k <= 30 && !done; ++k) {
      const double pan = deg2rad(-150.0 + 10.0 * k);
      LocalMap lm;
      lm.stamp = 0.1 * k;
      const Eigen::Matrix2d R = Pose2(0, 0, pan).rotation();
      for (FloorPoint p : synthetic::view(map, truth * Pose2(0, 0, pan), vo, rng)) {
        p.p = R * p.p;  // camera's pan frame -> base_link
        p.cov = R * p.cov * R.transpose();
        lm.points.push_back(p);
      }
      ViewCone cone = synthetic::viewCone(vo);  // what the camera could see, in base_link
      cone.yaw = pan;
      lm.views.push_back(cone);
      HeadingObs h;
      h.stamp = lm.stamp;
      h.valid = true;
      h.heading = wrapToManhattan(truth.theta + hn(rng));
      h.variance = std::pow(deg2rad(0.5), 2);
      const auto t0 = Clock::now();
      fuser.addHeading(h);
      fuser.addLocalMap(lm, Pose2());
      const MatureMap m = fuser.mature();
      const LocalizationResult r = loc.update(m, Pose2());
      spent += ms(t0, Clock::now());
      if (r.pose_valid && r.state == LocalizerState::Tracking) {
        const bool ok = (r.pose.translation() - truth.translation()).norm() <= 0.2 &&
                        std::abs(angleDiff(r.pose.theta, truth.theta)) <= deg2rad(3.0);
        ok ? ++right : ++wrong;
        if (ok && spent <= 1000.0) ++fast;
        sweep.push_back(10.0 * k + 60.0);  // degrees of view covered at the commit
        npts.push_back(static_cast<double>(m.points.size()));
        done = true;
      }
    }
    total.push_back(spent);
    ++s.runs;
  }
  s.committed_right = s.runs ? static_cast<double>(right) / s.runs : 0;
  s.committed_wrong = s.runs ? static_cast<double>(wrong) / s.runs : 0;
  s.within_1s = s.runs ? static_cast<double>(fast) / s.runs : 0;
  s.sweep_deg_median = median(sweep);
  s.total_ms_median = median(total);
  s.total_ms_max = total.empty() ? 0 : *std::max_element(total.begin(), total.end());
  s.points_median = median(npts);
  return s;
}
struct MultiStats {
  double committed_right = 0, committed_wrong = 0, cycles_median = 0;
  int runs = 0;
};
// Global localization over cycles: the robot drives on (0.3 m per cycle, turning away from
// walls) and the Localizer follows its hypotheses until it commits.
MultiStats multiCycle(const GlobalMap& map, int starts, int max_cycles, unsigned seed,
                      bool lookalike_check) {
  synthetic::ViewOptions vo;
  std::normal_distribution<double> hn(0.0, deg2rad(0.5));
  MultiStats s;
  std::vector<double> cyc;
  int right = 0, wrong = 0;
  LocalizerOptions po;
  po.lookalike_check = lookalike_check;
  const Localizer proto(map, po);
  for (int i = 0; i < starts; ++i) {
    std::mt19937 rng(seed + static_cast<unsigned>(i));  // the same starts with either option
    Pose2 truth;
    if (!synthetic::randomPose(map, vo, rng, 3, &truth, 2000, insideOf(proto))) break;
    Localizer loc = proto;
    Pose2 odom;
    for (int k = 0; k < max_cycles; ++k) {
      MatureMap m;
      m.stamp = k;
      m.points = synthetic::view(map, truth, vo, rng);
      m.views.assign(2, synthetic::viewCone(vo));
      m.heading.valid = true;
      m.heading.heading = wrapToManhattan(truth.theta + hn(rng));
      const LocalizationResult r = loc.update(m, odom);
      if (r.pose_valid && r.state == LocalizerState::Tracking) {
        const bool ok = (r.pose.translation() - truth.translation()).norm() <= 0.2 &&
                        std::abs(angleDiff(r.pose.theta, truth.theta)) <= deg2rad(3.0);
        ok ? ++right : ++wrong;
        cyc.push_back(k + 1);
        break;
      }
      // Drive on: 0.3 m ahead, turning by 90 deg while a wall is within 0.6 m ahead (or the
      // step would leave the free space); boxed in, the robot only turns.
      bool clear = false;
      for (int t = 0; t < 4 && !clear; ++t) {
        const Pose2 probe = truth * Pose2(0.6, 0.0, 0.0);
        clear = !segmentCrossesWalls(map.walls, truth.translation(), probe.translation()) &&
                proto.model().isFree((truth * Pose2(0.3, 0.0, 0.0)).translation());
        if (clear) break;
        truth = truth * Pose2(0, 0, kPi / 2);
        odom = odom * Pose2(0, 0, kPi / 2);
      }
      if (clear) {
        truth = truth * Pose2(0.3, 0.0, 0.0);
        odom = odom * Pose2(0.3, 0.0, 0.0);
      }
    }
    ++s.runs;
  }
  s.committed_right = s.runs ? static_cast<double>(right) / s.runs : 0;
  s.committed_wrong = s.runs ? static_cast<double>(wrong) / s.runs : 0;
  s.cycles_median = median(cyc);
  return s;
}
}  // namespace

int run(int argc, char** argv) {
  bool json = false;
  std::string map_path = "maps/mmw4f/map.yaml";
  bool map_given = false;
  int starts = 100, cycles = 200;
  double max_side = 100.0;
  unsigned seed = 1;
  edgeloc::cli::Parser p("bench_localization", kUsage);
  p.json(&json)
      .value("--map",
             [&](const std::string& v) {
               map_path = v;
               map_given = true;
             })
      .count("--starts", &starts, 1, 1e9)
      .count("--cycles", &cycles, 1, 1e9)
      .number("--max-side", &max_side)
      .count("--seed", &seed, 0, 4294967295.0);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (!(max_side >= 10.0)) throw std::invalid_argument("--max-side expects a number >= 10 [m]");
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  GlobalMap map;
  std::string map_name;
  try {
    if (std::filesystem::exists(map_path) || map_given) {
      map = loadGlobalMapYaml(map_path);
      map_name = map_path;
    } else {
      map = synthetic::corridor(15.0, 2.0, 3);
      map_name = "synthetic corridor 15 m x 2 m (" + map_path + " not found)";
    }
  } catch (const std::exception& e) {
    return p.error(edgeloc::cli::kExitFailed, std::string("cannot load the map: ") + e.what());
  }
  if (map.edges.empty())
    return p.error(edgeloc::cli::kExitFailed, "map " + map_path + " has no vertical edges");
  std::mt19937 rng(seed);
  const auto tb = Clock::now();
  const Localizer loc(map);
  const double build_ms = ms(tb, Clock::now());
  const Eigen::Vector4d ext = mapExtent(map);

  // 1. Registration per cycle from a prediction up to 25 cm (and 4 deg in 3D) off.
  synthetic::ViewOptions vo;
  std::uniform_real_distribution<double> off(-0.25, 0.25), aoff(-deg2rad(4), deg2rad(4));
  std::vector<double> t2, t3, e2, e3;
  for (int i = 0; i < cycles; ++i) {
    Pose2 truth;
    if (!synthetic::randomPose(map, vo, rng, 3, &truth, 2000, insideOf(loc))) break;
    const auto pts = synthetic::view(map, truth, vo, rng);
    const Pose2 pred(truth.x + off(rng), truth.y + off(rng), truth.theta);
    auto t0 = Clock::now();
    const auto r2 = loc.registrar().register2D(pts, pred, truth.theta, 1e-4);
    t2.push_back(ms(t0, Clock::now()));
    e2.push_back((r2.pose.translation() - truth.translation()).norm());
    const Pose2 pred3(pred.x, pred.y, truth.theta + aoff(rng));
    t0 = Clock::now();
    const auto r3 = loc.registrar().register3D(pts, pred3);
    t3.push_back(ms(t0, Clock::now()));
    e3.push_back((r3.pose.translation() - truth.translation()).norm());
  }

  // 2. Global localization from random starts.
  const GlobalStats gh = globalRun(loc, map, starts, true, rng);
  const GlobalStats gn = globalRun(loc, map, starts, false, rng);
  // The pan-tilt head scanning -60, 0, +60 deg before a global search: a 180 deg view.
  const GlobalStats gp = globalRun(loc, map, starts, true, rng, deg2rad(180.0));
  // A full sweep of the B21's pan range (+-159 deg) with the 60 deg camera: all around.
  const GlobalStats gf = globalRun(loc, map, starts, true, rng, deg2rad(360.0));

  // With and without the look-alike check before a commit (LocalizerOptions::lookalike_check),
  // on the same starts.
  const unsigned mc_seed = rng(), sw_seed = rng();
  const MultiStats mc = multiCycle(map, std::max(1, starts / 2), 8, mc_seed, true);
  const MultiStats mc0 = multiCycle(map, std::max(1, starts / 2), 8, mc_seed, false);
  const SweepStats sw = sweepRun(map, starts, sw_seed, true);
  const SweepStats sw0 = sweepRun(map, starts, sw_seed, false);

  // 3. Reference vs fast score.
  const FloatGrid ref_grid = globalScoreGrid(map, loc.options().score);
  std::vector<double> tr, tf;
  for (int i = 0; i < 50; ++i) {
    Pose2 truth;
    if (!synthetic::randomPose(map, vo, rng, 3, &truth, 2000, insideOf(loc))) break;
    const auto pts = synthetic::view(map, truth, vo, rng);
    auto t0 = Clock::now();
    volatile double a = referenceScore(ref_grid, pts, truth, loc.options().score);
    tr.push_back(ms(t0, Clock::now()) * 1000.0);
    t0 = Clock::now();
    volatile double b = loc.scorer().score(pts, truth);
    tf.push_back(ms(t0, Clock::now()) * 1000.0);
    (void)a;
    (void)b;
  }

  // 4. Scaling with map area (synthetic Manhattan floors).
  struct Scale {
    double side, area, build_ms, mem_mb, heading_ms, heading_success, full_ms, full_success;
  };
  std::vector<Scale> scale;
  for (double side : {20.0, 40.0, 70.0, 100.0}) {
    if (side > max_side + 1e-9) break;
    const GlobalMap g = synthetic::manhattan(side, side, 7);
    LocalizerOptions o;
    o.score.fast_resolution = side > 40 ? 0.02 : 0.01;  // keeps the fine grid under 100 MB
    const auto t0 = Clock::now();
    const Localizer l(g, o);
    Scale s{};
    s.side = side;
    s.area = side * side;
    s.build_ms = ms(t0, Clock::now());
    s.mem_mb = (l.globalSearcher().memoryBytes() + l.scorer().memoryBytes()) / 1e6;
    const int n = side >= 70 ? 5 : 10;
    const GlobalStats a = globalRun(l, g, n, true, rng);
    s.heading_ms = a.ms_median;
    s.heading_success = a.success;
    const GlobalStats b = globalRun(l, g, side >= 70 ? 3 : 5, false, rng);
    s.full_ms = b.ms_median;
    s.full_success = b.success;
    scale.push_back(s);
  }

  if (json) {
    std::printf("{\n  \"map\": \"%s\",\n  \"map_extent_m\": [%.2f, %.2f],\n", map_name.c_str(),
                ext[2] - ext[0], ext[3] - ext[1]);
    std::printf("  \"localizer_build_ms\": %.2f,\n", build_ms);
    std::printf("  \"registration_2d_ms_median\": %.4f,\n  \"registration_3d_ms_median\": %.4f,\n",
                median(t2), median(t3));
    std::printf("  \"registration_2d_error_m_median\": %.4f,\n", median(e2));
    std::printf("  \"registration_3d_error_m_median\": %.4f,\n", median(e3));
    std::printf("  \"global_localization_ms_median\": %.3f,\n", gh.ms_median);
    std::printf("  \"global_localization_ms_p95\": %.3f,\n", gh.ms_p95);
    std::printf("  \"global_localization_success_rate\": %.3f,\n", gh.success);
    std::printf("  \"global_localization_best_hypothesis_right_rate\": %.3f,\n", gh.best_right);
    std::printf("  \"global_localization_ambiguous_rate\": %.3f,\n", gh.ambiguous);
    std::printf("  \"global_localization_wrong_rate\": %.3f,\n", gh.wrong);
    std::printf("  \"global_localization_no_heading_ms_median\": %.3f,\n", gn.ms_median);
    std::printf("  \"global_localization_no_heading_success_rate\": %.3f,\n", gn.success);
    std::printf("  \"global_localization_points_median\": %.1f,\n", gh.points);
    std::printf("  \"global_localization_pan_scan_ms_median\": %.3f,\n", gp.ms_median);
    std::printf("  \"global_localization_pan_scan_success_rate\": %.3f,\n", gp.success);
    std::printf("  \"global_localization_pan_scan_best_hypothesis_right_rate\": %.3f,\n",
                gp.best_right);
    std::printf("  \"global_localization_pan_scan_ambiguous_rate\": %.3f,\n", gp.ambiguous);
    std::printf("  \"global_localization_full_sweep_success_rate\": %.3f,\n", gf.success);
    std::printf("  \"global_localization_full_sweep_wrong_rate\": %.3f,\n", gf.wrong);
    std::printf("  \"global_localization_full_sweep_ms_median\": %.2f,\n", gf.ms_median);
    std::printf("  \"global_localization_pan_scan_wrong_rate\": %.3f,\n", gp.wrong);
    std::printf("  \"global_sweep_success_within_1s_rate\": %.3f,\n", sw.within_1s);
    std::printf("  \"global_sweep_committed_right_rate\": %.3f,\n", sw.committed_right);
    std::printf("  \"global_sweep_committed_wrong_rate\": %.3f,\n", sw.committed_wrong);
    std::printf("  \"global_sweep_view_deg_median\": %.1f,\n", sw.sweep_deg_median);
    std::printf("  \"global_sweep_total_ms_median\": %.2f,\n", sw.total_ms_median);
    std::printf("  \"global_sweep_total_ms_max\": %.2f,\n", sw.total_ms_max);
    std::printf("  \"global_multi_cycle_committed_right_rate\": %.3f,\n", mc.committed_right);
    std::printf("  \"global_multi_cycle_committed_wrong_rate\": %.3f,\n", mc.committed_wrong);
    std::printf("  \"global_multi_cycle_cycles_median\": %.1f,\n", mc.cycles_median);
    std::printf(
        "  \"without_lookalike_check\": {\"global_sweep_success_within_1s_rate\": %.3f, "
        "\"global_sweep_committed_right_rate\": %.3f, "
        "\"global_sweep_committed_wrong_rate\": %.3f, "
        "\"global_sweep_total_ms_median\": %.2f, "
        "\"global_multi_cycle_committed_right_rate\": %.3f, "
        "\"global_multi_cycle_committed_wrong_rate\": %.3f, "
        "\"global_multi_cycle_cycles_median\": %.1f},\n",
        sw0.within_1s, sw0.committed_right, sw0.committed_wrong, sw0.total_ms_median,
        mc0.committed_right, mc0.committed_wrong, mc0.cycles_median);
    std::printf("  \"reference_score_us_median\": %.3f,\n  \"fast_score_us_median\": %.3f,\n",
                median(tr), median(tf));
    std::printf("  \"scaling\": [");
    for (size_t i = 0; i < scale.size(); ++i)
      std::printf(
          "%s\n    {\"side_m\": %.0f, \"area_m2\": %.0f, \"build_ms\": %.1f, \"memory_mb\": %.1f, "
          "\"global_heading_ms_median\": %.2f, \"global_heading_success\": %.2f, "
          "\"global_no_heading_ms_median\": %.2f, \"global_no_heading_success\": %.2f}",
          i ? "," : "", scale[i].side, scale[i].area, scale[i].build_ms, scale[i].mem_mb,
          scale[i].heading_ms, scale[i].heading_success, scale[i].full_ms, scale[i].full_success);
    std::printf("\n  ]\n}\n");
    return 0;
  }
  std::printf("map: %s (%.1f m x %.1f m, %zu edges, %zu walls), localizer built in %.1f ms\n",
              map_name.c_str(), ext[2] - ext[0], ext[3] - ext[1], map.edges.size(),
              map.walls.size(), build_ms);
  std::printf("registration per cycle (%zu cycles, prediction <= 25 cm off):\n", t2.size());
  std::printf(
      "  2D (x, y; heading given): median %.3f ms, error median %.3f m   (target <= 1 ms)\n",
      median(t2), median(e2));
  std::printf(
      "  3D (x, y, theta):         median %.3f ms, error median %.3f m   (target <= 5 ms)\n",
      median(t3), median(e3));
  std::printf("global localization, %d random starts, 60 deg view 1..4 m, median %.0f points:\n",
              starts, gh.points);
  std::printf(
      "  with heading:    median %.2f ms, p95 %.2f, max %.2f; success %.1f %%, ambiguous "
      "%.1f %%, wrong %.1f %%\n",
      gh.ms_median, gh.ms_p95, gh.ms_max, 100 * gh.success, 100 * gh.ambiguous, 100 * gh.wrong);
  std::printf(
      "  without heading: median %.2f ms, p95 %.2f, max %.2f; success %.1f %%, ambiguous "
      "%.1f %%, wrong %.1f %%\n",
      gn.ms_median, gn.ms_p95, gn.ms_max, 100 * gn.success, 100 * gn.ambiguous, 100 * gn.wrong);
  std::printf(
      "score evaluation: reference (grid product) %.2f us, fast (blurred, bilinear) %.3f us\n",
      median(tr), median(tf));
  std::printf("  pan scan (180 deg, heading, median %.0f points): median %.2f ms, p95 %.2f\n",
              gp.points, gp.ms_median, gp.ms_p95);
  std::printf("  full sweep (360 deg, heading, median %.0f points): median %.2f ms, p95 %.2f\n",
              gf.points, gf.ms_median, gf.ms_p95);
  for (const auto* g : {&gh, &gn, &gp, &gf})
    std::printf(
        "  %-16s committed right %.1f %%, best hypothesis right %.1f %%, ambiguous %.1f %%, "
        "committed wrong %.1f %%\n",
        g == &gh   ? "with heading:"
        : g == &gn ? "without heading:"
        : g == &gp ? "pan scan:"
                   : "full sweep:",
        100 * g->success, 100 * g->best_right, 100 * g->ambiguous, 100 * g->wrong);
  std::printf("global localization over cycles (%d starts, 0.3 m per cycle, at most 8 cycles):\n",
              mc.runs);
  for (const MultiStats* m : {&mc, &mc0})
    std::printf(
        "  %s committed right %.1f %%, committed wrong %.1f %%, cycles to commit median %.0f\n",
        m == &mc ? "look-alike check:   " : "without (option off):", 100 * m->committed_right,
        100 * m->committed_wrong, m->cycles_median);
  std::printf(
      "global localization from a head sweep at a standstill (%d starts, -150..150 deg in 10 deg "
      "steps,\n  MapFuser + Localizer):\n",
      sw.runs);
  for (const SweepStats* w : {&sw, &sw0})
    std::printf(
        "  %s right within 1 s %.1f %%, committed right %.1f %%, committed wrong %.1f %%,\n"
        "      view at the commit median %.0f deg (last mature map %.0f edges), localization "
        "time per sweep median %.1f ms, max %.1f ms\n",
        w == &sw ? "look-alike check:   " : "without (option off):", 100 * w->within_1s,
        100 * w->committed_right, 100 * w->committed_wrong, w->sweep_deg_median, w->points_median,
        w->total_ms_median, w->total_ms_max);
  std::printf("scaling (synthetic Manhattan floors):\n");
  std::printf(
      "  side [m]  area [m2]  build [ms]  memory [MB]  heading: ms / success  "
      "no heading: ms / success\n");
  for (const auto& s : scale)
    std::printf("  %8.0f  %9.0f  %10.1f  %11.1f  %10.2f / %4.2f  %14.2f / %4.2f\n", s.side, s.area,
                s.build_ms, s.mem_mb, s.heading_ms, s.heading_success, s.full_ms, s.full_success);
  return 0;
}

}  // namespace edgeloc_tool_bench_localization

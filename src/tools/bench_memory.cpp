// bench_memory: memory and time to load a big building (issue 13 target: a 200 m x 200 m floor
// with 10 000 edges loads in at most 1 GB and 5 s). Writes the floor as a map.yaml, then loads it
// as the Localization nodelet does (loadMapSource, then the Localizer: fast score grid,
// registration, branch-and-bound max grids, map-change detector) and prints the resident memory
// and the times; then one global search with a heading and one registration on a synthetic view.
// A benchmark, not a test: run on purpose (docs/benchmarks.md).
//   rosrun edgeloc bench_memory [--side 200] [--edges 10000] [--layout manhattan|uniform]
#include <unistd.h>
#include <chrono>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

#include "edgeloc/core/global_search.h"
#include "edgeloc/core/localizer.h"
#include "edgeloc/core/map_source.h"
#include "edgeloc/core/score_grid.h"
#include "edgeloc/core/synthetic_scenes.h"
#include "edgeloc/core/wall_grid.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;
using Clock = std::chrono::steady_clock;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_bench_memory {

namespace {

// VmRSS and VmHWM (peak) of this process [MB].
void rss(double* now_mb, double* peak_mb) {
  std::ifstream f("/proc/self/status");
  std::string k;
  *now_mb = *peak_mb = -1;
  while (f >> k) {
    double v;
    if (k == "VmRSS:" && f >> v) *now_mb = v / 1024.0;
    if (k == "VmHWM:" && f >> v) *peak_mb = v / 1024.0;
  }
}

double secs(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

const char* const kUsage =
    "Usage: bench_memory [--side M] [--edges N] [--layout manhattan|uniform] [--seed S]\n"
    "  [--keep FILE]\n"
    "Loads a side x side floor with N edges as the Localization nodelet does and prints the\n"
    "resident memory and times (issue 13: 200 m, 10 000 edges, <= 1 GB, <= 5 s).\n"
    "  manhattan: synthetic::manhattan rooms and corridors, edges thinned or added on walls\n"
    "  uniform:   the same walls, the edges uniformly spread (worst case for sparse grids)\n";

}  // namespace

int run(int argc, char** argv) {
  double side = 200.0;
  int n_edges = 10000;
  std::string layout = "manhattan", keep;
  unsigned seed = 1;
  edgeloc::cli::Parser p("bench_memory", kUsage);
  p.number("--side", &side)
      .count("--edges", &n_edges, 10, 1e8)
      .value("--layout", &layout)
      .count("--seed", &seed, 0, 4294967295.0)
      .value("--keep", &keep);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (!(side >= 10.0 && side <= 5000.0)) throw std::invalid_argument("--side must be 10..5000");
    if (layout != "manhattan" && layout != "uniform")
      throw std::invalid_argument("--layout must be manhattan or uniform");
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  try {
    double r0, p0;
    rss(&r0, &p0);
    // The floor.
    std::mt19937 rng(seed);
    GlobalMap floor = synthetic::manhattan(side, side, seed);
    const std::size_t derived = floor.edges.size();
    std::shuffle(floor.edges.begin(), floor.edges.end(), rng);
    if (layout == "uniform") floor.edges.clear();
    if (static_cast<int>(floor.edges.size()) > n_edges) floor.edges.resize(n_edges);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::uniform_int_distribution<std::size_t> W(0, floor.walls.size() - 1);
    while (static_cast<int>(floor.edges.size()) < n_edges) {
      MapEdge e;
      if (layout == "uniform") {
        e.p = Eigen::Vector2d(side * U(rng), side * U(rng));
      } else {
        const MapWall& w = floor.walls[W(rng)];
        e.p = w.a + U(rng) * (w.b - w.a);
      }
      e.source = "bench";
      floor.edges.push_back(e);
    }
    const std::string path =
        keep.empty() ? (std::filesystem::temp_directory_path() /
                        ("edgeloc_bench_memory_" + std::to_string(::getpid()) + ".yaml"))
                           .string()
                     : keep;
    saveGlobalMapYaml(path, floor);
    floor = GlobalMap();
    double r1, p1;
    rss(&r1, &p1);

    // Load as the nodelet does.
    const auto t0 = Clock::now();
    const GlobalMap map = loadMapSource(path);
    const auto t1 = Clock::now();
    const Localizer loc(map);
    const auto t2 = Clock::now();
    double r2, p2;
    rss(&r2, &p2);
    // The nodelet also publishes the walls as an occupancy grid (5 cm, dense over the bounds).
    std::size_t wall_cells = 0;
    {
      const auto wall_grid = makeWallGrid(map);
      wall_cells = wall_grid.getSizeX() * wall_grid.getSizeY();
    }
    const auto t2b = Clock::now();
    double r2b, p2b;
    rss(&r2b, &p2b);
    if (keep.empty()) std::filesystem::remove(path);
    const Eigen::Vector4d b = map.bounds();
    std::printf(
        "bench_memory: %s floor %.0f m x %.0f m, %zu edges (%zu from the layout), %zu walls\n",
        layout.c_str(), b[2] - b[0], b[3] - b[1], map.edges.size(), derived, map.walls.size());
    std::printf("  load map.yaml:        %6.2f s\n", secs(t0, t1));
    std::printf(
        "  build the Localizer:  %6.2f s (score grid %.1f MB in %zu tiles, search grids "
        "%.1f MB)\n",
        secs(t1, t2), loc.scorer().memoryBytes() / 1e6, loc.scorer().grid().tileCount(),
        loc.globalSearcher().memoryBytes() / 1e6);
    std::printf("  total:                %6.2f s\n", secs(t0, t2));
    std::printf(
        "  wall occupancy grid (published by the nodelet): %.2f s, %.1f M cells, peak "
        "resident memory with it %.1f MB\n",
        secs(t2, t2b), wall_cells / 1e6, p2b);
    std::printf(
        "  resident memory:      %6.1f MB before the floor, %.1f MB before loading, %.1f MB "
        "after; peak %.1f MB\n",
        r0, r1, r2, p2);
    const double dense_mb =
        ((b[2] - b[0] + 2.0) * (b[3] - b[1] + 2.0) / 1e-4 * 4.0 +
         7.0 * (b[2] - b[0] + 1.64 + 3.15) * (b[3] - b[1] + 1.64 + 3.15) / 25e-4 * 4.0) /
        1e6;
    std::printf("  (the dense grids before issue 13 would hold %.0f MB)\n", dense_mb);

    // One global search with a heading and one registration, from a view in a corridor.
    synthetic::ViewOptions vo;
    vo.fov = deg2rad(100);
    vo.max_range = 5.0;
    Pose2 truth;
    std::vector<FloorPoint> pts;
    for (int t = 0; t < 2000 && pts.size() < 12; ++t) {
      const Pose2 p(b[0] + (b[2] - b[0]) * U(rng), b[1] + (b[3] - b[1]) * U(rng),
                    (U(rng) - 0.5) * 2 * kPi);
      if (map.crossesWall(p.translation(), p.translation() + Eigen::Vector2d(0.01, 0.0))) continue;
      pts = synthetic::view(map, p, vo, rng);
      truth = p;
    }
    (void)r2b;
    const auto t3 = Clock::now();
    const GlobalSearchResult g = loc.globalSearcher().search(
        pts, SearchRegion::wholeMapWithHeading(map, 0.5, truth.theta, deg2rad(3.0)));
    const auto t4 = Clock::now();
    const RegistrationResult r = loc.registrar().register3D(pts, truth * Pose2(0.1, -0.05, 0.02));
    const auto t5 = Clock::now();
    double r3, p3;
    rss(&r3, &p3);
    std::printf(
        "  global search (heading known, %zu points): %.2f s, %s, %.2f m from the truth, "
        "%s\n",
        pts.size(), secs(t3, t4), g.found ? "found" : "not found",
        g.found ? (g.pose.translation() - truth.translation()).norm() : -1.0,
        g.ambiguous ? "ambiguous" : "unique");
    std::printf("  registration from 11 cm off: %.4f s, %.3f m from the truth\n", secs(t4, t5),
                (r.pose.translation() - truth.translation()).norm());
    std::printf("  peak resident memory after the search: %.1f MB\n", p3);
  } catch (const std::exception& e) {
    std::cerr << "bench_memory: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace edgeloc_tool_bench_memory

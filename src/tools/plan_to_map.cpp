// plan_to_map: the wall faces of a floor plan as the walls of a map.yaml (issue 16). Thin shell
// over edgeloc/core/plan_import.h; docs/mapping.md.
//   rosrun edgeloc plan_to_map --plan plan.yaml --out maps/mysite/map.yaml
//   rosrun edgeloc plan_to_map --image plan.png --resolution 0.02 --origin -1,-1 --out map.yaml
#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/cli_args.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/plan_import.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;
namespace fs = std::filesystem;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_plan_to_map {

namespace {

const char* const kUsage =
    "Usage: plan_to_map (--plan MAP_SERVER.yaml | --image PLAN.png --resolution R) --out MAP.yaml\n"
    "                   [options]\n"
    "Extracts the wall faces of a floor plan (the boundary between free and occupied cells) as\n"
    "segments, snapped to the plan's Manhattan axes, and writes them as the walls of a map.yaml\n"
    "(maps/README.md). Edges: none, or those of --merge-edges.\n"
    "Input (one of):\n"
    "  --plan FILE            a ROS map_server map: YAML (image, resolution, origin, negate,\n"
    "                         occupied_thresh, free_thresh, mode) and its PGM/PNG, as map_saver\n"
    "                         of gmapping, cartographer or slam_toolbox writes them\n"
    "  --image FILE           a plain plan image (dark = occupied), with:\n"
    "    --resolution R       cell size [m], required with --image\n"
    "    --origin X,Y         map position of the image's lower-left corner [m] (default 0,0)\n"
    "    --negate             white is occupied\n"
    "    --occupied-thresh P  occupancy above P is occupied (default 0.65)\n"
    "    --free-thresh P      occupancy below P is free (default 0.196)\n"
    "Output:\n"
    "  --out FILE             map.yaml to write, required\n"
    "  --name NAME            the map's name (default: the name of --merge-edges, else the\n"
    "                         output's directory name)\n"
    "  --merge-edges MAP.yaml keep the vertical edges of this map (its walls are replaced)\n"
    "Extraction (defaults in include/edgeloc/core/plan_import.h):\n"
    "  --snap-deg DEG         snap segments within DEG of the dominant axes (default 5)\n"
    "  --min-length M         drop faces shorter than M [m] (default 0.10)\n"
    "  --fit-tolerance C      straight-run tolerance [cells] (default 1)\n"
    "  --merge-gap C          merge collinear pieces across gaps up to C [cells] (default 1)\n"
    "  --despeckle N          drop occupied blobs of fewer than N cells (default 4)\n"
    "  --max-building-size L  refuse a result wider or longer than L [m] (default 500)\n"
    "  --json                 print one JSON summary object on stdout\n"
    "  -h, --help             this text\n"
    "Exit status: 0 ok, 1 input refused (files, YAML fields, an empty plan), 2 bad arguments.\n";

}  // namespace

int run(int argc, char** argv) {
  std::string plan_path, image_path, out_path, name, merge_path, origin;
  PlanImageOptions img;
  PlanImportOptions opt;
  double snap_deg = opt.snap_tolerance * 180.0 / M_PI;
  double max_building_size = kDefaultMaxBuildingSize;
  bool json = false;
  cli::Parser p("plan_to_map", kUsage);
  p.value("--plan", &plan_path)
      .value("--image", &image_path)
      .number("--resolution", &img.resolution)
      .value("--origin", &origin)
      .flag("--negate", &img.negate)
      .number("--occupied-thresh", &img.occupied_thresh)
      .number("--free-thresh", &img.free_thresh)
      .value("--out", &out_path)
      .value("--name", &name)
      .value("--merge-edges", &merge_path)
      .number("--snap-deg", &snap_deg)
      .number("--min-length", &opt.min_length)
      .number("--fit-tolerance", &opt.fit_tolerance_cells)
      .number("--merge-gap", &opt.merge_gap_cells)
      .count("--despeckle", &opt.despeckle_cells, 0, 1e6)
      .number("--max-building-size", &max_building_size)
      .json(&json);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (plan_path.empty() == image_path.empty())
      throw std::invalid_argument("give either --plan MAP_SERVER.yaml or --image PLAN.png");
    if (out_path.empty()) throw std::invalid_argument("--out is required");
    if (!plan_path.empty())
      for (const char* o :
           {"--resolution", "--origin", "--negate", "--occupied-thresh", "--free-thresh"})
        if (p.given(o))
          throw std::invalid_argument(std::string(o) +
                                      " is for --image; a map_server YAML gives its own");
    if (!image_path.empty()) {
      if (!p.given("--resolution"))
        throw std::invalid_argument("--image needs --resolution (cell size [m])");
      if (!(img.resolution > 0.0))
        throw std::invalid_argument("--resolution must be > 0 [m], got " + p.get("--resolution"));
      if (!origin.empty()) {
        const auto v = parseNumbers("--origin", origin, 2, "X,Y");
        img.origin = Eigen::Vector2d(v[0], v[1]);
      }
      img.validate();
    }
    opt.snap_tolerance = snap_deg * M_PI / 180.0;
    if (!(snap_deg >= 0.0 && snap_deg < 45.0))
      throw std::invalid_argument("--snap-deg must be in [0, 45), got " + p.get("--snap-deg"));
    opt.validate();
    if (!(max_building_size > 0.0))
      throw std::invalid_argument("--max-building-size must be a finite positive number [m]");
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  cli::JsonStdout jout(json);
  p.setJsonStdout(&jout);
  try {
    GlobalMap merged;
    if (!merge_path.empty()) merged = loadGlobalMapYaml(merge_path, max_building_size);
    const OccupancyPlan plan =
        plan_path.empty() ? loadPlanImage(image_path, img) : loadMapServerPlan(plan_path);
    const PlanImportResult r = extractWallFaces(plan, opt);
    GlobalMap map;
    map.name = name;
    if (map.name.empty()) map.name = merged.name;
    if (map.name.empty()) {
      const std::string dir = fs::absolute(out_path).parent_path().filename().string();
      map.name = dir.empty() ? "plan" : dir;
    }
    map.edges = merged.edges;
    map.walls = r.walls;
    map.source_path = out_path;
    checkBuildingSize(map, max_building_size, "--max-building-size");
    const fs::path out_dir = fs::path(out_path).parent_path();
    std::error_code ec;
    if (!out_dir.empty()) fs::create_directories(out_dir, ec);  // maps/<new site>/
    saveGlobalMapYaml(out_path, map);
    const Eigen::Vector4d b = map.bounds();
    const std::string src = plan_path.empty() ? image_path : plan_path;
    if (json) {
      calib::Json j;
      j.add("plan", src)
          .add("out", out_path)
          .add("name", map.name)
          .add("width_cells", plan.width)
          .add("height_cells", plan.height)
          .add("resolution", plan.resolution)
          .add("occupied_cells", static_cast<int>(plan.count(OccupancyPlan::kOccupied)))
          .add("free_cells", static_cast<int>(plan.count(OccupancyPlan::kFree)))
          .add("boundary_cell_edges", static_cast<int>(r.boundary_cells))
          .add("raw_segments", static_cast<int>(r.raw_segments))
          .add("walls", static_cast<int>(map.walls.size()))
          .add("snapped", static_cast<int>(r.snapped))
          .add("dropped_short", static_cast<int>(r.dropped_short))
          .add("despeckled", static_cast<int>(r.despeckled))
          .add("dominant_angle_deg", r.dominant_angle * 180.0 / M_PI)
          .add("edges", static_cast<int>(map.edges.size()))
          .add("bounds", std::vector<double>{b[0], b[1], b[2], b[3]});
      jout.print(j.str());
    } else {
      std::cout << "plan_to_map: " << src << " (" << plan.width << " x " << plan.height
                << " cells of " << plan.resolution << " m) -> " << out_path << ": "
                << map.walls.size() << " wall faces (" << r.snapped << " snapped to the axes at "
                << r.dominant_angle * 180.0 / M_PI << " deg, " << r.dropped_short
                << " shorter than " << opt.min_length << " m dropped), " << map.edges.size()
                << " edges" << (merge_path.empty() ? "" : " from " + merge_path) << ", bounds ["
                << b[0] << ", " << b[1] << "] .. [" << b[2] << ", " << b[3] << "] m\n";
    }
  } catch (const std::exception& e) {
    return p.error(cli::kExitFailed, e.what());
  }
  return cli::kExitOk;
}

}  // namespace edgeloc_tool_plan_to_map

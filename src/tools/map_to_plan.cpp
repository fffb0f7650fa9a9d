// map_to_plan: the walls of a map.yaml as a ROS map_server map (YAML + PGM) for move_base and
// rviz users (issue 16). Thin shell over edgeloc/core/plan_import.h; docs/mapping.md.
//   rosrun edgeloc map_to_plan --map maps/mmw4f/map.yaml --out /tmp/mmw4f_plan/plan.yaml
#include <iostream>
#include <stdexcept>
#include <string>

#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/plan_import.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_map_to_plan {

namespace {

const char* const kUsage =
    "Usage: map_to_plan --map MAP.yaml --out DIR/plan.yaml [options]\n"
    "Writes the walls of a global map as a ROS map_server map: DIR/plan.yaml and DIR/plan.pgm\n"
    "(map_saver's conventions: origin is the lower-left pixel's corner, image rows top-down,\n"
    "occupied 0, free 254, unknown 205, trinary mode, occupied_thresh 0.65, free_thresh 0.196).\n"
    "Each wall face is drawn as an occupied band behind it (on its right walking from a to b, as\n"
    "make_map and plan_to_map write walls); the free space in front of the faces is free, the\n"
    "rest unknown.\n"
    "Options:\n"
    "  --map FILE             global map (maps/<site>/map.yaml), required\n"
    "  --out FILE             map_server YAML to write (the PGM goes beside it), required\n"
    "  --resolution R         cell size [m] (default 0.05)\n"
    "  --thickness T          occupied band behind each face [m] (default 0.10)\n"
    "  --margin M             border around the map [m] (default 0.5)\n"
    "  --centred              centre the band on the face (for walls of either orientation)\n"
    "  --json                 print one JSON summary object on stdout\n"
    "  -h, --help             this text\n"
    "Exit status: 0 ok, 1 input refused (the map, an unwritable output), 2 bad arguments.\n";

}  // namespace

int run(int argc, char** argv) {
  std::string map_path, out_path;
  PlanExportOptions opt;
  bool centred = false, json = false;
  cli::Parser p("map_to_plan", kUsage);
  p.value("--map", &map_path)
      .value("--out", &out_path)
      .number("--resolution", &opt.resolution)
      .number("--thickness", &opt.wall_thickness)
      .number("--margin", &opt.margin)
      .flag("--centred", &centred)
      .json(&json);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (map_path.empty() || out_path.empty())
      throw std::invalid_argument("--map and --out are required");
    opt.solid_on_right = !centred;
    if (!(opt.resolution > 0.0))
      throw std::invalid_argument("--resolution must be > 0 [m], got " + p.get("--resolution"));
    if (!(opt.wall_thickness > 0.0))
      throw std::invalid_argument("--thickness must be > 0 [m], got " + p.get("--thickness"));
    opt.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  cli::JsonStdout jout(json);
  p.setJsonStdout(&jout);
  try {
    const GlobalMap map = loadGlobalMapYaml(map_path);
    if (map.walls.empty())
      throw std::runtime_error(map_path + ": walls: the map has no walls to draw");
    const OccupancyPlan plan = rasterisePlan(map, opt);
    const std::string image = saveMapServerPlan(plan, out_path);
    if (json) {
      calib::Json j;
      j.add("map", map_path)
          .add("out", out_path)
          .add("image", image)
          .add("width_cells", plan.width)
          .add("height_cells", plan.height)
          .add("resolution", plan.resolution)
          .add("origin", std::vector<double>{plan.origin.x(), plan.origin.y(), plan.yaw})
          .add("walls", static_cast<int>(map.walls.size()))
          .add("occupied_cells", static_cast<int>(plan.count(OccupancyPlan::kOccupied)))
          .add("free_cells", static_cast<int>(plan.count(OccupancyPlan::kFree)));
      jout.print(j.str());
    } else {
      std::cout << "map_to_plan: " << map_path << " (" << map.walls.size() << " walls) -> "
                << out_path << " + " << image << ": " << plan.width << " x " << plan.height
                << " cells of " << plan.resolution << " m, origin [" << plan.origin.x() << ", "
                << plan.origin.y() << "], " << plan.count(OccupancyPlan::kOccupied) << " occupied, "
                << plan.count(OccupancyPlan::kFree) << " free\n";
    }
  } catch (const std::exception& e) {
    return p.error(cli::kExitFailed, e.what());
  }
  return cli::kExitOk;
}

}  // namespace edgeloc_tool_map_to_plan

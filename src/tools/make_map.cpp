// make_map: derives the 2D global map (maps/<site>/map.yaml) from a world description, optionally
// perturbed as a surveyed building plan would be.
//   rosrun edgeloc make_map --world maps/mmw4f/world.yaml --out maps/mmw4f/map.yaml
//       [--survey-noise 0.01 --missing 0.05 --extra 0.05 --seed 1]
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "edgeloc/core/global_map.h"
#include "edgeloc/core/world.h"
#include "edgeloc/tools/cli.h"

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_make_map {

namespace {

const char* const kUsage =
    "Usage: make_map --world WORLD.yaml --out MAP.yaml [options]\n"
    "Derives the 2D global map (vertical edges and wall faces, map frame) from a world\n"
    "description, as in maps/README.md.\n"
    "Options:\n"
    "  --world FILE         world description (maps/<site>/world.yaml), required\n"
    "  --out FILE           global map to write (maps/<site>/map.yaml), required\n"
    "  --survey-noise SIG   Gaussian survey noise per axis [m] (default 0)\n"
    "  --missing FRAC       fraction of edges dropped, in [0, 1) (default 0)\n"
    "  --extra FRAC         spurious edges added, as a fraction of the edge count (default 0)\n"
    "  --seed N             random seed of the perturbation (default 1)\n"
    "  --merge-distance D   corners closer than D are one edge [m] (default 0.04)\n"
    "  --max-building-size L  refuse a world wider or longer than L [m] (default 500): one\n"
    "                       stray coordinate (a typo, a unit error) is named, not mapped\n"
    "  -h, --help           this text\n";

}  // namespace

int run(int argc, char** argv) {
  std::string world_path, out_path;
  edgeloc::SurveyPerturbation pert;
  edgeloc::GlobalMapOptions opts;
  double max_building_size = edgeloc::kDefaultMaxBuildingSize;
  edgeloc::cli::Parser p("make_map", kUsage);
  p.value("--world", &world_path)
      .value("--out", &out_path)
      .number("--survey-noise", &pert.noise_sigma)
      .number("--missing", &pert.missing_fraction)
      .number("--extra", &pert.extra_fraction)
      .count("--seed", &pert.seed, 0, 4294967295.0)
      .number("--merge-distance", &opts.merge_distance)
      .number("--max-building-size", &max_building_size);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (world_path.empty() || out_path.empty())
      throw std::invalid_argument("--world and --out are required");
    pert.validate();
    opts.validate();
    if (!(max_building_size > 0.0) || !std::isfinite(max_building_size))
      throw std::invalid_argument("--max-building-size must be a finite positive number [m]");
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  try {
    const edgeloc::World world = edgeloc::loadWorldYaml(world_path, max_building_size);
    edgeloc::GlobalMap map = edgeloc::deriveGlobalMap(world, opts);
    const std::size_t n0 = map.edges.size();
    const bool perturbed =
        pert.noise_sigma > 0 || pert.missing_fraction > 0 || pert.extra_fraction > 0;
    if (perturbed) map = edgeloc::perturbGlobalMap(map, pert);
    edgeloc::saveGlobalMapYaml(out_path, map);
    const Eigen::Vector4d b = map.bounds();
    std::cout << "make_map: " << world_path << " -> " << out_path << ": " << map.edges.size()
              << " edges (" << n0 << " derived" << (perturbed ? ", perturbed" : "") << "), "
              << map.walls.size() << " wall segments, bounds [" << b[0] << ", " << b[1] << "] .. ["
              << b[2] << ", " << b[3] << "] m\n";
  } catch (const std::exception& e) {
    std::cerr << "make_map: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace edgeloc_tool_make_map

// make_map: derives the 2D global map (maps/<site>/map.yaml) from a world description, optionally
// perturbed as a surveyed building plan would be.
//   rosrun edgeloc make_map --world maps/mmw4f/world.yaml --out maps/mmw4f/map.yaml
//       [--survey-noise 0.01 --missing 0.05 --extra 0.05 --seed 1]
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "edgeloc/core/cli_args.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/world.h"

using edgeloc::parseNumber;

namespace {

void usage(std::ostream& os) {
  os << "Usage: make_map --world WORLD.yaml --out MAP.yaml [options]\n"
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
}

}  // namespace

int main(int argc, char** argv) {
  std::string world_path, out_path;
  edgeloc::SurveyPerturbation pert;
  edgeloc::GlobalMapOptions opts;
  double max_building_size = edgeloc::kDefaultMaxBuildingSize;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        usage(std::cout);
        return 0;
      }
      // The value of a known option; an unknown one is named as such below.
      auto v_of = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--world")
        world_path = v_of();
      else if (a == "--out")
        out_path = v_of();
      else if (a == "--survey-noise")
        pert.noise_sigma = parseNumber(a, v_of());
      else if (a == "--missing")
        pert.missing_fraction = parseNumber(a, v_of());
      else if (a == "--extra")
        pert.extra_fraction = parseNumber(a, v_of());
      else if (a == "--seed")
        pert.seed = static_cast<std::uint32_t>(parseNumber(a, v_of()));
      else if (a == "--merge-distance")
        opts.merge_distance = parseNumber(a, v_of());
      else if (a == "--max-building-size")
        max_building_size = parseNumber(a, v_of());
      else
        throw std::invalid_argument("unknown option '" + a + "' (see --help)");
    }
    if (world_path.empty() || out_path.empty())
      throw std::invalid_argument("--world and --out are required");
    pert.validate();
    opts.validate();
    if (!(max_building_size > 0.0) || !std::isfinite(max_building_size))
      throw std::invalid_argument("--max-building-size must be a finite positive number [m]");
  } catch (const std::exception& e) {
    const std::string m = e.what();
    std::cerr << "make_map: " << m << (m.find("--help") == std::string::npos ? " (see --help)" : "")
              << "\n";
    return 2;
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

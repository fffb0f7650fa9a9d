// Where the tools find the bundled files of a site: the repository's layout (maps/README.md).
#pragma once

#include <filesystem>
#include <string>

namespace edgeloc {
namespace tools {

/// The calibration the bundled sites were rendered with: <repo>/calib/b21 for a world file at
/// <repo>/maps/<site>/world.yaml (simulate, bench_render and eval_perception default to it).
inline std::string defaultCalibDir(const std::string& world_path) {
  namespace fs = std::filesystem;
  return (fs::absolute(world_path).parent_path().parent_path().parent_path() / "calib" / "b21")
      .string();
}

}  // namespace tools
}  // namespace edgeloc

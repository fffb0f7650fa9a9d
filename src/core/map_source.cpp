#include "edgeloc/core/map_source.h"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "edgeloc/core/world.h"

namespace edgeloc {

GlobalMap loadMapSource(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path +
                             ": cannot open the global map file (check the map_file "
                             "parameter or the map:= launch argument)");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML: " + e.what());
  }
  if (root.IsMap() && root["walls"] && !root["edges"]) return deriveGlobalMap(loadWorldYaml(path));
  return loadGlobalMapYaml(path);
}

}  // namespace edgeloc

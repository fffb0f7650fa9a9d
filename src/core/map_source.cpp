#include "edgeloc/core/map_source.h"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "edgeloc/core/world.h"
#include "edgeloc/core/yaml_strict.h"

namespace edgeloc {

GlobalMap loadMapSource(const std::string& path, double max_building_size) {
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
  rejectDuplicateKeys(root, path);
  if (root.IsMap() && root["walls"] && !root["edges"]) {
    GlobalMap m = deriveGlobalMap(loadWorldYaml(path, max_building_size));
    m.source_path = path;
    return m;
  }
  return loadGlobalMapYaml(path, max_building_size);
}

}  // namespace edgeloc

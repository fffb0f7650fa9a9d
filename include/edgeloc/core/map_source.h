// Loads the localizer's global map from either a map file (maps/<site>/map.yaml, the thesis'
// 2D global map) or a world description (maps/<site>/world.yaml, from which the global map is
// derived), chosen by the file's content. Throws std::runtime_error naming the file and key
// (duplicate keys and buildings larger than max_building_size [m] included).
#pragma once

#include <string>

#include "edgeloc/core/global_map.h"

namespace edgeloc {

GlobalMap loadMapSource(const std::string& path,
                        double max_building_size = kDefaultMaxBuildingSize);

}  // namespace edgeloc

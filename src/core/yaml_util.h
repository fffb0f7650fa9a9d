// yaml-cpp helpers shared by the core's file loaders. Private to src/core.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>

namespace edgeloc {

/// Throws std::runtime_error naming `path` and the key when a map in `node` (at any depth)
/// has the same key twice: yaml-cpp keeps both and operator[] silently returns the first.
inline void refuseDuplicateKeys(const YAML::Node& node, const std::string& path,
                                const std::string& where = "") {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
      const std::string at = where.empty() ? key : where + "." + key;
      if (!seen.insert(key).second)
        throw std::runtime_error(path + ": key '" + at +
                                 "' is given twice (the second would be ignored)");
      refuseDuplicateKeys(it->second, path, at);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      refuseDuplicateKeys(node[i], path, where + "[" + std::to_string(i) + "]");
  }
}

}  // namespace edgeloc

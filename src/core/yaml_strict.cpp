#include "edgeloc/core/yaml_strict.h"

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace edgeloc {

namespace {

constexpr int kMaxDepth = 64;
constexpr std::size_t kMaxNodes = 10000000;

std::string line(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? std::string("?") : std::to_string(m.line + 1);
}

void walk(const YAML::Node& n, const std::string& path, int depth, std::size_t& count,
          const std::string& file) {
  if (++count > kMaxNodes)
    throw std::runtime_error(file + ": more than 10 million YAML nodes (aliases expanded): not a " +
                             "file of this package");
  if (depth > kMaxDepth)
    throw std::runtime_error(file + ": " + (path.empty() ? std::string("the document") : path) +
                             ": nested deeper than 64 levels");
  if (n.IsMap()) {
    std::map<std::string, std::string> seen;  // key -> line
    for (const auto& kv : n) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<complex key>");
      const std::string kp = path.empty() ? k : path + "." + k;
      const auto it = seen.find(k);
      if (it != seen.end())
        throw std::runtime_error(file + ": " + kp + ": duplicate key (line " + line(kv.first) +
                                 ", first at line " + it->second +
                                 "): yaml-cpp would silently keep the first; remove one");
      seen.emplace(k, line(kv.first));
      walk(kv.second, kp, depth + 1, count, file);
    }
  } else if (n.IsSequence()) {
    std::size_t i = 0;
    for (const auto& e : n) walk(e, path + "[" + std::to_string(i++) + "]", depth + 1, count, file);
  }
}

}  // namespace

void rejectDuplicateKeys(const YAML::Node& root, const std::string& file) {
  std::size_t count = 0;
  walk(root, "", 0, count, file);
}

YAML::Node loadYamlStrict(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the " + what + " (check the path)");
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML (line " + std::to_string(e.mark.line + 1) +
                             ", column " + std::to_string(e.mark.column + 1) + "): " + e.msg);
  }
  rejectDuplicateKeys(root, path);
  return root;
}

}  // namespace edgeloc

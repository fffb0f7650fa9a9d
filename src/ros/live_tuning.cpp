#include "edgeloc/ros/live_tuning.h"

#include <map>
#include <sstream>

namespace edgeloc {

YAML::Node configToYaml(const dynamic_reconfigure::Config& c) {
  YAML::Node n(YAML::NodeType::Map);
  for (const auto& p : c.bools) n[p.name] = static_cast<bool>(p.value);
  for (const auto& p : c.ints) n[p.name] = p.value;
  for (const auto& p : c.doubles) n[p.name] = p.value;
  for (const auto& p : c.strs) n[p.name] = p.value;
  return n;
}

namespace {
std::map<std::string, std::string> flat(const dynamic_reconfigure::Config& c) {
  std::map<std::string, std::string> m;
  auto put = [&](const std::string& k, const auto& v) {
    std::ostringstream o;
    o.precision(10);
    o << v;
    m[k] = o.str();
  };
  for (const auto& p : c.bools) put(p.name, p.value ? "true" : "false");
  for (const auto& p : c.ints) put(p.name, p.value);
  for (const auto& p : c.doubles) put(p.name, p.value);
  for (const auto& p : c.strs) put(p.name, p.value);
  return m;
}
}  // namespace

std::vector<std::string> configChanges(const dynamic_reconfigure::Config& before,
                                       const dynamic_reconfigure::Config& after) {
  const auto a = flat(before), b = flat(after);
  std::vector<std::string> out;
  for (const auto& [k, v] : b) {
    const auto it = a.find(k);
    if (it == a.end() || it->second != v)
      out.push_back(k + " " + (it == a.end() ? std::string("(unset)") : it->second) + " -> " + v);
  }
  return out;
}

}  // namespace edgeloc

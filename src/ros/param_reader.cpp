#include "edgeloc/ros/param_reader.h"

#include "edgeloc/core/yaml_strict.h"

namespace edgeloc {

ParamReader::ParamReader(const std::string& yaml_file, std::string component)
    : yaml_(true), component_(std::move(component)), where_(yaml_file) {
  try {
    yaml_node_ = YAML::LoadFile(yaml_file);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(yaml_file + ": cannot open parameter file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(yaml_file + ": not valid YAML: " + e.what());
  }
  rejectDuplicateKeys(yaml_node_, yaml_file);
  if (yaml_node_.IsNull()) yaml_node_ = YAML::Node(YAML::NodeType::Map);
  if (!yaml_node_.IsMap())
    throw std::runtime_error(yaml_file + ": a parameter file must be a map of key: value");
}

std::vector<std::string> ParamReader::finish() const {
  std::vector<std::string> keys, unknown;
  if (yaml_) {
    for (const auto& kv : yaml_node_) keys.push_back(kv.first.as<std::string>());
  } else {
    std::vector<std::string> names;
    pnh_->getParamNames(names);
    const std::string prefix = pnh_->getNamespace() + "/";
    for (const auto& n : names)
      if (n.compare(0, prefix.size(), prefix) == 0) keys.push_back(n.substr(prefix.size()));
  }
  for (const auto& key : keys) {
    bool known = used_.count(key) > 0;
    for (const auto& u : used_)
      if (key.compare(0, u.size() + 1, u + "/") == 0) known = true;
    if (!known) {
      unknown.push_back(key);
      ROS_WARN_STREAM(component_ << ": unknown parameter " << where_ << "/" << key
                                 << " is ignored (typo? see launch/params/ for the keys)");
    }
  }
  std::ostringstream o;
  for (size_t i = 0; i < effective_.size(); ++i) o << (i ? ", " : "") << effective_[i];
  ROS_INFO_STREAM(component_ << " configuration: " << o.str());
  return unknown;
}

}  // namespace edgeloc

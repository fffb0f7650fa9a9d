#include "edgeloc/ros/param_reader.h"

namespace edgeloc {

void ParamReader::finish() const {
  std::vector<std::string> names;
  ros::NodeHandle(pnh_).getParamNames(names);
  const std::string prefix = pnh_.getNamespace() + "/";
  for (const auto& n : names) {
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string key = n.substr(prefix.size());
    bool known = used_.count(key) > 0;
    // Keys of a nested namespace the component reads as a whole (e.g. "a/b") count via "a".
    for (const auto& u : used_)
      if (key.compare(0, u.size() + 1, u + "/") == 0) known = true;
    if (!known)
      ROS_WARN_STREAM(component_ << ": unknown parameter " << n
                                 << " is ignored (typo? see launch/params/ for the keys)");
  }
  std::ostringstream o;
  for (size_t i = 0; i < effective_.size(); ++i) o << (i ? ", " : "") << effective_[i];
  ROS_INFO_STREAM(component_ << " configuration: " << o.str());
}

}  // namespace edgeloc

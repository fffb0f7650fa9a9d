// Reads one component's options from the parameter server (a nodelet's private namespace) or
// from a parameter YAML file (launch/params/*.yaml, for the offline runner), with the same keys:
// every key is optional (the options struct holds the defaults), a key of the wrong type is an
// error naming the parameter, unknown keys are warned about (a typo otherwise goes unnoticed),
// and the effective configuration is logged once.
#pragma once

#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace edgeloc {

class ParamReader {
 public:
  /// From the parameter server, under pnh's namespace.
  ParamReader(const ros::NodeHandle& pnh, std::string component)
      : pnh_(new ros::NodeHandle(pnh)),
        component_(std::move(component)),
        where_(pnh.getNamespace()) {}
  /// From a parameter YAML file; throws std::runtime_error naming the file when unreadable.
  ParamReader(const std::string& yaml_file, std::string component);
  /// From a YAML map in memory (live tuning, live_tuning.h); `where` names its source.
  ParamReader(const YAML::Node& map, std::string component, std::string where)
      : yaml_(true), yaml_node_(map), component_(std::move(component)), where_(std::move(where)) {}

  /// Reads `key` into `value` when set; leaves the default otherwise. Throws
  /// std::invalid_argument naming the parameter when it is set with the wrong type.
  template <class T>
  void get(const std::string& key, T& value) {
    used_.insert(key);
    bool set = false;
    if (yaml_) {
      const YAML::Node n = yaml_node_[key];
      if (n) {
        try {
          value = n.as<T>();
        } catch (const YAML::Exception&) {
          throw std::invalid_argument(wrongType(key));
        }
        set = true;
      }
    } else if (pnh_->hasParam(key)) {
      T v{};
      if (!pnh_->getParam(key, v)) throw std::invalid_argument(wrongType(key));
      value = v;
      set = true;
    }
    record(key, value, set);
  }
  void get(const std::string& key, float& value) {
    double d = value;
    get(key, d);
    value = static_cast<float>(d);
  }
  void get(const std::string& key, unsigned& value) {
    int i = static_cast<int>(value);
    get(key, i);
    if (i < 0) throw std::invalid_argument(where_ + "/" + key + " must be >= 0");
    value = static_cast<unsigned>(i);
  }
  /// Marks keys that belong to another reader of the same namespace (not warned about).
  void allow(const std::string& key) { used_.insert(key); }

  /// Warns about unknown keys and logs the effective configuration once. Returns the unknown
  /// keys (for tools, which print them).
  std::vector<std::string> finish() const;

  /// Runs an options struct's validate() and turns its std::invalid_argument into one that
  /// names where the parameters came from.
  template <class Options>
  void validate(const Options& o) const {
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(component_ + " parameters in " + where_ + ": " + e.what());
    }
  }
  const std::string& where() const { return where_; }
  /// The effective configuration, one "key=value" per entry.
  const std::vector<std::string>& effective() const { return effective_; }

 private:
  std::string wrongType(const std::string& key) const {
    return "parameter " + where_ + "/" + key + " has the wrong type (see launch/params/)";
  }
  template <class T>
  void record(const std::string& key, const T& v, bool set) {
    std::ostringstream o;
    o << key << "=" << v << (set ? "" : " (default)");
    effective_.push_back(o.str());
  }

  std::shared_ptr<ros::NodeHandle> pnh_;  ///< null when reading a file (no ros::init needed)
  bool yaml_ = false;
  YAML::Node yaml_node_;
  std::string component_, where_;
  std::set<std::string> used_;
  std::vector<std::string> effective_;
};

}  // namespace edgeloc

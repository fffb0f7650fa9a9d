// Reads one component's options from the parameter server: every key is optional (the options
// struct holds the defaults), a key of the wrong type is an error naming the parameter, unknown
// keys under the node's private namespace are warned about (a typo otherwise goes unnoticed),
// and the effective configuration is logged once.
#pragma once

#include <ros/ros.h>

#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace edgeloc {

class ParamReader {
 public:
  ParamReader(const ros::NodeHandle& pnh, std::string component)
      : pnh_(pnh), component_(std::move(component)) {}

  /// Reads `key` into `value` when set; leaves the default otherwise. Throws
  /// std::invalid_argument naming the parameter when it is set with the wrong type.
  template <class T>
  void get(const std::string& key, T& value) {
    used_.insert(key);
    if (!pnh_.hasParam(key)) {
      record(key, value, false);
      return;
    }
    T v{};
    if (!pnh_.getParam(key, v)) throw std::invalid_argument(wrongType(key));
    value = v;
    record(key, value, true);
  }
  void get(const std::string& key, float& value) {
    double d = value;
    get(key, d);
    value = static_cast<float>(d);
  }
  void get(const std::string& key, unsigned& value) {
    int i = static_cast<int>(value);
    get(key, i);
    if (i < 0) throw std::invalid_argument(pnh_.resolveName(key) + " must be >= 0");
    value = static_cast<unsigned>(i);
  }
  /// Marks keys that belong to another reader in the same namespace (not warned about).
  void allow(const std::string& key) { used_.insert(key); }

  /// Warns about unknown keys and logs the effective configuration once.
  void finish() const;

  /// Runs `validate` (an options struct's validate()) and turns its std::invalid_argument into
  /// one that names this node's parameter namespace.
  template <class Options>
  void validate(const Options& o) const {
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(component_ + " parameters under " + pnh_.getNamespace() + ": " +
                                  e.what());
    }
  }

 private:
  std::string wrongType(const std::string& key) const {
    return "parameter " + pnh_.resolveName(key) + " has the wrong type (see launch/params/)";
  }
  template <class T>
  void record(const std::string& key, const T& v, bool set) {
    std::ostringstream o;
    o << key << "=" << v << (set ? "" : " (default)");
    effective_.push_back(o.str());
  }
  template <class T>
  void record(const std::string& key, const std::vector<T>& v, bool set) {
    std::ostringstream o;
    o << key << "=[";
    for (size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v[i];
    o << "]" << (set ? "" : " (default)");
    effective_.push_back(o.str());
  }

  ros::NodeHandle pnh_;
  std::string component_;
  std::set<std::string> used_;
  std::vector<std::string> effective_;
};

}  // namespace edgeloc

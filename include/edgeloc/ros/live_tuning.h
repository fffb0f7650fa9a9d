// Live tuning (dynamic_reconfigure, docs/live_tuning.md): a component's .cfg keys (cfg/*.cfg, the
// same keys as its launch/params/ file) applied to its options struct through the same loader as
// the parameter files and its validate(), so a value is accepted or refused exactly as it would
// be in the file. A refused change keeps the old options and configuration and says why.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "edgeloc/ros/param_reader.h"

namespace edgeloc {

/// The values of a dynamic_reconfigure configuration as a YAML map (key -> value).
YAML::Node configToYaml(const dynamic_reconfigure::Config& c);
/// "key old -> new" for each key whose value differs between the two configurations.
std::vector<std::string> configChanges(const dynamic_reconfigure::Config& before,
                                       const dynamic_reconfigure::Config& after);

/// `current` with the values of `c` applied by `load` (a load*Options of options.h); throws
/// std::invalid_argument naming the component, `where` and the field when a value is refused.
template <class Options>
Options applyLive(const std::function<Options(ParamReader&, const Options&)>& load,
                  const Options& current, const dynamic_reconfigure::Config& c,
                  const std::string& component, const std::string& where) {
  ParamReader p(configToYaml(c), component, where + " (dynamic_reconfigure)");
  return load(p, current);
}

/// A dynamic_reconfigure server in the private namespace `pnh` whose changes go through
/// applyLive and then `apply` (which installs the options in the core object; it runs in pnh's
/// callback queue, i.e. between the nodelet's own callbacks). The server starts from the
/// parameter server's values, which the nodelet has just loaded the same options from.
template <class Config, class Options>
class LiveOptions {
 public:
  using Load = std::function<Options(ParamReader&, const Options&)>;
  using Apply = std::function<void(const Options&)>;

  LiveOptions(const ros::NodeHandle& pnh, std::string component, const Options& current, Load load,
              Apply apply)
      : component_(std::move(component)),
        where_(pnh.getNamespace()),
        current_(current),
        load_(std::move(load)),
        apply_(std::move(apply)),
        server_(new dynamic_reconfigure::Server<Config>(pnh)) {
    server_->setCallback(boost::bind(&LiveOptions::onChange, this, boost::placeholders::_1,
                                     boost::placeholders::_2));
  }
  const Options& current() const { return current_; }

 private:
  void onChange(Config& c, uint32_t /*level*/) {
    dynamic_reconfigure::Config msg;
    c.__toMessage__(msg);
    try {
      const Options o = applyLive(load_, current_, msg, component_, where_);
      apply_(o);
      current_ = o;
    } catch (const std::invalid_argument& e) {
      ROS_WARN_STREAM(component_ << ": live change refused, keeping the previous values: "
                                 << e.what());
      if (have_last_) c.__fromMessage__(last_);  // what the server reports back
      return;
    }
    if (have_last_) {
      const auto changes = configChanges(last_, msg);
      std::string s;
      for (const auto& ch : changes) s += (s.empty() ? "" : ", ") + ch;
      if (!s.empty()) ROS_INFO_STREAM(component_ << ": live change applied: " << s);
    }
    last_ = msg;
    have_last_ = true;
  }

  std::string component_, where_;
  Options current_;
  Load load_;
  Apply apply_;
  dynamic_reconfigure::Config last_;
  bool have_last_ = false;
  std::unique_ptr<dynamic_reconfigure::Server<Config>> server_;
};

}  // namespace edgeloc

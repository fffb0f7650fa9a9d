// The JSON writer shared by the calibration tools (and jsonString of edgeloc/ros/bag_reader.h).
// ROS-free. The tools' argument parser is edgeloc/tools/cli.h.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace edgeloc {
namespace calib {

/// Builds one JSON object; values are appended in call order.
class Json {
 public:
  Json& add(const std::string& key, double v);
  Json& add(const std::string& key, int v);
  Json& add(const std::string& key, bool v);
  Json& add(const std::string& key, const std::string& v);
  Json& add(const std::string& key, const char* v) { return add(key, std::string(v)); }
  Json& add(const std::string& key, const std::vector<double>& v);
  Json& add(const std::string& key, const std::vector<std::string>& v);
  Json& addRaw(const std::string& key, const std::string& json);
  std::string str() const { return "{" + body_.str() + "}"; }
  static std::string quote(const std::string& s);
  static std::string number(double v);

 private:
  void key(const std::string& k);
  std::ostringstream body_;
  bool first_ = true;
};

/// JSON array of already-serialised values.
std::string jsonArray(const std::vector<std::string>& items);

}  // namespace calib
}  // namespace edgeloc

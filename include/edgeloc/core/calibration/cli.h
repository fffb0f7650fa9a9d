// Small helpers shared by the calibration tools: a `--key value` argument parser and a JSON
// writer. ROS-free.
#pragma once

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace edgeloc {
namespace calib {

/// Parses `--key value` and `--flag` arguments. Unknown keys throw std::invalid_argument.
class ArgParser {
 public:
  /// `with_value`: keys that take a value; `flags`: keys that do not.
  ArgParser(int argc, char** argv, const std::set<std::string>& with_value,
            const std::set<std::string>& flags);
  bool has(const std::string& key) const { return values_.count(key) > 0; }
  std::string get(const std::string& key, const std::string& def = "") const;
  double getDouble(const std::string& key, double def) const;
  int getInt(const std::string& key, int def) const;

 private:
  std::map<std::string, std::string> values_;
};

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

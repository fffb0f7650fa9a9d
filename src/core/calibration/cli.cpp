#include "edgeloc/core/calibration/cli.h"

#include <cmath>
#include <cstdio>

namespace edgeloc {
namespace calib {

std::string Json::quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

std::string Json::number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void Json::key(const std::string& k) {
  if (!first_) body_ << ", ";
  first_ = false;
  body_ << quote(k) << ": ";
}

Json& Json::add(const std::string& k, double v) {
  key(k);
  body_ << number(v);
  return *this;
}
Json& Json::add(const std::string& k, int v) {
  key(k);
  body_ << v;
  return *this;
}
Json& Json::add(const std::string& k, bool v) {
  key(k);
  body_ << (v ? "true" : "false");
  return *this;
}
Json& Json::add(const std::string& k, const std::string& v) {
  key(k);
  body_ << quote(v);
  return *this;
}
Json& Json::add(const std::string& k, const std::vector<double>& v) {
  key(k);
  body_ << "[";
  for (size_t i = 0; i < v.size(); ++i) body_ << (i ? ", " : "") << number(v[i]);
  body_ << "]";
  return *this;
}
Json& Json::add(const std::string& k, const std::vector<std::string>& v) {
  key(k);
  body_ << "[";
  for (size_t i = 0; i < v.size(); ++i) body_ << (i ? ", " : "") << quote(v[i]);
  body_ << "]";
  return *this;
}
Json& Json::addRaw(const std::string& k, const std::string& json) {
  key(k);
  body_ << json;
  return *this;
}

std::string jsonArray(const std::vector<std::string>& items) {
  std::string o = "[";
  for (size_t i = 0; i < items.size(); ++i) o += (i ? ", " : "") + items[i];
  return o + "]";
}

}  // namespace calib
}  // namespace edgeloc

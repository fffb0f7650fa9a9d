#include "edgeloc/core/calibration/cli.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace edgeloc {
namespace calib {

ArgParser::ArgParser(int argc, char** argv, const std::set<std::string>& with_value,
                     const std::set<std::string>& flags) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + a + "'");
    a = a.substr(2);
    std::string value;
    const auto eq = a.find('=');
    bool inline_value = false;
    if (eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      inline_value = true;
    }
    if (flags.count(a)) {
      if (inline_value) throw std::invalid_argument("--" + a + " takes no value");
      values_[a] = "1";
    } else if (with_value.count(a)) {
      if (!inline_value) {
        // "--pan-tilt --json": the next option is not this one's value.
        if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0)
          throw std::invalid_argument("--" + a + " needs a value");
        value = argv[++i];
      }
      values_[a] = value;
    } else {
      throw std::invalid_argument("unknown option '--" + a + "' (see --help)");
    }
  }
}

std::string ArgParser::get(const std::string& key, const std::string& def) const {
  const auto it = values_.find(key);
  return it == values_.end() ? def : it->second;
}

double ArgParser::getDouble(const std::string& key, double def) const {
  if (!has(key)) return def;
  try {
    size_t n = 0;
    const std::string s = get(key);
    const double v = std::stod(s, &n);
    if (n != s.size() || !std::isfinite(v)) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument("--" + key + ": '" + get(key) + "' is not a finite number");
  }
}

int ArgParser::getInt(const std::string& key, int def) const {
  if (!has(key)) return def;
  try {
    size_t n = 0;
    const std::string s = get(key);
    const int v = std::stoi(s, &n);
    if (n != s.size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument("--" + key + ": '" + get(key) + "' is not an integer");
  }
}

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

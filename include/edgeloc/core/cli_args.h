// Argument helpers shared by the command-line tools. ROS-free.
#pragma once

#include <stdexcept>
#include <string>

namespace edgeloc {

/// The whole of `v` as a number; throws std::invalid_argument naming the option otherwise
/// ("--max-frames expects a number, got 'ten'").
inline double parseNumber(const std::string& opt, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument("");
    return d;
  } catch (const std::exception&) {
    throw std::invalid_argument(opt + " expects a number, got '" + v + "'");
  }
}

/// The value of option argv[i], which is argv[i + 1]; advances i past it. Throws
/// std::invalid_argument naming the option when it is the last argument ("--bag needs a value").
inline std::string optionValue(int argc, char** argv, int& i) {
  const std::string opt = argv[i];
  if (i + 1 >= argc) throw std::invalid_argument(opt + " needs a value");
  return argv[++i];
}

}  // namespace edgeloc

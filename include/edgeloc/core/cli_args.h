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

}  // namespace edgeloc

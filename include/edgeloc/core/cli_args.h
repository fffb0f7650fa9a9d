// Number parsing shared by the command-line tools (their parser, edgeloc/tools/cli.h, reads
// numbers with these). ROS-free.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace edgeloc {

/// The whole of `v` as a finite number; throws std::invalid_argument naming the option otherwise
/// ("--max-frames expects a number, got 'ten'"; "nan", "inf" and overflowing values are refused).
inline double parseNumber(const std::string& opt, const std::string& v) {
  double d = 0.0;
  try {
    std::size_t used = 0;
    d = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument(opt + " expects a number, got '" + v + "'");
  }
  if (!std::isfinite(d))
    throw std::invalid_argument(opt + " expects a finite number, got '" + v + "'");
  return d;
}

/// A whole number in [0, max] ("--max-frames expects a whole number >= 0, got '-3'").
inline long parseCount(const std::string& opt, const std::string& v, double max = 1e12) {
  const double d = parseNumber(opt, v);
  if (d < 0 || d > max || d != std::floor(d))
    throw std::invalid_argument(opt + " expects a whole number from 0 to " +
                                std::to_string(static_cast<long long>(max)) + ", got '" + v + "'");
  return static_cast<long>(d);
}

/// `n` finite numbers separated by commas ("--initial expects X,Y,YAW (3 numbers), got '1,2'").
inline std::vector<double> parseNumbers(const std::string& opt, const std::string& v, std::size_t n,
                                        const std::string& form) {
  std::vector<double> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = v.find(',', start);
    const std::string cell = v.substr(start, comma == std::string::npos ? comma : comma - start);
    try {
      out.push_back(parseNumber(opt, cell));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(opt + " expects " + form + " (" + std::to_string(n) +
                                  " finite numbers), got '" + v + "'");
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != n)
    throw std::invalid_argument(opt + " expects " + form + " (" + std::to_string(n) +
                                " finite numbers), got '" + v + "'");
  return out;
}

}  // namespace edgeloc

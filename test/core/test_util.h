// What the core tests share: where the real public data is and the infinity they compare with.
// The tests of one area are compiled together (CMakeLists.txt, edgeloc_test_program), so a helper
// that several files need lives here once, and each file's own helpers keep names of their own.
#pragma once

#include <cstdlib>
#include <limits>
#include <string>

namespace edgeloc {
namespace test {

/// The real public data (../shared/data, see its README.md): EDGELOC_DATA_DIR when set and not
/// empty, else the directory CMake was configured with.
inline std::string dataDir() {
  const char* env = std::getenv("EDGELOC_DATA_DIR");
  return env && *env ? env : EDGELOC_DATA_DIR_DEFAULT;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace test
}  // namespace edgeloc

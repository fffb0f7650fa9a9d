// The core libraries (include/edgeloc/core, include/edgeloc/sim, src/core, src/sim) and the tools'
// argument parser (include/edgeloc/tools, src/tools/common) must not use ROS: this test scans their
// sources for ROS includes, so that the split the build intends holds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

TEST(Architecture, CoreHasNoRosIncludes) {
  const std::vector<std::string> dirs = {
      "include/edgeloc/core", "include/edgeloc/sim", "include/edgeloc/tools", "src/core", "src/sim",
      "src/tools/common"};
  const std::regex ros_include(
      R"(^\s*#\s*include\s*[<"](ros/|rosbag/|tf2|tf/|nodelet/|pluginlib/|image_transport/|cv_bridge/|message_filters/|camera_calibration_parsers/|camera_info_manager/|mrpt/ros1bridge/|(std|geometry|sensor|nav|visualization|diagnostic|stereo)_msgs/|std_srvs/|edgeloc/(ros/|[A-Z])))");
  int files = 0;
  std::vector<std::string> offenders;
  for (const auto& d : dirs) {
    const fs::path root = fs::path(EDGELOC_SOURCE_DIR) / d;
    if (!fs::exists(root)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      if (!e.is_regular_file()) continue;
      const auto ext = e.path().extension().string();
      if (ext != ".h" && ext != ".hpp" && ext != ".cpp") continue;
      ++files;
      std::ifstream in(e.path());
      std::string line;
      int n = 0;
      while (std::getline(in, line)) {
        ++n;
        if (std::regex_search(line, ros_include))
          offenders.push_back(e.path().string() + ":" + std::to_string(n) + ": " + line);
      }
    }
  }
  EXPECT_GT(files, 0) << "no core sources found under " << EDGELOC_SOURCE_DIR;
  for (const auto& o : offenders) ADD_FAILURE() << "ROS include in core code: " << o;
}

#include "edgeloc/ros/float_grid_msgs.h"

#include <algorithm>
#include <cmath>

namespace edgeloc {
namespace ros_conv {

nav_msgs::OccupancyGrid toOccupancyGrid(const FloatGrid& g, double max_value,
                                        const std::string& frame_id, const ros::Time& stamp) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.info.map_load_time = stamp;
  m.info.resolution = static_cast<float>(g.getResolution());
  m.info.width = static_cast<uint32_t>(g.getSizeX());
  m.info.height = static_cast<uint32_t>(g.getSizeY());
  m.info.origin.position.x = g.getXMin();
  m.info.origin.position.y = g.getYMin();
  m.info.origin.orientation.w = 1.0;
  m.data.resize(static_cast<size_t>(m.info.width) * m.info.height);
  const double k = max_value > 0 ? 100.0 / max_value : 0.0;
  for (size_t y = 0; y < g.getSizeY(); ++y)
    for (size_t x = 0; x < g.getSizeX(); ++x) {
      const float* v = g.cellByIndex(static_cast<unsigned>(x), static_cast<unsigned>(y));
      const double s = v ? std::clamp(*v * k, 0.0, 100.0) : 0.0;
      m.data[y * m.info.width + x] = static_cast<int8_t>(std::lround(s));
    }
  return m;
}

}  // namespace ros_conv
}  // namespace edgeloc

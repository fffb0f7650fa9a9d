// The ideal pinhole the simulator tests render with (shared by sim_render_test and
// sim_sensor_test): square pixels, principal point at the centre, no distortion.
#pragma once

#include "edgeloc/core/camera.h"

namespace edgeloc {
namespace sim {

inline CameraInfo testCamera(int w = 320, int h = 240, double f = 210.0) {
  CameraInfo c;
  c.width = w;
  c.height = h;
  c.K << f, 0, (w - 1) / 2.0, 0, f, (h - 1) / 2.0, 0, 0, 1;
  c.P.setZero();
  c.P.block<3, 3>(0, 0) = c.K;
  c.D.assign(5, 0.0);
  return c;
}

}  // namespace sim
}  // namespace edgeloc

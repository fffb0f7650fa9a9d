// libFuzzer: the calibration loaders the launch files and tools read: camera_info YAML
// (calib/<robot>/left.yaml, right.yaml), the head geometry (head.yaml) and a ViSP pose file
// (calibrate_wheel_eye's input), each on the same input; then the stereo model of the camera
// read as both sides.
#include "edgeloc/core/calibration/wheel_eye.h"
#include "edgeloc/core/camera.h"
#include "edgeloc/core/head.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  const std::string& path = edgeloc_fuzz::writeInput(data, size);
  edgeloc_fuzz::expectNamedRefusal(path, [&] {
    const edgeloc::CameraInfo c = edgeloc::loadCameraInfoYaml(path);
    try {
      (void)edgeloc::StereoModel::fromCameraInfos(c, c);
    } catch (const std::invalid_argument&) {
    }
  });
  edgeloc_fuzz::expectNamedRefusal(path, [&] { (void)edgeloc::loadHeadYaml(path); });
  edgeloc_fuzz::expectNamedRefusal(path, [&] {
    const Eigen::Isometry3d T = edgeloc::calib::loadVispPoseYaml(path);
    if (!T.matrix().allFinite()) edgeloc_fuzz::finding("a non-finite pose was loaded");
  });
  return 0;
}

// The calibration loaders name the file in every error: NaN and duplicate keys in a
// vpPoseVector, head or camera_info YAML, and camera_info intrinsics with a model the calibration
// tools cannot undistort (equidistant used to be read as plumb_bob).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "edgeloc/core/calibration/intrinsics.h"
#include "edgeloc/core/calibration/wheel_eye.h"
#include "edgeloc/core/camera.h"
#include "edgeloc/core/head.h"

using namespace edgeloc;

namespace {

std::string write(const std::string& name, const std::string& text) {
  static std::string dir;
  if (dir.empty()) {
    char tmpl[] = "/tmp/edgeloc_calib_files_XXXXXX";
    dir = ::mkdtemp(tmpl);
  }
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string shipped(const std::string& rel) {
  std::ifstream f(std::string(EDGELOC_SOURCE_DIR) + "/" + rel);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(CalibrationFiles, PoseVectorWithNanOrWithoutDataNamesTheFile) {
  const std::string nan = write("nan.yaml", "rows: 6\ncols: 1\ndata: [0.1, .nan, 0, 0, 0, 0]\n");
  std::string e = errorOf([&] { calib::loadVispPoseYaml(nan); });
  EXPECT_NE(e.find(nan), std::string::npos) << e;
  EXPECT_NE(e.find("values must be finite"), std::string::npos) << e;
  const std::string scalar = write("scalar.yaml", "42\n");
  e = errorOf([&] { calib::loadVispPoseYaml(scalar); });
  EXPECT_NE(e.find(scalar), std::string::npos) << e;
  EXPECT_NE(e.find("vpPoseVector"), std::string::npos) << e;
  const std::string dup =
      write("dup.yaml", "rows: 6\ncols: 1\ndata: [0, 0, 0, 0, 0, 0]\ndata: [1, 1, 1, 0, 0, 0]\n");
  e = errorOf([&] { calib::loadVispPoseYaml(dup); });
  EXPECT_NE(e.find("data: duplicate key"), std::string::npos) << e;
  // A good one still loads.
  const Eigen::Isometry3d T =
      calib::loadVispPoseYaml(write("good.yaml", "rows: 6\ncols: 1\ndata: [1, 2, 3, 0, 0, 0]\n"));
  EXPECT_NEAR(T.translation().y(), 2.0, 1e-12);
}

TEST(CalibrationFiles, HeadYamlErrorsNameTheFile) {
  const std::string head = shipped("calib/b21/head.yaml");
  ASSERT_FALSE(head.empty());
  EXPECT_NO_THROW(loadHeadYaml(write("head.yaml", head)));
  const std::string dup = write("head_dup.yaml", head + "\nbaseline: 0.5\n");
  std::string e = errorOf([&] { loadHeadYaml(dup); });
  EXPECT_NE(e.find(dup), std::string::npos) << e;
  EXPECT_NE(e.find("baseline: duplicate key"), std::string::npos) << e;
  const std::string list = write("head_list.yaml", "- 1\n- 2\n");
  e = errorOf([&] { loadHeadYaml(list); });
  EXPECT_NE(e.find(list), std::string::npos) << e;
}

TEST(CalibrationFiles, CameraInfoDuplicatesNonFiniteAndEquidistant) {
  const std::string left = shipped("calib/b21/left.yaml");
  ASSERT_FALSE(left.empty());
  EXPECT_NO_THROW(calib::loadIntrinsics(write("left.yaml", left)));
  const std::string dup = write("dup.yaml", left + "image_width: 320\n");
  std::string e = errorOf([&] { loadCameraInfoYaml(dup); });
  EXPECT_NE(e.find("image_width: duplicate key"), std::string::npos) << e;
  std::string nan_text = left;
  nan_text.replace(nan_text.find("[420, 0, 319.5"), 4, "[.nan");
  const std::string nan = write("nan.yaml", nan_text);
  e = errorOf([&] { loadCameraInfoYaml(nan); });
  EXPECT_NE(e.find(nan), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
  std::string equi = left;
  equi.replace(equi.find("plumb_bob"), 9, "equidistant");
  equi.replace(equi.find("cols: 5\n  data: [0, 0, 0, 0, 0]"), 31,
               "cols: 4\n  data: [0.1, 0, 0, 0]");
  const std::string ep = write("equidistant.yaml", equi);
  e = errorOf([&] { calib::loadIntrinsics(ep); });
  EXPECT_NE(e.find(ep), std::string::npos) << e;
  EXPECT_NE(e.find("distortion_model 'equidistant' is not supported"), std::string::npos) << e;
}

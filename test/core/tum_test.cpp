// TUM trajectory files: write, read back, the same poses; malformed input refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "edgeloc/core/tum.h"

using namespace edgeloc;

TEST(Tum, RoundTripKeepsStampsAndPoses) {
  Trajectory2 traj;
  for (int i = 0; i < 50; ++i) {
    const double t = 1700000000.0 + 0.1 * i + 1e-9 * i;  // ROS-sized stamps, nanoseconds
    traj.push_back({t, Pose2(0.37 * i - 3.0, -0.011 * i * i, std::remainder(0.2 * i, 2 * M_PI))});
  }
  const std::string path = ::testing::TempDir() + "tum_roundtrip.tum";
  writeTum(path, traj, "estimate (map -> base_link)");
  const Trajectory2 back = readTum(path);
  ASSERT_EQ(back.size(), traj.size());
  for (std::size_t i = 0; i < traj.size(); ++i) {
    EXPECT_NEAR(back[i].t, traj[i].t, 2e-9) << i;
    EXPECT_NEAR(back[i].pose.x, traj[i].pose.x, 1e-9) << i;
    EXPECT_NEAR(back[i].pose.y, traj[i].pose.y, 1e-9) << i;
    EXPECT_NEAR(std::remainder(back[i].pose.theta - traj[i].pose.theta, 2 * M_PI), 0.0, 1e-11) << i;
  }
  std::remove(path.c_str());
}

TEST(Tum, LinesAreEightNumbersWithAUnitQuaternionAboutZ) {
  const std::string text = tumText({{12.5, Pose2(1.0, 2.0, M_PI / 2)}}, "c");
  EXPECT_EQ(text,
            "# c\n# timestamp tx ty tz qx qy qz qw\n"
            "12.500000000 1.000000000 2.000000000 0 0 0 0.707106781187 0.707106781187\n");
}

TEST(Tum, ReadsOtherWritersAndRefusesMalformedLines) {
  // Another writer's file: blank lines, comments, exponent notation, a full-3D pose.
  const Trajectory2 t = parseTum("\n# comment\n1e0 1 2 3 0 0 0 1\n  2.0 0 0 0 0 0 1 0\n");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0].t, 1.0);
  EXPECT_DOUBLE_EQ(t[0].pose.y, 2.0);
  EXPECT_NEAR(std::abs(t[1].pose.theta), M_PI, 1e-12);
  EXPECT_THROW(parseTum("1 2 3 4 5 6 7\n"), std::invalid_argument);      // 7 numbers
  EXPECT_THROW(parseTum("1 2 3 4 0 0 0 1 9\n"), std::invalid_argument);  // 9 numbers
  EXPECT_THROW(parseTum("1 2 x 4 0 0 0 1\n"), std::invalid_argument);    // not a number
  EXPECT_THROW(parseTum("1 2 3 4 0 0 0 2\n"), std::invalid_argument);    // not unit
  EXPECT_THROW(parseTum("1 nan 3 4 0 0 0 1\n"), std::invalid_argument);  // non-finite
  EXPECT_THROW(tumText({{0.0, Pose2(NAN, 0, 0)}}), std::invalid_argument);
  EXPECT_THROW(readTum("/nonexistent/dir/x.tum"), std::runtime_error);
  EXPECT_THROW(writeTum("/nonexistent/dir/x.tum", {}), std::runtime_error);
}

// camera_info round trip and the stereo input checks at the seam.
#include <gtest/gtest.h>

#include <sensor_msgs/image_encodings.h>

#include <limits>

#include "edgeloc/core/geometry.h"
#include "edgeloc/ros/image_input.h"

using namespace edgeloc;

namespace {
CameraInfo rectified(double tx) {
  CameraInfo c;
  c.width = 64;
  c.height = 48;
  c.K << 42, 0, 31.5, 0, 42, 23.5, 0, 0, 1;
  c.D = {0, 0, 0, 0, 0};
  c.P << 42, 0, 31.5, tx, 0, 42, 23.5, 0, 0, 0, 1, 0;
  return c;
}
sensor_msgs::ImagePtr image(int w, int h, const std::string& enc, int channels) {
  sensor_msgs::ImagePtr m(new sensor_msgs::Image);
  m->width = w;
  m->height = h;
  m->encoding = enc;
  m->step = w * channels;
  m->data.assign(m->step * h, 100);
  m->header.stamp = ros::Time(1700000000.5);
  return m;
}
sensor_msgs::CameraInfoPtr info(const CameraInfo& c) {
  return sensor_msgs::CameraInfoPtr(new sensor_msgs::CameraInfo(ros_conv::toMsg(c)));
}
}  // namespace

TEST(ImageInput, CameraInfoRoundTrip) {
  CameraInfo c = rectified(-8.4);
  c.D = {0.1, -0.2, 0.001, 0.002, 0.05};
  c.R = rotationRPY(0.01, 0.02, 0.03);
  const CameraInfo b = ros_conv::fromMsg(ros_conv::toMsg(c));
  EXPECT_EQ(b.width, c.width);
  EXPECT_EQ(b.height, c.height);
  EXPECT_EQ(b.D, c.D);
  EXPECT_TRUE(b.K.isApprox(c.K));
  EXPECT_TRUE(b.R.isApprox(c.R));
  EXPECT_TRUE(b.P.isApprox(c.P));
}

TEST(ImageInput, GoodPairGivesStereoModel) {
  StereoInput in;
  const std::string err = prepareStereoInput(image(64, 48, "mono8", 1), info(rectified(0)),
                                             image(64, 48, "bgr8", 3), info(rectified(-8.4)), &in);
  ASSERT_EQ(err, "");
  EXPECT_NEAR(in.stereo.baseline, 0.2, 1e-12);
  EXPECT_EQ(in.left.type(), CV_8UC1);
  EXPECT_EQ(in.right.type(), CV_8UC1);
  EXPECT_EQ(in.right.at<uint8_t>(3, 3), 100);
  EXPECT_DOUBLE_EQ(in.stamp, 1700000000.5);
}

TEST(ImageInput, BadInputsAreNamed) {
  StereoInput in;
  CameraInfo unc = rectified(-8.4);
  unc.K.setZero();
  EXPECT_NE(prepareStereoInput(image(64, 48, "mono8", 1), info(rectified(0)),
                               image(64, 48, "mono8", 1), info(unc), &in)
                .find("right camera_info is uncalibrated"),
            std::string::npos);
  EXPECT_NE(prepareStereoInput(image(32, 48, "mono8", 1), info(rectified(0)),
                               image(64, 48, "mono8", 1), info(rectified(-8.4)), &in)
                .find("left image is 32x48 but its camera_info says 64x48"),
            std::string::npos);
  EXPECT_NE(prepareStereoInput(image(64, 48, "bayer_rggb8", 1), info(rectified(0)),
                               image(64, 48, "mono8", 1), info(rectified(-8.4)), &in)
                .find("debayer"),
            std::string::npos);
  EXPECT_NE(prepareStereoInput(image(64, 48, "mono8", 1), info(rectified(0)),
                               image(64, 48, "mono8", 1), info(rectified(0)), &in)
                .find("baseline"),
            std::string::npos);
}

// 8UC1 was listed as accepted and always failed (cv_bridge refuses to convert it to mono8).
TEST(ImageInput, Encoding8UC1IsAccepted) {
  cv::Mat out;
  std::string err;
  ASSERT_TRUE(ros_conv::toMono8(image(64, 48, "8UC1", 1), &out, &err)) << err;
  EXPECT_EQ(out.type(), CV_8UC1);
  EXPECT_EQ(out.cols, 64);
  StereoInput in;
  EXPECT_EQ(prepareStereoInput(image(64, 48, "8UC1", 1), info(rectified(0)),
                               image(64, 48, "8UC1", 1), info(rectified(-8.4)), &in),
            "");
}

// cv_bridge wraps the buffer as it is: a message whose data is shorter than step * height was
// read past its end.
TEST(ImageInput, ShortOrEmptyImageDataIsRefused) {
  cv::Mat out;
  std::string err;
  auto shortimg = image(64, 48, "mono8", 1);
  shortimg->data.resize(100);
  EXPECT_FALSE(ros_conv::toMono8(shortimg, &out, &err));
  EXPECT_NE(err.find("do not match its size"), std::string::npos) << err;
  auto badstep = image(64, 48, "bgr8", 3);
  badstep->step = 64;  // less than 64 * 3
  EXPECT_FALSE(ros_conv::toMono8(badstep, &out, &err));
  EXPECT_NE(err.find("step"), std::string::npos) << err;
  auto empty = image(0, 0, "mono8", 1);
  EXPECT_FALSE(ros_conv::toMono8(empty, &out, &err));
  EXPECT_NE(err.find("empty image"), std::string::npos) << err;
}

TEST(ImageInput, NonFiniteCameraInfoIsRefused) {
  StereoInput in;
  CameraInfo l = rectified(0);
  l.K(0, 2) = std::numeric_limits<double>::quiet_NaN();
  const std::string m = prepareStereoInput(image(64, 48, "mono8", 1), info(l),
                                           image(64, 48, "mono8", 1), info(rectified(-8.4)), &in);
  EXPECT_NE(m.find("non-finite"), std::string::npos) << m;
  CameraInfo r = rectified(-std::numeric_limits<double>::infinity());
  const std::string m2 = prepareStereoInput(image(64, 48, "mono8", 1), info(rectified(0)),
                                            image(64, 48, "mono8", 1), info(r), &in);
  EXPECT_NE(m2.find("right camera_info has non-finite"), std::string::npos) << m2;
}

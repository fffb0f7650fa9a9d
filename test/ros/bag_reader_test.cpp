// The offline tools' bag reader: every error names the file, a cut-short bag says
// `rosbag reindex`, an empty bag says so, a message of another type is counted and never
// instantiated as the wanted one, and a missing topic lists what was expected and found.
#include <gtest/gtest.h>
#include <unistd.h>

#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "edgeloc/core/cli_args.h"
#include "edgeloc/ros/bag_reader.h"

using namespace edgeloc;
namespace fs = std::filesystem;

namespace {

std::string tmpDir() {
  static std::string d;
  if (d.empty()) {
    char tmpl[] = "/tmp/edgeloc_bag_reader_XXXXXX";
    d = ::mkdtemp(tmpl);
  }
  return d;
}

std::string writeBag(const std::string& name, int images, bool compressed_too) {
  const std::string path = tmpDir() + "/" + name;
  rosbag::Bag b(path, rosbag::bagmode::Write);
  for (int i = 0; i < images; ++i) {
    sensor_msgs::Image im;
    im.header.stamp = ros::Time(100 + i);
    im.width = im.height = 2;
    im.encoding = "mono8";
    im.step = 2;
    im.data.assign(4, 7);
    b.write("/cam/image_raw", im.header.stamp, im);
    geometry_msgs::PoseStamped p;
    p.header.stamp = im.header.stamp;
    p.pose.orientation.w = 1;
    b.write("/truth", p.header.stamp, p);
  }
  if (compressed_too) {
    sensor_msgs::CompressedImage c;
    c.header.stamp = ros::Time(200);
    c.format = "png";
    b.write("/other/image_raw", c.header.stamp, c);
  }
  b.close();
  return path;
}

template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const BagReadError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(BagReader, ReadsTopicsCountsAndTimes) {
  BagReader r(writeBag("good.bag", 5, true));
  EXPECT_EQ(r.messages(), 11u);
  EXPECT_EQ(r.count("/cam/image_raw", "sensor_msgs/Image"), 5u);
  EXPECT_EQ(r.count("/other/image_raw", "sensor_msgs/Image"), 0u);
  EXPECT_NEAR(r.duration(), 100.0, 1e-9);
  EXPECT_EQ(r.checkTopics({{"/cam/image_raw", "sensor_msgs/Image"}}), "");
  std::size_t n = 0;
  r.forEach({"/cam/image_raw"}, [&](const rosbag::MessageInstance& m) {
    ASSERT_TRUE(r.as<sensor_msgs::Image>(m));
    ++n;
  });
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(r.wrongTypeCount(), 0u);
}

TEST(BagReader, WrongTypeIsCountedNeverInstantiated) {
  BagReader r(writeBag("types.bag", 2, true));
  const std::string problem = r.checkTopics({{"/other/image_raw", "sensor_msgs/Image"}});
  EXPECT_NE(problem.find("wrong message type"), std::string::npos) << problem;
  EXPECT_NE(problem.find("sensor_msgs/CompressedImage"), std::string::npos) << problem;
  EXPECT_NE(problem.find("types.bag"), std::string::npos) << problem;
  r.forEach({"/other/image_raw"},
            [&](const rosbag::MessageInstance& m) { EXPECT_FALSE(r.as<sensor_msgs::Image>(m)); });
  EXPECT_EQ(r.wrongTypeCount(), 1u);
  ASSERT_EQ(r.typeProblems().size(), 1u);
  EXPECT_NE(r.typeProblems()[0].find("/other/image_raw is sensor_msgs/CompressedImage, expected "
                                     "sensor_msgs/Image"),
            std::string::npos)
      << r.typeProblems()[0];
}

TEST(BagReader, MissingTopicListsExpectedAndFound) {
  BagReader r(writeBag("topics.bag", 1, false));
  const std::string p = r.checkTopics({{"/stereo/left/image_raw", "sensor_msgs/Image"}});
  EXPECT_NE(p.find("missing topic /stereo/left/image_raw"), std::string::npos) << p;
  EXPECT_NE(p.find("expected: /stereo/left/image_raw (sensor_msgs/Image)"), std::string::npos) << p;
  EXPECT_NE(p.find("/cam/image_raw (sensor_msgs/Image, 1 messages)"), std::string::npos) << p;
}

TEST(BagReader, BadFilesAreNamed) {
  const std::string d = tmpDir();
  EXPECT_NE(errorOf([&] { BagReader r(d + "/none.bag"); }).find("none.bag: no such file"),
            std::string::npos);
  std::ofstream(d + "/zero.bag").close();
  EXPECT_NE(errorOf([&] { BagReader r(d + "/zero.bag"); }).find("zero.bag: empty file"),
            std::string::npos);
  std::ofstream(d + "/text.bag") << "hello\n";
  EXPECT_NE(errorOf([&] { BagReader r(d + "/text.bag"); }).find("text.bag: not a ROS bag"),
            std::string::npos);
  // Empty bag: "Duration is out of dual 32-bit range" before.
  writeBag("empty.bag", 0, false);
  const std::string e = errorOf([&] { BagReader r(d + "/empty.bag"); });
  EXPECT_NE(e.find("empty.bag: the bag holds no messages"), std::string::npos) << e;
  BagReader allowed(d + "/empty.bag", true);
  EXPECT_TRUE(allowed.empty());
  EXPECT_EQ(allowed.duration(), 0.0);
  // Cut short: the file named and `rosbag reindex` suggested.
  const std::string good = writeBag("long.bag", 50, false);
  const auto size = fs::file_size(good);
  fs::copy_file(good, d + "/cut.bag", fs::copy_options::overwrite_existing);
  fs::resize_file(d + "/cut.bag", size / 2);
  const std::string c = errorOf([&] {
    BagReader r(d + "/cut.bag");
    r.forEach({"/cam/image_raw"},
              [&](const rosbag::MessageInstance& m) { r.as<sensor_msgs::Image>(m); });
  });
  EXPECT_NE(c.find("cut.bag"), std::string::npos) << c;
  EXPECT_NE(c.find("rosbag reindex"), std::string::npos) << c;
}

TEST(BagReader, JsonHelpers) {
  EXPECT_EQ(jsonString("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
  EXPECT_EQ(jsonString(std::string("\x01", 1)), "\"\\u0001\"");
}

TEST(CliArgs, NonFiniteAndAbsurdValuesAreRefused) {
  EXPECT_EQ(parseNumber("--x", "1.5"), 1.5);
  for (const char* v : {"nan", "inf", "-inf", "1e999", "1.5x", "", "NaN"})
    EXPECT_THROW(parseNumber("--x", v), std::invalid_argument) << v;
  EXPECT_EQ(parseCount("--n", "12"), 12);
  for (const char* v : {"-1", "1.5", "1e20", "nan"})
    EXPECT_THROW(parseCount("--n", v), std::invalid_argument) << v;
  EXPECT_EQ(parseNumbers("--initial", "1,2,0.5", 3, "X,Y,YAW"), (std::vector<double>{1, 2, 0.5}));
  for (const char* v : {"nan,nan,nan", "1,2", "1,2,3,4", "a,b,c", "1,,2", "inf,0,0"}) {
    try {
      parseNumbers("--initial", v, 3, "X,Y,YAW");
      ADD_FAILURE() << v << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--initial expects X,Y,YAW"), std::string::npos);
    }
  }
}

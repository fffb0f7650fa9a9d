// check_poses: every estimated pose of a result bag against ground truth and against its own
// covariance, with the same core PoseChecker the rostests' pose_checker_node uses (one checker
// for the nodelet stack and the offline runner).
//
//   rosrun edgeloc check_poses --bag result.bag [--max-position-error 0.10]
//       [--max-heading-error 0.035] [--sigma-factor 3] [--settle-time S] [--excuse-start S
//       --excuse-duration S] [--min-poses N] [--xml FILE]
//
// Exit 0 when every checked pose passes, 1 when one fails or the bag lacks the topics, 2 on bad
// arguments. --xml writes a JUnit result (for catkin's run_tests).
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "edgeloc/core/pose_check.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/tools/cli.h"

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_check_poses {

namespace {

const char* const kUsage =
    "usage: check_poses --bag RESULT.bag [--truth-topic T] [--estimate-topic T]\n"
    "       [--max-position-error M] [--max-heading-error RAD] [--sigma-factor K]\n"
    "       [--settle-time S] [--excuse-start S --excuse-duration S] [--min-poses N]\n"
    "       [--name NAME] [--xml FILE]\n"
    "Checks every geometry_msgs/PoseWithCovarianceStamped on the estimate topic\n"
    "(default /edgeloc/pose) against the PoseStamped ground truth (default\n"
    "/ground_truth/pose): position and heading error bounds and K sigma of its own\n"
    "covariance. Excused: [excuse_start, +duration) s after the first truth sample.\n";

std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

}  // namespace

int run(int argc, char** argv) {
  std::string bag_path, xml, name = "check_poses";
  std::string truth_topic = "/ground_truth/pose", est_topic = "/edgeloc/pose";
  edgeloc::PoseCheckOptions o;
  edgeloc::cli::Parser p("check_poses", kUsage);
  p.value("--bag", &bag_path)
      .value("--truth-topic", &truth_topic)
      .value("--estimate-topic", &est_topic)
      .number("--max-position-error", &o.max_position_error)
      .number("--max-heading-error", &o.max_heading_error)
      .number("--sigma-factor", &o.sigma_factor)
      .number("--settle-time", &o.settle_time)
      .number("--excuse-start", &o.excuse_start)
      .number("--excuse-duration", &o.excuse_duration)
      .count("--min-poses", &o.min_poses, 0, 1e9)
      .value("--name", &name)
      .value("--xml", &xml);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (bag_path.empty()) throw std::invalid_argument("--bag is required");
    o.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }

  edgeloc::PoseChecker checker(o);
  unsigned truths = 0, poses = 0, bad_msgs = 0;
  std::vector<std::string> bad_notes;
  std::string read_error;
  std::vector<std::string> type_notes;
  // A message's quaternion must be finite and of unit length, or the heading is meaningless.
  auto quaternionProblem = [](const geometry_msgs::Quaternion& q) -> std::string {
    const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (!std::isfinite(n)) return "non-finite orientation";
    if (std::abs(n - 1.0) > 1e-3)
      return "orientation quaternion not unit (norm " + std::to_string(n) + ")";
    return "";
  };
  try {
    edgeloc::BagReader bag(bag_path);
    const std::vector<edgeloc::ExpectedTopic> expected = {
        {truth_topic, "geometry_msgs/PoseStamped"},
        {est_topic, "geometry_msgs/PoseWithCovarianceStamped"}};
    if (!bag.topic(truth_topic) && !bag.topic(est_topic))
      throw edgeloc::BagReadError(bag_path + ": neither " + truth_topic + " nor " + est_topic +
                                  " (" + bag.topicReport(expected) + ")");
    bag.forEach({truth_topic, est_topic}, [&](const rosbag::MessageInstance& m) {
      if (m.getTopic() == truth_topic) {
        if (auto p = bag.as<geometry_msgs::PoseStamped>(m)) {
          const std::string q = quaternionProblem(p->pose.orientation);
          checker.addTruth(
              p->header.stamp.toSec(),
              q.empty() ? edgeloc::ros_conv::pose2FromPose(p->pose)
                        : edgeloc::Pose2(p->pose.position.x, p->pose.position.y, std::nan("")));
          ++truths;
        }
      } else if (auto p = bag.as<geometry_msgs::PoseWithCovarianceStamped>(m)) {
        const std::string q = quaternionProblem(p->pose.pose.orientation);
        if (!q.empty()) {
          ++bad_msgs;
          if (bad_notes.size() < 5)
            bad_notes.push_back("t=" + std::to_string(p->header.stamp.toSec()) +
                                ": invalid estimate: " + q);
          ++poses;
          return;
        }
        checker.addEstimate(p->header.stamp.toSec(), edgeloc::ros_conv::pose2FromPose(p->pose.pose),
                            edgeloc::ros_conv::planarCovariance(p->pose));
        ++poses;
      }
    });
    type_notes = bag.typeProblems();
    for (const auto& t : type_notes) std::fprintf(stderr, "check_poses: %s\n", t.c_str());
    if (truths == 0 || poses == 0) {
      read_error = bag_path + ": no " +
                   (truths == 0 ? "geometry_msgs/PoseStamped on " + truth_topic
                                : "geometry_msgs/PoseWithCovarianceStamped on " + est_topic) +
                   " (" + bag.topicReport(expected) + ")";
    }
  } catch (const std::exception& e) {
    read_error = e.what();
  }
  std::string failure;
  edgeloc::PoseCheckResult r;
  if (!read_error.empty()) {
    failure = read_error;
  } else {
    r = checker.check();
    r.invalid_estimates += bad_msgs;
    std::printf(
        "check_poses: %u truth, %u poses, %u checked, %u excused, mean %.3f m, max %.3f m, max "
        "heading %.2f deg, failures: position %u heading %u covariance %u invalid %u (truth %u)\n",
        truths, poses, r.checked, r.excused, r.mean_position_error, r.max_position_error,
        edgeloc::rad2deg(r.max_heading_error), r.position_failures, r.heading_failures,
        r.covariance_failures, r.invalid_estimates, r.invalid_truth);
    if (!r.ok(o)) {
      failure = r.checked < o.min_poses ? "only " + std::to_string(r.checked) +
                                              " poses checked, need " + std::to_string(o.min_poses)
                                        : "";
      if (r.invalid_estimates > 0)
        failure += std::string(failure.empty() ? "" : "\n") + std::to_string(r.invalid_estimates) +
                   " invalid estimate(s) (non-finite values or a covariance that is not "
                   "positive definite) in " +
                   bag_path;
      for (const auto& s : bad_notes) failure += (failure.empty() ? "" : "\n") + s;
      for (const auto& s : r.messages) failure += (failure.empty() ? "" : "\n") + s;
    }
  }
  if (!failure.empty()) std::fprintf(stderr, "check_poses: FAILED\n%s\n", failure.c_str());
  if (!xml.empty()) {
    std::ofstream f(xml);
    f << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<testsuite name=\"" << xmlEscape(name) << "\" tests=\"1\" failures=\""
      << (failure.empty() ? 0 : 1) << "\" errors=\"0\">\n"
      << "  <testcase classname=\"check_poses\" name=\"" << xmlEscape(name) << "\">\n";
    if (!failure.empty()) f << "    <failure message=\"" << xmlEscape(failure) << "\"/>\n";
    f << "  </testcase>\n</testsuite>\n";
    if (!f) {
      std::fprintf(stderr, "check_poses: cannot write %s\n", xml.c_str());
      return 1;
    }
  }
  return failure.empty() ? 0 : 1;
}

}  // namespace edgeloc_tool_check_poses

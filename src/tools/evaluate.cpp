// evaluate: compares an estimated trajectory with ground truth, odometry beside it (thesis
// Table 4), from a bag or from CSV files (t,x,y,theta).
//   rosrun edgeloc evaluate --bag run.bag [--json] [--csv-out rows.csv] [--odometry] [--per-cycle]
//   rosrun edgeloc evaluate --truth-csv truth.csv --odom-csv odom.csv --estimate-csv est.csv
//   rosrun edgeloc evaluate --bag run.bag --tum-out run   (run_estimate.tum, run_truth.tum, ...)
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "edgeloc/core/cli_args.h"
#include "edgeloc/core/evaluation.h"
#include "edgeloc/core/tum.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/tools/cli.h"

using edgeloc::EvaluationOptions;
using edgeloc::Pose2;
using edgeloc::Trajectory2;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_evaluate {

namespace {

const char* const kUsage =
    "Usage: evaluate (--bag FILE | --truth-csv FILE [--odom-csv FILE] [--estimate-csv FILE])\n"
    "                [--odometry] [--json] [--csv-out FILE] [--tum-out PREFIX] [options]\n"
    "Compares the estimated trajectory (map -> base_link) with ground truth and prints the\n"
    "thesis' Table 4: odometry error (aligned to the truth at the start) and localized error\n"
    "every 2 m of travel, then mean / RMS / max errors, time to the first good fix and lost\n"
    "cycles.\n"
    "Input:\n"
    "  --bag FILE             rosbag with the topics below\n"
    "  --truth-topic T        geometry_msgs/PoseStamped (default /ground_truth/pose)\n"
    "  --odom-topic T         nav_msgs/Odometry (default /b21/odom)\n"
    "  --estimate-topic T     geometry_msgs/PoseWithCovarianceStamped (default /edgeloc/pose)\n"
    "                         (each topic may also be PoseStamped, PoseWithCovarianceStamped "
    "or\n"
    "                         Odometry; the header stamp is the time)\n"
    "  --truth-csv FILE       CSV t,x,y,theta [s, m, m, rad] (a header line is skipped)\n"
    "  --odom-csv FILE        CSV of odometry (odom -> base_link)\n"
    "  --estimate-csv FILE    CSV of estimates (map -> base_link)\n"
    "Output:\n"
    "  --odometry             score the odometry alone (as the estimate)\n"
    "  --json                 print one JSON object with the summary instead of the table\n"
    "  --per-cycle            print every localization cycle, not one row every 2 m\n"
    "  --csv-out FILE         write the per-cycle rows (for scripts/plot_evaluation.py)\n"
    "  --tum-out PREFIX       write TUM trajectories of the compared cycles (for evo,\n"
    "                         docs/trajectories.md): PREFIX_estimate.tum, PREFIX_truth.tum\n"
    "                         (the truth interpolated at each estimate's stamp, as compared)\n"
    "                         and, with odometry, PREFIX_odometry.tum (aligned at the start)\n"
    "Options:\n"
    "  --good-fix M           good-fix threshold [m] (default 0.3)\n"
    "  --lost M               lost-cycle threshold [m] (default 0.3)\n"
    "  --spacing M            table row spacing [m of travel] (default 2)\n"
    "  --max-gap S            longest truth gap to interpolate over [s] (default 1)\n"
    "  --region X0,Y0,X1,Y1   also report the cycles whose true position is in this box of\n"
    "                         the map [m] (a plain stretch): their lateral error (across the\n"
    "                         true heading) and position error\n"
    "  -h, --help             this text\n";

Trajectory2 readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (expected CSV t,x,y,theta)");
  Trajectory2 out;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    double v[4];
    int n = 0;
    bool numeric = true;
    while (n < 4 && std::getline(ss, cell, ',')) {
      try {
        std::size_t used = 0;
        v[n] = std::stod(cell, &used);
        if (cell.find_first_not_of(" \t\r", used) != std::string::npos)
          throw std::invalid_argument("trailing characters");
      } catch (const std::exception&) {
        numeric = false;
        break;
      }
      ++n;
    }
    if (!numeric && out.empty() && lineno == 1) continue;  // header line
    if (!numeric || n < 4)
      throw std::runtime_error(path + ":" + std::to_string(lineno) +
                               ": expected 4 numbers t,x,y,theta, got '" + line + "'");
    out.push_back({v[0], Pose2(v[1], v[2], v[3])});
  }
  return out;
}

// A non-unit or non-finite quaternion has no heading: the pose is made invalid (NaN heading).
edgeloc::Pose2 checkedPose(const geometry_msgs::Pose& p) {
  const auto& q = p.orientation;
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3)
    return edgeloc::Pose2(p.position.x, p.position.y, std::nan(""));
  return edgeloc::ros_conv::pose2FromPose(p);
}

bool poseOf(const rosbag::MessageInstance& m, edgeloc::StampedPose2* out) {
  if (auto p = m.instantiate<geometry_msgs::PoseStamped>()) {
    *out = {p->header.stamp.toSec(), checkedPose(p->pose)};
    return true;
  }
  if (auto p = m.instantiate<geometry_msgs::PoseWithCovarianceStamped>()) {
    *out = {p->header.stamp.toSec(), checkedPose(p->pose.pose)};
    out->has_covariance = true;
    out->covariance = edgeloc::ros_conv::planarCovariance(p->pose);
    return true;
  }
  if (auto p = m.instantiate<nav_msgs::Odometry>()) {
    *out = {p->header.stamp.toSec(), checkedPose(p->pose.pose)};
    return true;
  }
  return false;
}

}  // namespace

int run(int argc, char** argv) {
  std::string bag_path, truth_csv, odom_csv, est_csv, csv_out, tum_out;
  std::string truth_topic = "/ground_truth/pose", odom_topic = "/b21/odom",
              est_topic = "/edgeloc/pose";
  bool odometry_only = false, json = false, per_cycle = false;
  EvaluationOptions opts;
  edgeloc::cli::Parser p("evaluate", kUsage);
  p.flag("--odometry", &odometry_only)
      .json(&json)
      .flag("--per-cycle", &per_cycle)
      .value("--bag", &bag_path)
      .value("--truth-topic", &truth_topic)
      .value("--odom-topic", &odom_topic)
      .value("--estimate-topic", &est_topic)
      .value("--truth-csv", &truth_csv)
      .value("--odom-csv", &odom_csv)
      .value("--estimate-csv", &est_csv)
      .value("--csv-out", &csv_out)
      .value("--tum-out", &tum_out)
      .number("--good-fix", &opts.good_fix_threshold)
      .number("--lost", &opts.lost_threshold)
      .number("--spacing", &opts.table_spacing)
      .number("--max-gap", &opts.max_interpolation_gap)
      .value("--region", [&opts](const std::string& v) {
        opts.region = edgeloc::parseNumbers("--region", v, 4, "X0,Y0,X1,Y1");
      });
  try {
    if (!p.parse(argc, argv)) return 0;
    if (bag_path.empty() == truth_csv.empty())
      throw std::invalid_argument("give either --bag or --truth-csv");
    opts.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  edgeloc::cli::JsonStdout jout(json);
  p.setJsonStdout(&jout);
  auto fail = [&](int code, const std::string& msg) { return p.error(code, msg); };

  try {
    Trajectory2 truth, odom, est;
    std::string source;
    if (!bag_path.empty()) {
      edgeloc::BagReader bag(bag_path);
      const std::vector<edgeloc::ExpectedTopic> expected = {
          {truth_topic, "geometry_msgs/PoseStamped"},
          {odom_topic, "nav_msgs/Odometry"},
          {est_topic, "geometry_msgs/PoseWithCovarianceStamped"}};
      std::map<std::string, std::size_t> unusable;
      bag.forEach({truth_topic, odom_topic, est_topic}, [&](const rosbag::MessageInstance& m) {
        edgeloc::StampedPose2 s;
        bool ok = false;
        try {
          ok = poseOf(m, &s);
        } catch (const std::exception& e) {
          throw edgeloc::BagReadError(
              bag.readError("message on " + m.getTopic() + " cannot be read: " + e.what()));
        }
        if (!ok) {
          ++unusable[m.getTopic() + " (" + m.getDataType() + ")"];
          return;
        }
        if (m.getTopic() == truth_topic) truth.push_back(s);
        if (m.getTopic() == odom_topic) odom.push_back(s);
        if (m.getTopic() == est_topic) est.push_back(s);
      });
      for (const auto& [topic, n] : unusable)
        std::cerr << "evaluate: skipped " << n << " messages of unsupported type on " << topic
                  << "\n";
      if (truth.size() < 2)
        throw std::runtime_error(bag_path + ": " + std::to_string(truth.size()) +
                                 " ground truth poses (need 2 or more; check --truth-topic; " +
                                 bag.topicReport(expected) + ")");
      if (est.empty() && !odometry_only)
        throw std::runtime_error(bag_path +
                                 ": no estimates (check --estimate-topic, or use "
                                 "--odometry; " +
                                 bag.topicReport(expected) + ")");
      source = bag_path;
    } else {
      truth = readCsv(truth_csv);
      if (!odom_csv.empty()) odom = readCsv(odom_csv);
      if (!est_csv.empty()) est = readCsv(est_csv);
      source = truth_csv;
    }
    if (truth.size() < 2)
      throw std::runtime_error(source + ": " + std::to_string(truth.size()) +
                               " ground truth poses (need 2 or more; check --truth-topic " +
                               truth_topic + ")");
    if (odometry_only) {
      if (odom.empty())
        throw std::runtime_error(source + ": --odometry but no odometry (check --odom-topic " +
                                 odom_topic + " / --odom-csv)");
      try {
        est = edgeloc::alignOdometry(edgeloc::sortedTrajectory(truth, "truth"),
                                     edgeloc::sortedTrajectory(odom, "odometry"),
                                     opts.max_interpolation_gap);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(source + ": " + e.what());
      }
    }
    if (est.empty())
      throw std::runtime_error(source + ": no estimates (check --estimate-topic " + est_topic +
                               " / --estimate-csv, or use --odometry)");
    edgeloc::EvaluationResult r;
    try {
      r = edgeloc::evaluateTrajectory(truth, odom, est, opts);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(source + ": " + e.what());
    }
    if (r.summary.cycles == 0)
      throw std::runtime_error(source + ": no estimate falls within the ground truth's time span");
    if (!csv_out.empty()) {
      std::ofstream out(csv_out);
      if (!out) throw std::runtime_error(csv_out + ": cannot write");
      out << edgeloc::evaluationCsv(r);
    }
    if (!tum_out.empty()) {
      // The cycles evaluate compared, so that evo_ape on these files gives its figures.
      Trajectory2 t_est, t_truth, t_odom;
      for (const auto& row : r.rows) {
        t_est.push_back({row.t, row.estimate});
        t_truth.push_back({row.t, row.truth});
        if (row.has_odometry) t_odom.push_back({row.t, row.odometry});
      }
      edgeloc::writeTum(
          tum_out + "_estimate.tum", t_est,
          "edgeloc evaluate: " + std::string(odometry_only ? "odometry" : "estimate") +
              " (map -> base_link) from " + source);
      edgeloc::writeTum(tum_out + "_truth.tum", t_truth,
                        "edgeloc evaluate: ground truth interpolated at the estimates' stamps, "
                        "from " +
                            source);
      std::cerr << "evaluate: wrote " << tum_out << "_estimate.tum and " << tum_out
                << "_truth.tum (" << t_est.size() << " poses)";
      if (!t_odom.empty()) {
        edgeloc::writeTum(
            tum_out + "_odometry.tum", t_odom,
            "edgeloc evaluate: odometry aligned to the truth at the start, from " + source);
        std::cerr << " and " << tum_out << "_odometry.tum";
      }
      std::cerr << "\n";
    }
    // Invalid estimates are named by the file they came from (the estimate or odometry CSV
    // beside a truth CSV; it named the truth CSV).
    const std::string est_source = !bag_path.empty() ? bag_path
                                   : odometry_only   ? odom_csv
                                                     : est_csv;
    std::string invalid;
    if (!r.ok())
      invalid = est_source + ": " + std::to_string(r.summary.invalid_estimates) +
                " invalid estimate(s) (non-finite values or a covariance that is not positive "
                "definite; first: " +
                r.summary.first_invalid + ")";
    if (json) {
      std::string j = edgeloc::evaluationJson(r);
      if (!invalid.empty())
        j = j.substr(0, j.size() - 1) +
            ", \"error\": " + edgeloc::jsonString("evaluate: " + invalid) + "}";
      jout.print(j);
    } else {
      std::cout << (odometry_only ? "odometry alone\n" : "")
                << edgeloc::formatEvaluationTable(r, per_cycle);
    }
    if (!invalid.empty()) {
      std::cerr << "evaluate: FAILED: " << invalid << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return 0;
}

}  // namespace edgeloc_tool_evaluate

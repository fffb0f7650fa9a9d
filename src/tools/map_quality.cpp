// map_quality: a learned map (build_map, or any map.yaml) scored against the world's true edges
// (issue 16 item 3): precision, recall over the true edges the robot could have seen, position
// error of the matches. Thin shell over edgeloc/core/map_quality.h; docs/mapping.md.
//   rosrun edgeloc map_quality --map learned/map.yaml --truth maps/mmw4f/world.yaml
//   rosrun edgeloc map_quality --map learned/map.yaml --truth maps/mmw4f/world.yaml --bag r.bag
#include <geometry_msgs/PoseStamped.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "edgeloc/LocalEdgeMap.h"
#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/evaluation.h"
#include "edgeloc/core/map_quality.h"
#include "edgeloc/core/map_source.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/msg_conversions.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_map_quality {

namespace {

const char* const kLocalMapTopic = "/edgeloc/local_map";
const char* const kTruthTopic = "/ground_truth/pose";
constexpr double kMaxTruthGap = 1.0;      // truth samples farther apart do not interpolate [s]
constexpr double kNearestTruthMax = 0.1;  // outside the truth's span: the nearest within [s]

const char* const kUsage =
    "Usage: map_quality --map LEARNED.yaml --truth TRUTH.yaml [--bag RESULT.bag] [options]\n"
    "Scores the vertical edges of a learned map against the true edges of the world: learned\n"
    "and true edges are matched one to one, greedily by distance, within --gate.\n"
    "  precision  matched / learned edges (a match to a true edge that was not seen counts)\n"
    "  recall     matched seen true edges / seen true edges\n"
    "  error      distance of the matches [m]: median, mean, 90th percentile, largest\n"
    "A true edge is seen when some view of --bag had it inside its field of view, between\n"
    "--min-range and --max-range of the camera, not behind a wall of the truth; without --bag\n"
    "every true edge counts as seen.\n"
    "Options:\n"
    "  --map FILE        the learned map (maps/<site>/map.yaml format), required\n"
    "  --truth FILE      the truth: a world description (maps/<site>/world.yaml) or a map.yaml,\n"
    "                    required\n"
    "  --bag FILE        a result bag of `localize_bag --out` (or any bag with\n"
    "                    /edgeloc/local_map, edgeloc/LocalEdgeMap, and /ground_truth/pose,\n"
    "                    geometry_msgs/PoseStamped in the map frame): the views the robot had,\n"
    "                    each moved into the map frame with the true pose at its stamp\n"
    "  --gate M          match gate [m] (default 0.10)\n"
    "  --min-range M     seen from at least M of the camera [m] (default 1.0; with --bag)\n"
    "  --max-range M     seen from at most M of the camera [m] (default 4.0; with --bag)\n"
    "  --list            also list the false positives and the missed seen true edges (--json\n"
    "                    always lists them; with --list it lists the matches too)\n"
    "  --json            print one JSON object on stdout\n"
    "  -h, --help        this text\n"
    "Exit status: 0 ok, 1 input refused (files, bag topics), 2 bad arguments.\n";

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string percent(double v) { return std::isfinite(v) ? fixed(100.0 * v, 1) + " %" : "n/a"; }

std::string point(const Eigen::Vector2d& p) {
  return "(" + fixed(p.x(), 3) + ", " + fixed(p.y(), 3) + ")";
}

// The views of a result bag's local maps in the map frame, each moved with the truth at its stamp.
struct BagViews {
  std::vector<ViewCone> views;
  std::size_t local_maps = 0;        ///< messages on /edgeloc/local_map
  std::size_t without_view = 0;      ///< ... that carry no valid view
  std::size_t without_truth = 0;     ///< ... with no truth pose at their stamp
  std::size_t truth_poses = 0;       ///< usable messages on /ground_truth/pose
  std::vector<std::string> skipped;  ///< wrong-type or undecodable messages
};

BagViews readViews(const std::string& path) {
  BagReader bag(path);
  const std::vector<ExpectedTopic> expected = {{kLocalMapTopic, "edgeloc/LocalEdgeMap"},
                                               {kTruthTopic, "geometry_msgs/PoseStamped"}};
  const std::string problem = bag.checkTopics(expected);
  if (!problem.empty())
    throw std::runtime_error(problem +
                             "; map_quality needs the local maps' views and the ground truth, as "
                             "a result bag of `localize_bag --out` carries them");
  BagViews out;
  std::vector<LocalMap> maps;
  Trajectory2 truth;
  std::size_t bad_truth = 0;
  bag.forEach({kLocalMapTopic, kTruthTopic}, [&](const rosbag::MessageInstance& m) {
    if (m.getTopic() == kLocalMapTopic) {
      if (auto msg = bag.as<edgeloc::LocalEdgeMap>(m)) maps.push_back(ros_conv::fromMsg(*msg));
      return;
    }
    auto msg = bag.as<geometry_msgs::PoseStamped>(m);
    if (!msg) return;
    const auto& q = msg->pose.orientation;
    const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    StampedPose2 s{msg->header.stamp.toSec(), ros_conv::pose2FromPose(msg->pose)};
    if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3 || !std::isfinite(s.t) ||
        !std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) || !std::isfinite(s.pose.theta)) {
      ++bad_truth;
      return;
    }
    truth.push_back(s);
  });
  out.skipped = bag.typeProblems();
  if (bad_truth)
    out.skipped.push_back(std::to_string(bad_truth) + " message(s) on " + kTruthTopic +
                          " with a non-finite pose or a non-unit quaternion skipped");
  std::stable_sort(truth.begin(), truth.end(),
                   [](const StampedPose2& a, const StampedPose2& b) { return a.t < b.t; });
  truth.erase(std::unique(truth.begin(), truth.end(),
                          [](const StampedPose2& a, const StampedPose2& b) { return a.t == b.t; }),
              truth.end());
  out.truth_poses = truth.size();
  out.local_maps = maps.size();
  if (truth.empty())
    throw std::runtime_error(path + ": no usable ground truth pose on " + kTruthTopic);
  for (const LocalMap& lm : maps) {
    if (lm.views.empty()) {
      ++out.without_view;
      continue;
    }
    Pose2 pose;
    bool ok =
        std::isfinite(lm.stamp) && interpolateTrajectory(truth, lm.stamp, kMaxTruthGap, &pose);
    if (!ok && std::isfinite(lm.stamp)) {  // outside the span (or in a gap): the nearest sample
      const auto it =
          std::min_element(truth.begin(), truth.end(), [&](const auto& a, const auto& b) {
            return std::abs(a.t - lm.stamp) < std::abs(b.t - lm.stamp);
          });
      if (std::abs(it->t - lm.stamp) <= kNearestTruthMax) {
        pose = it->pose;
        ok = true;
      }
    }
    if (!ok) {
      ++out.without_truth;
      continue;
    }
    for (const ViewCone& v : lm.views) out.views.push_back(viewInMap(v, pose));
  }
  if (out.views.empty())
    throw std::runtime_error(
        path + ": no view to score with: " + std::to_string(out.local_maps) + " messages on " +
        kLocalMapTopic + ", " + std::to_string(out.without_view) + " of them without a view, " +
        std::to_string(out.without_truth) + " without a ground truth pose on " + kTruthTopic +
        " within " + fixed(kNearestTruthMax, 1) + " s of their stamp");
  return out;
}

// loadMapSource() with the option named: "--map PATH: what is wrong".
GlobalMap loadMap(const char* option, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(
        std::string(option) + " " + path +
        (std::filesystem::exists(path, ec) ? ": not a file" : ": no such file"));
  try {
    return loadMapSource(path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(option) + " " + e.what());
  }
}

std::string edgeJson(const char* index_key, std::size_t index, const MapEdge& e,
                     const char* nearest_key, long nearest, double distance) {
  calib::Json j;
  j.add(index_key, static_cast<int>(index))
      .add("x", e.p.x())
      .add("y", e.p.y())
      .add("source", e.source)
      .add(nearest_key, static_cast<int>(nearest))
      .add(std::string(nearest_key) + "_distance_m", distance);
  return j.str();
}

}  // namespace

int run(int argc, char** argv) {
  std::string map_path, truth_path, bag_path;
  MapQualityOptions opt;
  bool json = false, list = false;
  cli::Parser p("map_quality", kUsage);
  p.value("--map", &map_path)
      .value("--truth", &truth_path)
      .value("--bag", &bag_path)
      .number("--gate", &opt.match_gate)
      .number("--min-range", &opt.min_range)
      .number("--max-range", &opt.max_range)
      .flag("--list", &list)
      .json(&json);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (map_path.empty()) throw std::invalid_argument("--map LEARNED.yaml is required");
    if (truth_path.empty())
      throw std::invalid_argument("--truth TRUTH.yaml is required (maps/<site>/world.yaml)");
    if (bag_path.empty())
      for (const char* o : {"--min-range", "--max-range"})
        if (p.given(o))
          throw std::invalid_argument(std::string(o) +
                                      " is for --bag (the views); without it every true edge "
                                      "counts as seen");
    if (!(opt.match_gate > 0.0))
      throw std::invalid_argument("--gate must be > 0 [m], got " + p.get("--gate"));
    if (!(opt.min_range >= 0.0))
      throw std::invalid_argument("--min-range must be >= 0 [m], got " + p.get("--min-range"));
    if (!(opt.max_range > opt.min_range))
      throw std::invalid_argument("--max-range (" + fixed(opt.max_range, 2) +
                                  ") must be greater than --min-range (" + fixed(opt.min_range, 2) +
                                  ") [m]");
    opt.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  cli::JsonStdout jout(json);
  p.setJsonStdout(&jout);
  try {
    const GlobalMap learned = loadMap("--map", map_path);
    const GlobalMap truth = loadMap("--truth", truth_path);
    BagViews bv;
    MapQualityReport r;
    if (bag_path.empty()) {
      r = evaluateMapQuality(learned, truth, opt);
    } else {
      bv = readViews(bag_path);
      r = evaluateMapQuality(learned, truth, bv.views, opt);
    }
    for (const std::string& s : bv.skipped)
      std::cerr << "map_quality: " << bag_path << ": " << s << "\n";

    if (json) {
      std::vector<std::string> fps, missed, matches;
      for (const auto& f : r.false_positives)
        fps.push_back(edgeJson("learned", f.learned, learned.edges[f.learned], "nearest_truth",
                               f.nearest_truth, f.nearest_truth_distance));
      for (const auto& m : r.missed)
        missed.push_back(edgeJson("truth", m.truth, truth.edges[m.truth], "nearest_learned",
                                  m.nearest_learned, m.nearest_learned_distance));
      for (const auto& m : r.matches) {
        calib::Json j;
        j.add("learned", static_cast<int>(m.learned))
            .add("truth", static_cast<int>(m.truth))
            .add("error_m", m.error)
            .add("truth_seen", m.truth_seen);
        matches.push_back(j.str());
      }
      calib::Json j;
      j.add("map", map_path).add("truth", truth_path);
      if (bag_path.empty())
        j.addRaw("bag", "null");
      else
        j.add("bag", bag_path);
      j.add("gate_m", opt.match_gate)
          .add("min_range_m", opt.min_range)
          .add("max_range_m", opt.max_range)
          .add("views_given", r.views_given)
          .add("local_maps", static_cast<int>(bv.local_maps))
          .add("views", static_cast<int>(r.views))
          .add("learned_edges", static_cast<int>(r.learned_edges))
          .add("truth_edges", static_cast<int>(r.truth_edges))
          .add("seen_truth_edges", static_cast<int>(r.seen_truth_edges))
          .add("matched", static_cast<int>(r.matched))
          .add("matched_seen", static_cast<int>(r.matched_seen))
          .add("precision", r.precision)
          .add("recall", r.recall)
          .add("error_median_m", r.error_median)
          .add("error_mean_m", r.error_mean)
          .add("error_p90_m", r.error_p90)
          .add("error_max_m", r.error_max)
          .add("false_positive_count", static_cast<int>(r.false_positives.size()))
          .add("missed_count", static_cast<int>(r.missed.size()))
          .addRaw("false_positives", calib::jsonArray(fps))
          .addRaw("missed", calib::jsonArray(missed));
      if (list) j.addRaw("matches", calib::jsonArray(matches));
      jout.print(j.str());
      return cli::kExitOk;
    }

    std::ostringstream os;
    os << "map_quality: " << map_path << " against " << truth_path << " (gate "
       << fixed(opt.match_gate, 2) << " m)\n";
    if (r.views_given)
      os << "  views             " << r.views << " from " << bv.local_maps << " local maps of "
         << bag_path << " (seen: in a view, " << fixed(opt.min_range, 1) << " to "
         << fixed(opt.max_range, 1) << " m from the camera, not behind a wall)\n";
    else
      os << "  views             none (no --bag): every true edge counts as seen\n";
    if (bv.without_view || bv.without_truth)
      os << "                    " << bv.without_view << " local maps without a view, "
         << bv.without_truth << " without a ground truth pose (not used)\n";
    os << "  learned edges     " << r.learned_edges << "\n"
       << "  true edges        " << r.truth_edges << ", " << r.seen_truth_edges << " seen\n"
       << "  matched           " << r.matched << " (" << r.matched_seen << " of them seen, "
       << r.matched - r.matched_seen << " not seen)\n"
       << "  precision         " << percent(r.precision) << " (" << r.matched << " / "
       << r.learned_edges << " learned edges)\n"
       << "  recall            " << percent(r.recall) << " (" << r.matched_seen << " / "
       << r.seen_truth_edges << " seen true edges)\n"
       << "  error [m]         median " << fixed(r.error_median, 3) << ", mean "
       << fixed(r.error_mean, 3) << ", p90 " << fixed(r.error_p90, 3) << ", max "
       << fixed(r.error_max, 3) << "\n"
       << "  false positives   " << r.false_positives.size() << "\n"
       << "  missed (seen)     " << r.missed.size() << "\n";
    if (list) {
      for (const auto& f : r.false_positives) {
        const MapEdge& e = learned.edges[f.learned];
        os << "  false positive    learned edges[" << f.learned << "] " << point(e.p)
           << (e.source.empty() ? "" : " " + e.source) << ": nearest true edge ";
        if (f.nearest_truth < 0)
          os << "none\n";
        else
          os << "edges[" << f.nearest_truth << "] at " << fixed(f.nearest_truth_distance, 3)
             << " m\n";
      }
      for (const auto& m : r.missed) {
        const MapEdge& e = truth.edges[m.truth];
        os << "  missed            true edges[" << m.truth << "] " << point(e.p)
           << (e.source.empty() ? "" : " " + e.source) << ": nearest learned edge ";
        if (m.nearest_learned < 0)
          os << "none\n";
        else
          os << "edges[" << m.nearest_learned << "] at " << fixed(m.nearest_learned_distance, 3)
             << " m\n";
      }
    } else if (!r.false_positives.empty() || !r.missed.empty()) {
      os << "  (--list lists the false positives and the missed edges)\n";
    }
    std::cout << os.str();
  } catch (const std::exception& e) {
    return p.error(cli::kExitFailed, e.what());
  }
  return cli::kExitOk;
}

}  // namespace edgeloc_tool_map_quality

// eval_perception: scores the stereo's local edge maps of a result bag (localize_bag's output, or
// a recording of the nodelet stack on a simulated bag) against the world's true vertical edges
// (include/edgeloc/core/perception_eval.h): precision, recall of the visible edges at 1 m to 4 m,
// and the position error against range. Reads /edgeloc/local_map, /ground_truth/pose and
// /ptu/state; the camera's pose at each image stamp comes from the head geometry (head.yaml) and
// the interpolated pan-tilt joint states, the stereo field of view from left.yaml and the
// baseline.
#include <edgeloc/LocalEdgeMap.h>
#include <edgeloc/MatureLocalMap.h>
#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/perception_eval.h"
#include "edgeloc/core/pose_check.h"
#include "edgeloc/core/world.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/image_input.h"
#include "edgeloc/ros/msg_conversions.h"
#include "edgeloc/tools/cli.h"
#include "edgeloc/tools/joint_track.h"
#include "edgeloc/tools/site_paths.h"

using namespace edgeloc;
namespace fs = std::filesystem;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_eval_perception {

namespace {

struct Args {
  std::string bag, world, calib, csv, images, image_topic = "/stereo/left/image_raw";
  std::string local_map_topic = "/edgeloc/local_map";
  bool json = false, unmapped_optional = true;
  PerceptionEvalOptions o;
};

const char* const kUsage =
    "usage: eval_perception --bag RESULT.bag --world maps/<site>/world.yaml [options]\n"
    "Scores the local edge maps of a result bag (localize_bag --out) against the world's true\n"
    "vertical edges: precision, recall of the visible edges, median position error.\n"
    "  --calib DIR       head.yaml and left.yaml [<repo>/calib/b21, found from the world path]\n"
    "  --topic T         local edge maps [/edgeloc/local_map]; /edgeloc/mature_map scores the\n"
    "                    fused maps in the frame of their newest local map\n"
    "  --gate M          point-to-edge matching gate [0.10 m]\n"
    "  --min-range M --max-range M   recall band, horizontal range from the camera [1 4 m]\n"
    "  --no-unmapped     unmapped furniture corners do not count as correct points\n"
    "  --csv FILE        one row per matched point, false point and missed edge\n"
    "  --images BAG      the simulated bag the result came from: measures each visible true\n"
    "                    edge's contrast in the left image (trueEdgeImageContrast) for the CSV's\n"
    "                    edge_contrast column and the recall by contrast\n"
    "  --image-topic T   left images in --images [/stereo/left/image_raw]\n"
    "  --json            print the figures as one JSON object";

// Declares the options into `p` and parses; false when --help was printed.
bool parse(edgeloc::cli::Parser& p, int argc, char** argv, Args* a) {
  p.value("--bag", &a->bag)
      .value("--world", &a->world)
      .value("--calib", &a->calib)
      .value("--topic", &a->local_map_topic)
      .value("--csv", &a->csv)
      .value("--images", &a->images)
      .value("--image-topic", &a->image_topic)
      .number("--gate", &a->o.match_gate)
      .number("--min-range", &a->o.min_range)
      .number("--max-range", &a->o.max_range)
      .flag("--no-unmapped", &a->unmapped_optional, false)
      .json(&a->json);
  if (!p.parse(argc, argv)) return false;
  if (a->bag.empty() || a->world.empty())
    throw std::invalid_argument("--bag and --world are required");
  if (a->calib.empty()) {
    a->calib = tools::defaultCalibDir(a->world);
    std::error_code ec;
    const std::string pkg = packageDir(argv[0]);
    if (!fs::exists(a->calib + "/head.yaml", ec) && !pkg.empty()) a->calib = pkg + "/calib/b21";
  }
  a->o.validate();
  return true;
}

using tools::jnum;
using tools::JointTrack;

}  // namespace

int run(int argc, char** argv) {
  edgeloc::cli::Parser p("eval_perception", kUsage);
  Args a;
  try {
    if (!parse(p, argc, argv, &a)) return 0;
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  edgeloc::cli::JsonStdout jout(p.jsonRequested());
  p.setJsonStdout(&jout);
  auto fail = [&](int code, const std::string& msg) { return p.error(code, msg); };
  try {
    World world;
    try {
      world = loadWorldYaml(a.world);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot read the world: ") + e.what());
    }
    const PerceptionTruth truth = perceptionTruthFromWorld(world, a.unmapped_optional);
    const HeadGeometry head = loadHeadYaml(a.calib + "/head.yaml");
    const CameraInfo left = loadCameraInfoYaml(a.calib + "/left.yaml");

    BagReader bag(a.bag);
    PoseChecker truth_poses(PoseCheckOptions{});
    JointTrack joints;
    std::vector<edgeloc::LocalEdgeMap::ConstPtr> maps;
    long n_truth = 0, n_joint = 0, bad_joints = 0, bad_points = 0;
    std::string bag_world;
    const std::string map_type = bag.count(a.local_map_topic, "edgeloc/MatureLocalMap")
                                     ? "edgeloc/MatureLocalMap"
                                     : "edgeloc/LocalEdgeMap";
    bag.forEach({"/ground_truth/pose", "/ptu/state", "/ground_truth/world", a.local_map_topic},
                [&](const rosbag::MessageInstance& m) {
                  if (m.getTopic() == "/ground_truth/pose") {
                    auto p = bag.as<geometry_msgs::PoseStamped>(m);
                    if (!p) return;
                    truth_poses.addTruth(p->header.stamp.toSec(), ros_conv::pose2FromPose(p->pose));
                    ++n_truth;
                  } else if (m.getTopic() == "/ptu/state") {
                    auto js = bag.as<sensor_msgs::JointState>(m);
                    if (!js) return;
                    double pan = 0, tilt = 0;
                    for (size_t i = 0; i < js->name.size() && i < js->position.size(); ++i) {
                      if (js->name[i] == "ptu_pan") pan = js->position[i];
                      if (js->name[i] == "ptu_tilt") tilt = js->position[i];
                    }
                    if (!std::isfinite(pan) || !std::isfinite(tilt)) {
                      ++bad_joints;
                      return;
                    }
                    const double t = js->header.stamp.toSec();
                    if (!joints.t.empty() && t <= joints.t.back())
                      return;  // duplicate or out of order
                    joints.t.push_back(t);
                    joints.pan.push_back(pan);
                    joints.tilt.push_back(tilt);
                    ++n_joint;
                  } else if (m.getTopic() == "/ground_truth/world") {
                    if (auto s = bag.as<std_msgs::String>(m)) bag_world = s->data;
                  } else if (map_type == "edgeloc/LocalEdgeMap") {
                    if (auto lm = bag.as<edgeloc::LocalEdgeMap>(m)) maps.push_back(lm);
                  } else if (auto mm = bag.as<edgeloc::MatureLocalMap>(m)) {
                    // A mature map (--topic /edgeloc/mature_map) is scored like a local map of its
                    // newest frame: its points are in base_link at its stamp.
                    auto as_local = boost::make_shared<edgeloc::LocalEdgeMap>();
                    as_local->header = mm->header;
                    as_local->points = mm->points;
                    maps.push_back(as_local);
                  }
                });
    for (const auto& t : bag.typeProblems())
      std::fprintf(stderr, "eval_perception: %s\n", t.c_str());
    if (bad_joints)
      std::fprintf(stderr, "eval_perception: %ld joint states with non-finite pan/tilt skipped\n",
                   bad_joints);
    std::string missing;
    if (maps.empty()) missing += " " + a.local_map_topic;
    if (n_truth == 0) missing += " /ground_truth/pose";
    if (n_joint == 0) missing += " /ptu/state";
    if (!missing.empty())
      throw std::runtime_error(a.bag + " has no usable messages on" + missing +
                               " (expected a result bag of localize_bag run on a simulated bag; " +
                               bag.topicReport({{a.local_map_topic, "edgeloc/LocalEdgeMap"},
                                                {a.local_map_topic, "edgeloc/MatureLocalMap"},
                                                {"/ground_truth/pose", "geometry_msgs/PoseStamped"},
                                                {"/ptu/state", "sensor_msgs/JointState"}}) +
                               ")");
    if (!bag_world.empty()) {
      const std::string site = bag_world.substr(0, bag_world.find(' '));
      if (site != world.name)
        throw std::runtime_error("the bag was simulated in world '" + site + "', --world is '" +
                                 world.name + "'");
    }

    std::ofstream csv;
    if (!a.csv.empty()) {
      csv.open(a.csv);
      if (!csv) throw std::runtime_error("cannot write " + a.csv);
      csv << "stamp,kind,x,y,range,error,edge,source,u,depth,height_span,length_px,contrast,"
             "score,edge_contrast,near_edge,near_source,near_dist,cam_x,cam_y\n";
    }
    struct Scored {
      PerceptionView view;
      PerceptionFrameResult result;
      edgeloc::LocalEdgeMap::ConstPtr map;
      std::map<int, double> edge_contrast;  ///< true edge index -> image contrast
    };
    std::vector<Scored> scored;
    PerceptionScore score(a.o);
    long skipped = 0;
    for (const auto& lm : maps) {
      const double t = lm->header.stamp.toSec();
      PerceptionView v;
      v.stamp = t;
      v.left = left;
      double pan = 0, tilt = 0;
      if (!truth_poses.truthAt(t, &v.map_to_base) || !joints.at(t, &pan, &tilt)) {
        ++skipped;
        continue;
      }
      v.base_to_left_optical = head.baseToLeftOptical(pan, tilt);
      v.baseline = head.baseline;
      std::vector<Eigen::Vector2d> pts;
      bool finite = true;
      for (const auto& p : lm->points) {
        finite = finite && std::isfinite(p.x) && std::isfinite(p.y);
        pts.emplace_back(p.x, p.y);
      }
      if (!finite) {
        // A local map with a non-finite point is a perception failure, never scored.
        ++bad_points;
        ++skipped;
        continue;
      }
      const PerceptionFrameResult f = evaluatePerceptionFrame(truth, v, pts, a.o);
      score.add(f);
      scored.push_back({v, f, lm, {}});
    }
    // The true edges' image contrast, from the left image at each scored stamp.
    long contrast_frames = 0;
    if (!a.images.empty()) {
      EdgeContrastOptions co;
      co.offset_px = 2.0;
      co.z_max = world.ceiling.height;
      std::map<long long, size_t> by_stamp;  // stamp [us] -> index into scored
      for (size_t i = 0; i < scored.size(); ++i)
        by_stamp[std::llround(scored[i].view.stamp * 1e6)] = i;
      BagReader ib(a.images);
      std::string img_error;
      ib.forEach({a.image_topic}, [&](const rosbag::MessageInstance& m) {
        auto img = ib.as<sensor_msgs::Image>(m);
        if (!img) return;
        auto it = by_stamp.find(std::llround(img->header.stamp.toSec() * 1e6));
        if (it == by_stamp.end()) return;
        cv::Mat mono;
        if (!ros_conv::toMono8(img, &mono, &img_error)) return;
        Scored& s = scored[it->second];
        for (int e : s.result.visible_edge_indices)
          s.edge_contrast[e] = trueEdgeImageContrast(mono, s.view, truth.map.edges[e].p, co);
        for (const auto& mt : s.result.matches)
          if (mt.edge >= 0 && !s.edge_contrast.count(mt.edge))
            s.edge_contrast[mt.edge] =
                trueEdgeImageContrast(mono, s.view, truth.map.edges[mt.edge].p, co);
        ++contrast_frames;
      });
      if (contrast_frames == 0)
        throw std::runtime_error(a.images + " has no image on " + a.image_topic +
                                 " at the local maps' stamps" +
                                 (img_error.empty() ? "" : " (" + img_error + ")"));
    }
    // Recall by the visible edge's image contrast: < 8, 8-16, >= 16 grey levels (after the 1 px
    // smoothing a step c gives a Sobel magnitude of about 3.2 c: Canny's 25 / 50 are about 8 / 16).
    const double kContrastBins[] = {8.0, 16.0};
    long c_vis[3] = {0, 0, 0}, c_hit[3] = {0, 0, 0};
    for (const Scored& s : scored) {
      if (s.edge_contrast.empty()) continue;
      std::vector<char> hit(truth.map.edges.size(), 0);
      for (const auto& mt : s.result.matches)
        if (mt.edge >= 0) hit[mt.edge] = 1;
      for (int e : s.result.visible_edge_indices) {
        const auto it = s.edge_contrast.find(e);
        if (it == s.edge_contrast.end() || it->second < 0) continue;
        const int b = it->second < kContrastBins[0] ? 0 : it->second < kContrastBins[1] ? 1 : 2;
        ++c_vis[b];
        c_hit[b] += hit[e];
      }
    }
    auto cRecall = [&](int b) { return c_vis[b] ? double(c_hit[b]) / c_vis[b] : NAN; };
    for (const Scored& sc : scored) {
      if (!csv.is_open()) break;
      const double t = sc.view.stamp;
      const PerceptionView& v = sc.view;
      const PerceptionFrameResult& f = sc.result;
      const auto& lm = sc.map;
      {
        const Eigen::Isometry3d map_to_cam = v.map_to_base.toIsometry() * v.base_to_left_optical;
        const Eigen::Isometry3d cam_from_map = map_to_cam.inverse();
        auto row = [&](const char* kind, const Eigen::Vector2d& q, double range, double err,
                       int edge, const edgeloc::EdgePoint* p) {
          const Eigen::Vector3d c =
              cam_from_map * Eigen::Vector3d(q.x(), q.y(), map_to_cam.translation().z());
          const std::string src = edge >= 0 ? truth.map.edges[edge].source : "";
          csv << jnum(t, 3) << ',' << kind << ',' << jnum(q.x()) << ',' << jnum(q.y()) << ','
              << jnum(range) << ',' << jnum(err) << ',' << edge << ',' << src << ','
              << jnum(left.P(0, 2) + left.P(0, 0) * c.x() / c.z(), 1) << ',' << jnum(c.z(), 3)
              << ',' << (p ? jnum(p->height_span, 3) : "") << ','
              << (p ? jnum(p->length_px, 1) : "") << ',' << (p ? jnum(p->contrast, 1) : "") << ','
              << (p ? jnum(p->score, 2) : "") << ',';
          const auto ec = edge >= 0 ? sc.edge_contrast.find(edge) : sc.edge_contrast.end();
          if (ec != sc.edge_contrast.end() && ec->second >= 0) csv << jnum(ec->second, 2);
          // A false point's nearest true edge (any, visible or not): what it may be a bad copy of.
          if (std::string(kind) == "false") {
            int best = -1;
            double bd = 1e9;
            for (size_t i = 0; i < truth.map.edges.size(); ++i) {
              const double d = (truth.map.edges[i].p - q).norm();
              if (d < bd) bd = d, best = int(i);
            }
            if (best >= 0)
              csv << ',' << best << ',' << truth.map.edges[best].source << ',' << jnum(bd);
            else
              csv << ",,,";
          } else {
            csv << ",,,";
          }
          csv << ',' << jnum(map_to_cam.translation().x()) << ','
              << jnum(map_to_cam.translation().y()) << '\n';
        };
        const Eigen::Vector2d cam =
            (v.map_to_base.toIsometry() * v.base_to_left_optical).translation().head<2>();
        for (const auto& m : f.matches)
          row("match", f.points_map[m.point], m.range, m.error, m.edge, &lm->points[m.point]);
        for (int k : f.false_points)
          row("false", f.points_map[k], (f.points_map[k] - cam).norm(), NAN, -1, &lm->points[k]);
        for (size_t i = 0; i < f.visible_edge_indices.size(); ++i)
          if (std::find(f.missed_edges.begin(), f.missed_edges.end(), f.visible_edge_indices[i]) !=
              f.missed_edges.end())
            row("missed", truth.map.edges[f.visible_edge_indices[i]].p, f.visible_edge_ranges[i],
                NAN, f.visible_edge_indices[i], nullptr);
      }
    }
    if (score.frames() == 0)
      throw std::runtime_error("no local map has ground truth and a joint state at its stamp");
    long n_band = 0;
    const double med = score.medianError(), med_band = score.medianErrorInBand(&n_band);
    const double bias_band = score.medianRangeErrorInRange(a.o.band_min, a.o.band_max);
    const double r12 = score.recallInRange(1, 2), r23 = score.recallInRange(2, 3),
                 r34 = score.recallInRange(3, 4);
    const std::string invalid =
        bad_points ? a.bag + ": " + std::to_string(bad_points) +
                         " local map(s) with non-finite points (a perception failure)"
                   : "";
    if (!invalid.empty()) std::fprintf(stderr, "eval_perception: FAILED: %s\n", invalid.c_str());
    if (a.json) {
      char buf[4096];
      std::snprintf(
          buf, sizeof buf,
          "{\"bag\": %s, \"world\": %s, \"frames\": %d, \"skipped\": %ld, \"points\": %ld, "
          "\"matched_points\": %ld, \"visible_edges\": %ld, \"matched_visible_edges\": %ld, "
          "\"precision\": %s, \"recall\": %s, \"recall_1_2m\": %s, \"recall_2_3m\": %s, "
          "\"recall_3_4m\": %s, \"recall_isolated\": %s, \"isolated_edges\": %ld, "
          "\"median_error_m\": %s, \"median_error_2m_m\": %s, "
          "\"matches_2m\": %ld, \"median_range_error_2m_m\": %s, \"gate_m\": %s, \"min_range_m\": "
          "%s, \"max_range_m\": %s, "
          "\"unmapped_optional\": %s, \"invalid_maps\": %ld, \"contrast_frames\": %ld, "
          "\"visible_weak_lt8\": %ld, \"recall_weak_lt8\": %s, \"visible_mid_8_16\": %ld, "
          "\"recall_mid_8_16\": %s, \"visible_strong_ge16\": %ld, \"recall_strong_ge16\": %s",
          jsonString(a.bag).c_str(), jsonString(world.name).c_str(), score.frames(), skipped,
          score.points(), score.matchedPoints(), score.visibleEdges(), score.matchedVisible(),
          jnum(score.precision()).c_str(), jnum(score.recall()).c_str(), jnum(r12).c_str(),
          jnum(r23).c_str(), jnum(r34).c_str(), jnum(score.recallIsolated()).c_str(),
          score.isolatedVisibleEdges(), jnum(med, 5).c_str(), jnum(med_band, 5).c_str(), n_band,
          jnum(bias_band, 5).c_str(), jnum(a.o.match_gate, 3).c_str(),
          jnum(a.o.min_range, 2).c_str(), jnum(a.o.max_range, 2).c_str(),
          a.unmapped_optional ? "true" : "false", bad_points, contrast_frames, c_vis[0],
          jnum(cRecall(0)).c_str(), c_vis[1], jnum(cRecall(1)).c_str(), c_vis[2],
          jnum(cRecall(2)).c_str());
      std::string j = buf;
      if (!invalid.empty()) j += ", \"error\": " + jsonString("eval_perception: " + invalid);
      jout.print(j + "}");
    } else {
      std::printf("eval_perception: %s against the true vertical edges of %s\n", a.bag.c_str(),
                  world.name.c_str());
      std::printf(
          "  frames %d (%ld without ground truth or joint state), points %ld (%.2f/frame)\n",
          score.frames(), skipped, score.points(), double(score.points()) / score.frames());
      std::printf("  precision %.1f %% (%ld of %ld points within %.0f cm of a visible true edge)\n",
                  100 * score.precision(), score.matchedPoints(), score.points(),
                  100 * a.o.match_gate);
      std::printf(
          "  recall    %.1f %% (%ld of %ld visible true edges at %.1f-%.1f m; 1-2 m %.1f %%, 2-3 m "
          "%.1f %%, 3-4 m %.1f %%)\n",
          100 * score.recall(), score.matchedVisible(), score.visibleEdges(), a.o.min_range,
          a.o.max_range, 100 * r12, 100 * r23, 100 * r34);
      std::printf(
          "  recall    %.1f %% of the %ld isolated ones (no other visible true edge within %.0f "
          "cm)\n",
          100 * score.recallIsolated(), score.isolatedVisibleEdges(), 100 * a.o.isolation_distance);
      std::printf(
          "  median error %.2f cm overall, %.2f cm at %.2f-%.2f m (%ld matches; signed range "
          "error there %+.2f cm)\n",
          100 * med, 100 * med_band, a.o.band_min, a.o.band_max, n_band, 100 * bias_band);
      if (contrast_frames)
        std::printf(
            "  recall by image contrast (%ld frames): < 8 grey levels %.1f %% of %ld, 8-16 %.1f %% "
            "of %ld, >= 16 %.1f %% of %ld\n",
            contrast_frames, 100 * cRecall(0), c_vis[0], 100 * cRecall(1), c_vis[1],
            100 * cRecall(2), c_vis[2]);
    }
    return invalid.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
}

}  // namespace edgeloc_tool_eval_perception

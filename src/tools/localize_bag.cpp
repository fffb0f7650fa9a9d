// localize_bag: the whole edgeloc pipeline on a recorded bag without a ROS master, as fast as it
// can, with the same core objects and parameter files the nodelets use (EdgeStereoProcessor,
// MapFuser, Localizer; launch/params/*.yaml). Images are rectified as image_proc does; the camera
// pose at each image stamp comes from the bag's tf and the pan-tilt joint states through the
// head geometry (as robot_state_publisher builds it from the URDF). The output bag carries the
// input's ground truth, odometry and tf beside the localizer's poses (/edgeloc/pose), map -> odom
// on /tf, diagnostics, and EdgeStereo's heading observations and local edge maps
// (/edgeloc/heading, /edgeloc/local_map), so `evaluate --bag result.bag` and
// `scripts/heading_report.py result.bag` score it alone.
//
// Bad input never crashes it: the bag is read through edgeloc::BagReader (the file named in every
// read error, messages of the wrong type counted and skipped, the expected-versus-found topics
// when the camera topics are missing); stamps that jump back by more than 1 s (a bag played
// twice, a clock jump) reset the fusion and start a global search, as the nodelets do; frames out
// of order are skipped; invalid transforms are dropped; no non-finite pose is written. With
// --json, stdout carries exactly one JSON object (`{"error": ...}` and a non-zero exit on failure).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "edgeloc/core/cli_args.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/map_source.h"
#include "edgeloc/core/perception_output.h"
#include "edgeloc/core/pose_check.h"
#include "edgeloc/core/tum.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/image_input.h"
#include "edgeloc/ros/msg_conversions.h"
#include "edgeloc/ros/options.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_localize_bag {

namespace {

struct Args {
  std::string bag, out, map, calib, params, tum_out;
  std::string left = "/stereo/left", right = "/stereo/right", odom_frame = "odom",
              base_frame = "base_link";
  bool initial = false, json = false, quiet = false, perception_only = false;
  Pose2 initial_pose;
  long max_frames = -1;
};

const char* const kUsage =
    "usage: localize_bag --bag IN.bag --out RESULT.bag [options]\n"
    "Runs EdgeStereo, MapFusion and Localization (the nodelets' core objects) on a bag.\n"
    "  --map FILE        global map (map.yaml or world.yaml) [<edgeloc>/maps/mmw4f/map.yaml]\n"
    "  --calib DIR       head.yaml of the pan-tilt head [<edgeloc>/calib/b21]\n"
    "  --params DIR      edge_stereo.yaml, map_fusion.yaml, localization.yaml\n"
    "                    [<edgeloc>/launch/params]\n"
    "  --left NS --right NS  camera namespaces with image_raw and camera_info [/stereo/left, "
    "/stereo/right]\n"
    "  --odom-frame F --base-frame F  odometry and robot frames in the bag's tf [odom, "
    "base_link]\n"
    "  --initial X,Y,YAW initial pose at the bag's start [m, m, rad]; without it the localizer\n"
    "                    searches globally\n"
    "  --max-frames N    stop after N stereo pairs\n"
    "  --perception-only EdgeStereo and MapFusion only (the local and mature maps, the\n"
    "                    headings and the input's tf in the output; no localization): the\n"
    "                    input of build_map (docs/mapping.md)\n"
    "  --tum-out PREFIX  also write PREFIX_estimate.tum (every published pose) and\n"
    "                    PREFIX_truth.tum (the bag's /ground_truth/pose) for evo\n"
    "                    (docs/trajectories.md)\n"
    "  --json            print the summary as one JSON object on stdout (everything else on\n"
    "                    stderr; {\"error\": ...} on failure)\n"
    "  --quiet           no progress line\n"
    "<edgeloc> is the package directory (ROS_PACKAGE_PATH, or found from the executable).\n"
    "Exit status: 0 poses written, 1 no pose or unreadable input, 2 bad arguments.";

// Declares the options into `p` and parses; false when --help was printed.
bool parse(edgeloc::cli::Parser& p, int argc, char** argv, Args* a) {
  p.value("--bag", &a->bag)
      .value("--out", &a->out)
      .value("--map", &a->map)
      .value("--calib", &a->calib)
      .value("--params", &a->params)
      .value("--left", &a->left)
      .value("--right", &a->right)
      .value("--odom-frame", &a->odom_frame)
      .value("--base-frame", &a->base_frame)
      .count("--max-frames", &a->max_frames)
      .value("--tum-out", &a->tum_out)
      .json(&a->json)
      .flag("--quiet", &a->quiet)
      .flag("--perception-only", &a->perception_only)
      .value("--initial", [a](const std::string& s) {
        const auto v = parseNumbers("--initial", s, 3, "X,Y,YAW");
        if (std::abs(v[0]) > 1e5 || std::abs(v[1]) > 1e5)
          throw std::invalid_argument("--initial position (" + std::to_string(v[0]) + ", " +
                                      std::to_string(v[1]) + ") is absurd (more than 100 km)");
        if (std::abs(v[2]) > 2 * kPi)
          throw std::invalid_argument("--initial yaw " + std::to_string(v[2]) +
                                      " is outside [-2 pi, 2 pi]: radians, not degrees");
        a->initial = true;
        a->initial_pose = Pose2(v[0], v[1], v[2]);
      });
  if (!p.parse(argc, argv)) return false;
  if (a->bag.empty() || a->out.empty()) throw std::invalid_argument("--bag and --out are required");
  for (const auto* f : {&a->odom_frame, &a->base_frame})
    if (f->empty() || f->find_first_of(" \t\n") != std::string::npos)
      throw std::invalid_argument("frame names must be non-empty without spaces, got '" + *f + "'");
  if (a->odom_frame == a->base_frame)
    throw std::invalid_argument("--odom-frame and --base-frame are both '" + a->odom_frame + "'");
  if (a->left.empty() || a->right.empty() || a->left == a->right)
    throw std::invalid_argument(
        "--left and --right must be two different camera namespaces, got '" + a->left + "' and '" +
        a->right + "'");
  std::error_code ec;
  if (std::filesystem::exists(a->out, ec) && std::filesystem::equivalent(a->bag, a->out, ec))
    throw std::invalid_argument("--out " + a->out + " is the input bag: it would be overwritten");
  return true;
}

geometry_msgs::TransformStamped stamped(const Eigen::Isometry3d& T, const std::string& parent,
                                        const std::string& child, const ros::Time& t) {
  geometry_msgs::TransformStamped s = tf2::eigenToTransform(T);
  s.header.frame_id = parent;
  s.child_frame_id = child;
  s.header.stamp = t;
  return s;
}

// Empty when a transform from a bag can go into tf: frames named, finite, a unit quaternion.
std::string transformProblem(const geometry_msgs::TransformStamped& t, bool is_static) {
  if (t.header.frame_id.empty() || t.child_frame_id.empty()) return "a frame name is empty";
  if (t.header.frame_id == t.child_frame_id) return "parent and child are the same frame";
  const auto& v = t.transform.translation;
  const auto& q = t.transform.rotation;
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    return "translation is not finite";
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w))
    return "rotation is not finite";
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (std::abs(n - 1.0) > 1e-3)
    return "rotation quaternion is not unit (norm " + std::to_string(n) + ")";
  if (std::abs(v.x) > 1e6 || std::abs(v.y) > 1e6 || std::abs(v.z) > 1e6)
    return "translation beyond 1000 km";
  if (!is_static && t.header.stamp.isZero()) return "stamp is zero";
  return "";
}

// Rectification as image_proc does it (cached per camera_info): plumb_bob and
// rational_polynomial with OpenCV's pinhole model, equidistant with cv::fisheye.
class Rectifier {
 public:
  /// Empty on success; otherwise why the frame cannot be rectified.
  std::string rectify(const cv::Mat& raw, const CameraInfo& c, cv::Mat* out) {
    const std::string& model = c.distortion_model;
    if (model != "plumb_bob" && model != "rational_polynomial" && model != "equidistant")
      return "distortion_model '" + model +
             "' is not supported (plumb_bob, rational_polynomial or equidistant)";
    if (model == "equidistant" && c.D.size() != 4)
      return "distortion_model equidistant needs 4 coefficients, got " + std::to_string(c.D.size());
    if (!c.hasDistortion() && c.R.isIdentity(1e-12) &&
        (c.K - c.P.leftCols<3>()).cwiseAbs().maxCoeff() < 1e-9) {
      *out = raw;
      return "";
    }
    if (map1_.empty() || raw.size() != size_ || !same(c)) {
      cv::Matx33d K, R, P;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) {
          K(r, k) = c.K(r, k);
          R(r, k) = c.R(r, k);
          P(r, k) = c.P(r, k);
        }
      try {
        if (model == "equidistant")
          cv::fisheye::initUndistortRectifyMap(K, c.D, R, P, raw.size(), CV_16SC2, map1_, map2_);
        else
          cv::initUndistortRectifyMap(K, c.D, R, P, raw.size(), CV_16SC2, map1_, map2_);
      } catch (const cv::Exception& e) {
        map1_.release();
        return std::string("cannot build the rectification maps: ") + e.what();
      }
      size_ = raw.size();
      last_ = c;
    }
    cv::remap(raw, *out, map1_, map2_, cv::INTER_LINEAR);
    return "";
  }

 private:
  bool same(const CameraInfo& c) const {
    return c.K == last_.K && c.R == last_.R && c.P == last_.P && c.D == last_.D &&
           c.distortion_model == last_.distortion_model;
  }
  cv::Mat map1_, map2_;
  cv::Size size_;
  CameraInfo last_;
};

// The tf of one stretch of the bag whose stamps run forward (a new one starts where they jump).
struct TfSegment {
  ros::Time bag_start;  ///< bag time of its first message
  std::unique_ptr<tf2::BufferCore> tf;
  double max_stamp = -std::numeric_limits<double>::infinity();
  double first_odom_stamp = std::numeric_limits<double>::infinity();
};

}  // namespace

int run(int argc, char** argv) {
  cli::Parser p("localize_bag", kUsage);
  Args a;
  try {
    if (!parse(p, argc, argv, &a)) return 0;
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  cli::JsonStdout jout(p.jsonRequested());
  p.setJsonStdout(&jout);
  // Exit 2 (bad arguments found later: no package directory, --initial outside the map) gets the
  // usage line's hint.
  auto fail = [&](int code, const std::string& msg) { return p.error(code, msg); };
  // Default files from the package, not from the working directory.
  if (a.map.empty() || a.calib.empty() || a.params.empty()) {
    const std::string pkg = packageDir(argv[0]);
    if (pkg.empty())
      return fail(2,
                  "cannot find the edgeloc package directory (not on ROS_PACKAGE_PATH, not "
                  "above the executable): give --map, --calib and --params");
    if (a.map.empty()) a.map = pkg + "/maps/mmw4f/map.yaml";
    if (a.calib.empty()) a.calib = pkg + "/calib/b21";
    if (a.params.empty()) a.params = pkg + "/launch/params";
  }
  std::map<std::string, long> problems;
  long frames = 0, skipped = 0, poses = 0, time_jumps = 0, out_of_order = 0, invalid_poses = 0,
       bad_transforms = 0;
  try {
    ParamReader pe(a.params + "/edge_stereo.yaml", "edge_stereo");
    ParamReader pf(a.params + "/map_fusion.yaml", "map_fusion");
    ParamReader pl(a.params + "/localization.yaml", "localization");
    const EdgeStereoProcessor perception(loadEdgeStereoOptions(pe));
    MapFuser fuser(loadMapFuserOptions(pf));
    const LocalizerOptions lo = loadLocalizerOptions(pl);
    unsigned min_maps = 1;
    pf.get("min_maps_to_publish", min_maps);
    for (ParamReader* p : {&pe, &pf, &pl}) {
      allowRosKeys(*p);
      for (const auto& k : p->finish())
        std::fprintf(stderr, "localize_bag: warning: unknown parameter %s/%s ignored\n",
                     p->where().c_str(), k.c_str());
    }
    const GlobalMap map = loadMapSource(a.map, lo.score.max_building_size);
    if (a.initial) {
      const Eigen::Vector4d b = map.bounds();
      const double margin = 5.0;
      if (a.initial_pose.x < b[0] - margin || a.initial_pose.x > b[2] + margin ||
          a.initial_pose.y < b[1] - margin || a.initial_pose.y > b[3] + margin) {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "--initial %.3f,%.3f is more than %.0f m outside the map %s (x %.2f .. "
                      "%.2f, y %.2f .. %.2f m)",
                      a.initial_pose.x, a.initial_pose.y, margin, a.map.c_str(), b[0], b[2], b[1],
                      b[3]);
        return fail(2, buf);
      }
    }
    Localizer localizer(map, lo);
    const HeadGeometry head = loadHeadYaml(a.calib + "/head.yaml");

    BagReader in(a.bag);
    const std::string li = a.left + "/image_raw", lci = a.left + "/camera_info",
                      ri = a.right + "/image_raw", rci = a.right + "/camera_info";
    const std::vector<ExpectedTopic> cameras = {{li, "sensor_msgs/Image"},
                                                {lci, "sensor_msgs/CameraInfo"},
                                                {ri, "sensor_msgs/Image"},
                                                {rci, "sensor_msgs/CameraInfo"}};
    const std::string topic_problem = in.checkTopics(cameras);
    if (!topic_problem.empty()) return fail(1, topic_problem + " (check --left and --right)");
    if (!in.count("/tf", "tf2_msgs/TFMessage"))
      return fail(1, in.path() + ": no odometry: no tf2_msgs/TFMessage on /tf (" +
                         in.topicReport({{"/tf", "tf2_msgs/TFMessage"},
                                         {"/ptu/state", "sensor_msgs/JointState"}}) +
                         ")");
    const double duration = in.duration();
    const double cache_s = std::min(1e8, std::max(60.0, 2.0 * duration + 60.0));

    // Pass 1: the whole tf tree of the run, one buffer per stretch of forward-running stamps.
    std::vector<TfSegment> segs;
    std::vector<geometry_msgs::TransformStamped> statics;
    auto addSegment = [&](const ros::Time& bag_t) {
      TfSegment s;
      s.bag_start = bag_t;
      s.tf.reset(new tf2::BufferCore(ros::Duration(cache_s)));
      const ros::Time t0(1.0);
      s.tf->setTransform(stamped(head.base_to_ptu, a.base_frame, "ptu_base_link", t0), "head",
                         true);
      s.tf->setTransform(
          stamped(head.tilt_to_left_optical, "ptu_tilt_link", "left_camera_optical_frame", t0),
          "head", true);
      s.tf->setTransform(stamped(Eigen::Isometry3d(Eigen::Translation3d(head.baseline, 0, 0)),
                                 "left_camera_optical_frame", "right_camera_optical_frame", t0),
                         "head", true);
      for (const auto& t : statics) s.tf->setTransform(t, "bag", true);
      segs.push_back(std::move(s));
    };
    addSegment(in.beginTime());
    // A stamp that runs back by more than 1 s or forward by more than 10 s starts a new stretch.
    auto segmentFor = [&](double stamp, const ros::Time& bag_t) -> TfSegment& {
      TfSegment& cur = segs.back();
      if (std::isfinite(cur.max_stamp) &&
          (stamp + 1.0 < cur.max_stamp || stamp > cur.max_stamp + 10.0))
        addSegment(bag_t);
      TfSegment& s = segs.back();
      s.max_stamp = std::isfinite(s.max_stamp) ? std::max(s.max_stamp, stamp) : stamp;
      return s;
    };
    auto badTransform = [&](const std::string& topic, const geometry_msgs::TransformStamped& t,
                            const std::string& why) {
      ++bad_transforms;
      ++problems[topic + ": transform " + t.header.frame_id + " -> " + t.child_frame_id +
                 " dropped: " + why];
    };
    in.forEach({"/tf", "/tf_static", "/ptu/state"}, [&](const rosbag::MessageInstance& m) {
      if (m.getTopic() != "/ptu/state") {
        auto tfm = in.as<tf2_msgs::TFMessage>(m);
        if (!tfm) return;
        const bool is_static = m.getTopic() == "/tf_static";
        for (const auto& t : tfm->transforms) {
          const std::string why = transformProblem(t, is_static);
          if (!why.empty()) {
            badTransform(m.getTopic(), t, why);
            continue;
          }
          if (is_static) {
            statics.push_back(t);
            for (auto& s : segs) s.tf->setTransform(t, "bag", true);
            continue;
          }
          TfSegment& s = segmentFor(t.header.stamp.toSec(), m.getTime());
          if (!s.tf->setTransform(t, "bag", false)) {
            badTransform(m.getTopic(), t, "refused by tf2");
            continue;
          }
          if (t.header.frame_id == a.odom_frame && t.child_frame_id == a.base_frame)
            s.first_odom_stamp = std::min(s.first_odom_stamp, t.header.stamp.toSec());
        }
        return;
      }
      auto js = in.as<sensor_msgs::JointState>(m);
      if (!js) return;
      double pan = 0, tilt = 0;
      bool finite = !js->header.stamp.isZero();
      for (size_t i = 0; i < js->name.size() && i < js->position.size(); ++i) {
        if (js->name[i] == "ptu_pan") pan = js->position[i];
        if (js->name[i] == "ptu_tilt") tilt = js->position[i];
      }
      finite = finite && std::isfinite(pan) && std::isfinite(tilt) && std::abs(pan) < 10 &&
               std::abs(tilt) < 10;
      if (!finite) {
        ++bad_transforms;
        ++problems
            ["/ptu/state: joint state with a zero stamp or a non-finite or absurd pan/tilt "
             "dropped"];
        return;
      }
      TfSegment& s = segmentFor(js->header.stamp.toSec(), m.getTime());
      s.tf->setTransform(
          stamped(Eigen::Isometry3d(Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ())),
                  "ptu_base_link", "ptu_pan_link", js->header.stamp),
          "ptu", false);
      s.tf->setTransform(
          stamped(head.pan_to_tilt * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()),
                  "ptu_pan_link", "ptu_tilt_link", js->header.stamp),
          "ptu", false);
    });
    auto segmentIndexAt = [&](const ros::Time& bag_t) {
      std::size_t i = 0;
      while (i + 1 < segs.size() && segs[i + 1].bag_start <= bag_t) ++i;
      return i;
    };

    rosbag::Bag out;
    try {
      out.open(a.out, rosbag::bagmode::Write);
    } catch (const std::exception& e) {
      return fail(1, a.out + ": cannot write the result bag: " + e.what());
    }
    out.setCompression(rosbag::compression::LZ4);
    const std::vector<std::string> copy = {"/ground_truth/pose", "/ground_truth/world",
                                           "/b21/odom",          "/tf",
                                           "/tf_static",         "/ptu/state"};
    std::vector<std::string> topics = copy;
    for (const auto& t : {li, lci, ri, rci}) topics.push_back(t);
    struct Pending {
      sensor_msgs::ImageConstPtr l, r;
      sensor_msgs::CameraInfoConstPtr lc, rc;
      std::size_t segment = 0;
      ros::Time bag_time;  ///< when the left image was recorded
    };
    std::map<ros::Time, Pending> pending;
    Rectifier rect_l, rect_r;
    std::vector<double> t_perc, t_fuse, t_loc;
    Trajectory2 tum_truth, tum_estimate;  // --tum-out
    const auto wall0 = std::chrono::steady_clock::now();
    auto ms = [](auto a0, auto a1) {
      return std::chrono::duration<double, std::milli>(a1 - a0).count();
    };
    const Eigen::Matrix3d initial_cov = Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal();
    if (a.initial) {
      // The initial pose holds at the bag's start: tie it to the odometry of that time.
      TfSegment& s0 = segs.front();
      bool tied = false;
      if (std::isfinite(s0.first_odom_stamp)) {
        try {
          const Pose2 odom0 = ros_conv::pose2FromTransform(
              s0.tf->lookupTransform(a.odom_frame, a.base_frame, ros::Time(s0.first_odom_stamp))
                  .transform);
          localizer.setInitialPose(a.initial_pose, initial_cov, odom0);
          tied = true;
        } catch (const tf2::TransformException&) {
        }
      }
      if (!tied) {
        std::fprintf(stderr,
                     "localize_bag: warning: no %s -> %s at the bag's start; --initial is applied "
                     "at the first localization cycle\n",
                     a.odom_frame.c_str(), a.base_frame.c_str());
        localizer.setInitialPose(a.initial_pose, initial_cov);
      }
    }
    double last_seen = -std::numeric_limits<double>::infinity();   // newest camera stamp seen
    double last_local = -std::numeric_limits<double>::infinity();  // newest local map given
    const double t_begin = in.beginTime().toSec();

    auto lookup = [&](std::size_t seg, const ros::Time& bag_t, const std::string& target,
                      const std::string& source, const ros::Time& t) {
      // The frame's own stretch first, then its neighbours (a jump's first frames may be
      // recorded just before the first transform of the new stretch).
      std::string err;
      for (std::size_t k : {seg, seg + 1, seg > 0 ? seg - 1 : seg}) {
        if (k >= segs.size()) continue;
        // A neighbour only within 1 s of the boundary: its stamps may overlap this stretch's
        // with other data (a clock jump), so it must not stand in for it elsewhere.
        if (k != seg) {
          const ros::Time& boundary = segs[std::max(k, seg)].bag_start;
          if (std::abs(bag_t.toSec() - boundary.toSec()) > 1.0) continue;
        }
        try {
          return segs[k].tf->lookupTransform(target, source, t);
        } catch (const tf2::TransformException& e) {
          if (err.empty()) err = e.what();
        }
      }
      throw tf2::LookupException(err);
    };

    auto runPipeline = [&](const Pending& p, const StereoInput& si, const cv::Mat& rl,
                           const cv::Mat& rr, const Eigen::Isometry3d& base_T_cam,
                           const Pose2& odom_T_base) {
      const ros::Time stamp = p.l->header.stamp;
      const auto c0 = std::chrono::steady_clock::now();
      const EdgeStereoResult r = perception.process(rl, rr, si.stereo, base_T_cam);
      const auto c1 = std::chrono::steady_clock::now();
      t_perc.push_back(ms(c0, c1));
      if (!r.ok()) {
        ++skipped;
        ++problems[r.message];
        return;
      }
      ++frames;
      const double ts = stamp.toSec();
      last_local = ts;
      const HeadingObs heading = toHeadingObs(r.heading, ts);
      const LocalMap local = toLocalMap(r, ts);
      out.write("/edgeloc/heading", stamp, ros_conv::toMsg(heading, p.l->header.frame_id));
      out.write("/edgeloc/local_map", stamp, ros_conv::toMsg(local, a.base_frame));
      fuser.addHeading(heading);
      fuser.addLocalMap(local, odom_T_base);
      if (fuser.mapsHeld() < min_maps) return;
      const MatureMap mature = fuser.mature();
      out.write("/edgeloc/mature_map", stamp, ros_conv::toMsg(mature, a.base_frame));
      if (a.perception_only) return;
      const auto c2 = std::chrono::steady_clock::now();
      t_fuse.push_back(ms(c1, c2));
      const LocalizationResult res = localizer.update(mature, odom_T_base);
      t_loc.push_back(ms(c2, std::chrono::steady_clock::now()));
      diagnostic_msgs::DiagnosticArray d;
      d.header.stamp = stamp;
      diagnostic_msgs::DiagnosticStatus s;
      s.name = "edgeloc: localization";
      s.message = toString(res.state);
      diagnostic_msgs::KeyValue kv;
      kv.key = "score";
      kv.value = std::to_string(res.score);
      s.values.push_back(kv);
      kv.key = "message";
      kv.value = res.message;
      s.values.push_back(kv);
      kv.key = "innovation";
      kv.value = std::to_string(res.innovation);
      s.values.push_back(kv);
      for (const auto& [k, v] :
           {std::pair<std::string, std::string>{"kidnap_detected", res.kidnap_detected ? "1" : "0"},
            {"recovered", res.recovered ? "1" : "0"},
            {"hypotheses", std::to_string(res.hypotheses)},
            {"posterior", std::to_string(res.posterior)},
            {"rival_posterior", std::to_string(res.rival_posterior)},
            {"rival_distance", std::to_string(res.rival_distance)},
            {"odometry_scale", std::to_string(res.odometry_scale)},
            {"heading_offset_deg", std::to_string(rad2deg(res.heading_offset))}}) {
        kv.key = k;
        kv.value = v;
        s.values.push_back(kv);
      }
      d.status.push_back(s);
      out.write("/edgeloc/diagnostics", stamp, d);
      if (!res.pose_valid) return;
      // Never write a non-finite pose or correction (the oracle counts them as failures).
      std::string bad = poseProblem(res.pose, res.covariance);
      if (bad.empty() && !(std::isfinite(res.map_to_odom.x) && std::isfinite(res.map_to_odom.y) &&
                           std::isfinite(res.map_to_odom.theta)))
        bad = "non-finite map -> odom";
      if (!bad.empty()) {
        ++invalid_poses;
        ++problems["localizer pose not written: " + bad];
        return;
      }
      geometry_msgs::PoseWithCovarianceStamped pm;
      pm.header.stamp = stamp;
      pm.header.frame_id = "map";
      pm.pose = ros_conv::toPoseWithCovariance(res.pose, res.covariance);
      out.write("/edgeloc/pose", stamp, pm);
      if (!a.tum_out.empty()) tum_estimate.push_back({stamp.toSec(), res.pose});
      tf2_msgs::TFMessage tm;
      tm.transforms.push_back(stamped(res.map_to_odom.toIsometry(), "map", a.odom_frame, stamp));
      out.write("/tf", stamp, tm);
      ++poses;
    };

    auto process = [&](const Pending& p) {
      StereoInput si;
      const std::string err = prepareStereoInput(p.l, p.lc, p.r, p.rc, &si);
      if (!err.empty()) {
        ++skipped;
        ++problems[err];
        return;
      }
      const ros::Time stamp = p.l->header.stamp;
      if (stamp.toSec() <= last_local) {
        ++skipped;
        ++out_of_order;
        ++problems["stereo pair out of order (stamp before the previous pair's): skipped"];
        return;
      }
      Eigen::Isometry3d base_T_cam;
      Pose2 odom_T_base;
      try {
        base_T_cam = tf2::transformToEigen(
            lookup(p.segment, p.bag_time, a.base_frame, p.l->header.frame_id, stamp));
        odom_T_base = ros_conv::pose2FromTransform(
            lookup(p.segment, p.bag_time, a.odom_frame, a.base_frame, stamp).transform);
      } catch (const tf2::TransformException& e) {
        ++skipped;
        ++problems[std::string("tf (check --odom-frame ") + a.odom_frame + ", --base-frame " +
                   a.base_frame + ", /ptu/state): " + e.what()];
        return;
      }
      const CameraInfo lci_c = ros_conv::fromMsg(*p.lc), rci_c = ros_conv::fromMsg(*p.rc);
      cv::Mat rl, rr;
      std::string rect_err = rect_l.rectify(si.left, lci_c, &rl);
      if (rect_err.empty()) rect_err = rect_r.rectify(si.right, rci_c, &rr);
      if (!rect_err.empty()) {
        ++skipped;
        ++problems["camera_info: " + rect_err];
        return;
      }
      try {
        runPipeline(p, si, rl, rr, base_T_cam, odom_T_base);
      } catch (const std::exception& e) {
        // The core objects refuse what they cannot use; one bad frame never ends the run.
        ++skipped;
        ++problems[std::string("frame refused by the pipeline: ") + e.what()];
      }
    };

    in.forEach(topics, [&](const rosbag::MessageInstance& m) {
      const std::string& t = m.getTopic();
      if (std::find(copy.begin(), copy.end(), t) != copy.end()) {
        if (t == "/tf" || t == "/tf_static") {
          // Copied without the transforms tf would not take (the output holds no NaN).
          auto tfm = in.as<tf2_msgs::TFMessage>(m);
          if (!tfm) return;
          tf2_msgs::TFMessage clean;
          for (const auto& x : tfm->transforms)
            if (transformProblem(x, t == "/tf_static").empty()) clean.transforms.push_back(x);
          if (clean.transforms.size() == tfm->transforms.size())
            out.write(t, m.getTime(), m, m.getConnectionHeader());
          else if (!clean.transforms.empty())
            out.write(t, m.getTime(), clean);
          return;
        }
        if (!a.tum_out.empty() && t == "/ground_truth/pose")
          if (auto gt = in.as<geometry_msgs::PoseStamped>(m)) {
            const Pose2 g = ros_conv::pose2FromPose(gt->pose);
            if (std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.theta))
              tum_truth.push_back({gt->header.stamp.toSec(), g});
          }
        out.write(t, m.getTime(), m, m.getConnectionHeader());
        return;
      }
      if (a.max_frames >= 0 && frames >= a.max_frames) return;
      ros::Time stamp;
      std::string frame;
      sensor_msgs::ImageConstPtr img;
      sensor_msgs::CameraInfoConstPtr ci;
      if (t == li || t == ri) {
        img = in.as<sensor_msgs::Image>(m);
        if (!img) return;
        stamp = img->header.stamp;
      } else {
        ci = in.as<sensor_msgs::CameraInfo>(m);
        if (!ci) return;
        stamp = ci->header.stamp;
      }
      if (stamp.isZero()) {
        ++skipped;
        ++problems[t + ": message with a zero stamp (header.stamp unset): skipped"];
        return;
      }
      const double ts = stamp.toSec();
      if (std::isfinite(last_seen) && ts + 1.0 < last_seen) {
        // The nodelets' reaction to a time jump: forget the fusion, search globally.
        ++time_jumps;
        std::fprintf(stderr,
                     "\nlocalize_bag: time jumped back by %.3f s on %s at bag time %.3f s (bag "
                     "played twice? clock jump?): fusion reset, searching globally\n",
                     last_seen - ts, t.c_str(), m.getTime().toSec() - t_begin);
        fuser.reset();
        localizer.requestGlobalLocalization();
        pending.clear();
        last_local = -std::numeric_limits<double>::infinity();
        last_seen = ts;
      } else {
        last_seen = std::isfinite(last_seen) ? std::max(last_seen, ts) : ts;
      }
      Pending& p = pending[stamp];
      if (img)
        (t == li ? p.l : p.r) = img;
      else
        (t == lci ? p.lc : p.rc) = ci;
      if (t == li) {
        p.segment = segmentIndexAt(m.getTime());
        p.bag_time = m.getTime();
      }
      if (p.l && p.r && p.lc && p.rc) {
        process(p);
        pending.erase(stamp);
        if (!a.quiet && frames % 20 == 0)
          std::fprintf(stderr, "\rlocalize_bag: %ld pairs, %ld poses, t = %.1f s of %.1f s   ",
                       frames, poses, m.getTime().toSec() - t_begin, duration);
      }
      // Frames whose partner never came are dropped once they are 1 s old.
      while (!pending.empty() && ts - pending.begin()->first.toSec() > 1.0) {
        ++skipped;
        ++problems["a left/right image or camera_info without its partner"];
        pending.erase(pending.begin());
      }
    });
    out.close();
    for (const auto& s : in.typeProblems()) ++problems[s];
    const double wall = ms(wall0, std::chrono::steady_clock::now()) / 1e3;
    auto median = [](std::vector<double> v) {
      if (v.empty()) return 0.0;
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    if (!a.quiet) std::fputc('\n', stderr);
    if (!a.tum_out.empty()) {
      std::sort(tum_truth.begin(), tum_truth.end(),
                [](const StampedPose2& x, const StampedPose2& y) { return x.t < y.t; });
      // The truth is recorded at every odometry and image stamp: one pose a stamp.
      tum_truth.erase(
          std::unique(tum_truth.begin(), tum_truth.end(),
                      [](const StampedPose2& x, const StampedPose2& y) { return x.t == y.t; }),
          tum_truth.end());
      writeTum(a.tum_out + "_estimate.tum", tum_estimate,
               "edgeloc localize_bag: /edgeloc/pose (map -> base_link) of " + a.bag);
      writeTum(a.tum_out + "_truth.tum", tum_truth,
               "edgeloc localize_bag: /ground_truth/pose of " + a.bag);
      std::fprintf(stderr,
                   "localize_bag: wrote %s_estimate.tum (%zu poses) and %s_truth.tum (%zu)\n",
                   a.tum_out.c_str(), tum_estimate.size(), a.tum_out.c_str(), tum_truth.size());
    }
    for (const auto& pr : problems)
      std::fprintf(stderr, "localize_bag: %ld x %s\n", pr.second, pr.first.c_str());
    std::string error;
    if (poses == 0 && !(a.perception_only && frames > 0)) {
      std::string top;
      long n = 0;
      for (const auto& pr : problems)
        if (pr.second > n) {
          n = pr.second;
          top = pr.first;
        }
      error = a.bag + ": no pose written (" + std::to_string(frames) + " stereo pairs processed" +
              (top.empty() ? std::string(")") : "; most frequent problem: " + top + ")");
      std::fprintf(stderr, "localize_bag: %s\n", error.c_str());
    }
    const auto& d = localizer.diagnostics();
    if (a.json) {
      std::string probs = "{";
      for (const auto& pr : problems)
        probs += (probs.size() > 1 ? ", " : "") + jsonString(pr.first) + ": " +
                 std::to_string(pr.second);
      probs += "}";
      char buf[1024];
      std::snprintf(
          buf, sizeof buf,
          "{\"frames\": %ld, \"skipped\": %ld, \"poses\": %ld, \"bag_duration_s\": %.3f, "
          "\"wall_s\": %.3f, \"realtime_factor\": %.2f, \"perception_ms_median\": %.3f, "
          "\"fusion_ms_median\": %.3f, \"localization_ms_median\": %.3f, \"lost_events\": %llu, "
          "\"global_searches\": %llu, \"outliers\": %llu, \"kidnaps\": %llu, \"time_jumps\": %ld, "
          "\"out_of_order\": %ld, \"invalid_poses\": %ld, \"dropped_transforms\": %ld, "
          "\"wrong_type_messages\": %zu, \"odometry_scale\": %.5f, "
          "\"odometry_scale_support_m\": %.2f, \"heading_offset_deg\": %.4f, ",
          frames, skipped, poses, duration, wall, duration / std::max(wall, 1e-9), median(t_perc),
          median(t_fuse), median(t_loc), static_cast<unsigned long long>(d.lost_events),
          static_cast<unsigned long long>(d.global_searches),
          static_cast<unsigned long long>(d.outliers), static_cast<unsigned long long>(d.kidnaps),
          time_jumps, out_of_order, invalid_poses, bad_transforms, in.wrongTypeCount(),
          localizer.odometryScale().scale(), localizer.odometryScale().support(),
          rad2deg(localizer.headingOffset().offset()));
      std::string j = std::string(buf) + "\"problems\": " + probs;
      if (!error.empty()) j += ", \"error\": " + jsonString("localize_bag: " + error);
      jout.print(j + "}");
    } else {
      std::printf("localize_bag: %ld stereo pairs (%ld skipped), %ld poses written to %s\n", frames,
                  skipped, poses, a.out.c_str());
      std::printf("  %.1f s of bag in %.1f s wall: %.1fx real time\n", duration, wall,
                  duration / std::max(wall, 1e-9));
      std::printf("  median per pair: perception %.2f ms, fusion %.3f ms, localization %.3f ms\n",
                  median(t_perc), median(t_fuse), median(t_loc));
      std::printf("  final state %s; lost events %llu, global searches %llu, time jumps %ld\n",
                  toString(localizer.state()), static_cast<unsigned long long>(d.lost_events),
                  static_cast<unsigned long long>(d.global_searches), time_jumps);
      std::printf(
          "  odometry scale %.4f (true m per odometry m, learnt on %.1f m of straight travel), "
          "heading offset %.3f deg (on %.1f m)\n",
          localizer.odometryScale().scale(), localizer.odometryScale().support(),
          rad2deg(localizer.headingOffset().offset()), localizer.headingOffset().support());
    }
    return error.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
}

}  // namespace edgeloc_tool_localize_bag

// localize_bag: the whole edgeloc pipeline on a recorded bag without a ROS master, as fast as it
// can, with the same core objects and parameter files the nodelets use (EdgeStereoProcessor,
// MapFuser, Localizer; launch/params/*.yaml). Images are rectified as image_proc does; the camera
// pose at each image stamp comes from the bag's tf and the pan-tilt joint states through the
// head geometry (as robot_state_publisher builds it from the URDF). The output bag carries the
// input's ground truth, odometry and tf beside the localizer's poses (/edgeloc/pose), map -> odom
// on /tf, diagnostics, and EdgeStereo's heading observations and local edge maps
// (/edgeloc/heading, /edgeloc/local_map), so `evaluate --bag result.bag` and
// `scripts/heading_report.py result.bag` score it alone.
#include <diagnostic_msgs/DiagnosticArray.h>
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
#include <cstdio>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "edgeloc/core/cli_args.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/map_source.h"
#include "edgeloc/core/perception_output.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/image_input.h"
#include "edgeloc/ros/msg_conversions.h"
#include "edgeloc/ros/options.h"

using namespace edgeloc;

namespace {

struct Args {
  std::string bag, out, map = "maps/mmw4f/map.yaml", calib = "calib/b21", params = "launch/params";
  std::string left = "/stereo/left", right = "/stereo/right", odom_frame = "odom",
              base_frame = "base_link";
  bool initial = false, json = false, quiet = false;
  Pose2 initial_pose;
  long max_frames = -1;
};

void usage() {
  std::puts(
      "usage: localize_bag --bag IN.bag --out RESULT.bag [options]\n"
      "Runs EdgeStereo, MapFusion and Localization (the nodelets' core objects) on a bag.\n"
      "  --map FILE        global map (map.yaml or world.yaml) [maps/mmw4f/map.yaml]\n"
      "  --calib DIR       head.yaml of the pan-tilt head [calib/b21]\n"
      "  --params DIR      edge_stereo.yaml, map_fusion.yaml, localization.yaml [launch/params]\n"
      "  --left NS --right NS  camera namespaces with image_raw and camera_info [/stereo/left, "
      "/stereo/right]\n"
      "  --initial X,Y,YAW initial pose [m, m, rad]; without it the localizer searches globally\n"
      "  --max-frames N    stop after N stereo pairs\n"
      "  --json            print the summary as one JSON object\n"
      "  --quiet           no progress line");
}

bool parse(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&](std::string* v) {
      if (i + 1 >= argc) throw std::invalid_argument(k + " needs a value");
      *v = argv[++i];
    };
    std::string v;
    if (k == "--help" || k == "-h") return false;
    if (k == "--bag")
      next(&a->bag);
    else if (k == "--out")
      next(&a->out);
    else if (k == "--map")
      next(&a->map);
    else if (k == "--calib")
      next(&a->calib);
    else if (k == "--params")
      next(&a->params);
    else if (k == "--left")
      next(&a->left);
    else if (k == "--right")
      next(&a->right);
    else if (k == "--max-frames") {
      next(&v);
      a->max_frames = static_cast<long>(parseNumber(k, v));
    } else if (k == "--json")
      a->json = true;
    else if (k == "--quiet")
      a->quiet = true;
    else if (k == "--initial") {
      next(&v);
      double x, y, t;
      if (std::sscanf(v.c_str(), "%lf,%lf,%lf", &x, &y, &t) != 3)
        throw std::invalid_argument("--initial needs X,Y,YAW, got '" + v + "'");
      a->initial = true;
      a->initial_pose = Pose2(x, y, t);
    } else
      throw std::invalid_argument("unknown option '" + k + "' (see --help)");
  }
  if (a->bag.empty() || a->out.empty()) throw std::invalid_argument("--bag and --out are required");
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

// Rectification as image_proc does it (cached per camera_info).
class Rectifier {
 public:
  cv::Mat rectify(const cv::Mat& raw, const CameraInfo& c) {
    if (!c.hasDistortion() && c.R.isIdentity(1e-12) &&
        (c.K - c.P.leftCols<3>()).cwiseAbs().maxCoeff() < 1e-9)
      return raw;
    if (map1_.empty() || raw.size() != size_) {
      cv::Matx33d K, R, P;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) {
          K(r, k) = c.K(r, k);
          R(r, k) = c.R(r, k);
          P(r, k) = c.P(r, k);
        }
      cv::initUndistortRectifyMap(K, c.D, R, P, raw.size(), CV_16SC2, map1_, map2_);
      size_ = raw.size();
    }
    cv::Mat out;
    cv::remap(raw, out, map1_, map2_, cv::INTER_LINEAR);
    return out;
  }

 private:
  cv::Mat map1_, map2_;
  cv::Size size_;
};

}  // namespace

int main(int argc, char** argv) {
  Args a;
  try {
    if (!parse(argc, argv, &a)) {
      usage();
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "localize_bag: %s\n", e.what());
    return 2;
  }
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
    const GlobalMap map = loadMapSource(a.map);
    Localizer localizer(map, lo);
    if (a.initial)
      localizer.setInitialPose(a.initial_pose, Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal());
    const HeadGeometry head = loadHeadYaml(a.calib + "/head.yaml");

    rosbag::Bag in(a.bag, rosbag::bagmode::Read);
    rosbag::View all(in);
    const double duration = (all.getEndTime() - all.getBeginTime()).toSec();
    // Pass 1: the whole tf tree of the run.
    tf2::BufferCore tf(ros::Duration(std::max(60.0, duration + 10.0)));
    const ros::Time t0 = all.getBeginTime();
    tf.setTransform(stamped(head.base_to_ptu, a.base_frame, "ptu_base_link", t0), "head", true);
    tf.setTransform(
        stamped(head.tilt_to_left_optical, "ptu_tilt_link", "left_camera_optical_frame", t0),
        "head", true);
    tf.setTransform(stamped(Eigen::Isometry3d(Eigen::Translation3d(head.baseline, 0, 0)),
                            "left_camera_optical_frame", "right_camera_optical_frame", t0),
                    "head", true);
    for (const rosbag::MessageInstance& m :
         rosbag::View(in, rosbag::TopicQuery({"/tf", "/tf_static", "/ptu/state"}))) {
      if (auto tfm = m.instantiate<tf2_msgs::TFMessage>()) {
        const bool is_static = m.getTopic() == "/tf_static";
        for (const auto& t : tfm->transforms) tf.setTransform(t, "bag", is_static);
      } else if (auto js = m.instantiate<sensor_msgs::JointState>()) {
        double pan = 0, tilt = 0;
        for (size_t i = 0; i < js->name.size() && i < js->position.size(); ++i) {
          if (js->name[i] == "ptu_pan") pan = js->position[i];
          if (js->name[i] == "ptu_tilt") tilt = js->position[i];
        }
        tf.setTransform(stamped(Eigen::Isometry3d(Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ())),
                                "ptu_base_link", "ptu_pan_link", js->header.stamp),
                        "ptu", false);
        tf.setTransform(
            stamped(head.pan_to_tilt * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()),
                    "ptu_pan_link", "ptu_tilt_link", js->header.stamp),
            "ptu", false);
      }
    }

    rosbag::Bag out(a.out, rosbag::bagmode::Write);
    out.setCompression(rosbag::compression::LZ4);
    const std::vector<std::string> copy = {"/ground_truth/pose", "/ground_truth/world",
                                           "/b21/odom",          "/tf",
                                           "/tf_static",         "/ptu/state"};
    const std::string li = a.left + "/image_raw", lci = a.left + "/camera_info",
                      ri = a.right + "/image_raw", rci = a.right + "/camera_info";
    std::vector<std::string> topics = copy;
    for (const auto& t : {li, lci, ri, rci}) topics.push_back(t);
    struct Pending {
      sensor_msgs::ImageConstPtr l, r;
      sensor_msgs::CameraInfoConstPtr lc, rc;
    };
    std::map<ros::Time, Pending> pending;
    Rectifier rect_l, rect_r;
    long frames = 0, skipped = 0, poses = 0;
    std::vector<double> t_perc, t_fuse, t_loc;
    const auto wall0 = std::chrono::steady_clock::now();
    auto ms = [](auto a0, auto a1) {
      return std::chrono::duration<double, std::milli>(a1 - a0).count();
    };
    std::map<std::string, long> problems;

    auto process = [&](const Pending& p) {
      StereoInput si;
      const std::string err = prepareStereoInput(p.l, p.lc, p.r, p.rc, &si);
      if (!err.empty()) {
        ++skipped;
        ++problems[err];
        return;
      }
      const ros::Time stamp = p.l->header.stamp;
      Eigen::Isometry3d base_T_cam;
      Pose2 odom_T_base;
      try {
        base_T_cam =
            tf2::transformToEigen(tf.lookupTransform(a.base_frame, p.l->header.frame_id, stamp));
        odom_T_base = ros_conv::pose2FromTransform(
            tf.lookupTransform(a.odom_frame, a.base_frame, stamp).transform);
      } catch (const tf2::TransformException& e) {
        ++skipped;
        ++problems[std::string("tf: ") + e.what()];
        return;
      }
      const CameraInfo lci_c = ros_conv::fromMsg(*p.lc), rci_c = ros_conv::fromMsg(*p.rc);
      const auto c0 = std::chrono::steady_clock::now();
      const EdgeStereoResult r = perception.process(
          rect_l.rectify(si.left, lci_c), rect_r.rectify(si.right, rci_c), si.stereo, base_T_cam);
      const auto c1 = std::chrono::steady_clock::now();
      t_perc.push_back(ms(c0, c1));
      if (!r.ok()) {
        ++skipped;
        ++problems[r.message];
        return;
      }
      ++frames;
      const double ts = stamp.toSec();
      const HeadingObs heading = toHeadingObs(r.heading, ts);
      const LocalMap local = toLocalMap(r, ts);
      out.write("/edgeloc/heading", stamp, ros_conv::toMsg(heading, p.l->header.frame_id));
      out.write("/edgeloc/local_map", stamp, ros_conv::toMsg(local, a.base_frame));
      fuser.addHeading(heading);
      fuser.addLocalMap(local, odom_T_base);
      if (fuser.mapsHeld() < min_maps) return;
      const MatureMap mature = fuser.mature();
      out.write("/edgeloc/mature_map", stamp, ros_conv::toMsg(mature, a.base_frame));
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
            {"rival_distance", std::to_string(res.rival_distance)}}) {
        kv.key = k;
        kv.value = v;
        s.values.push_back(kv);
      }
      d.status.push_back(s);
      out.write("/edgeloc/diagnostics", stamp, d);
      if (!res.pose_valid) return;
      geometry_msgs::PoseWithCovarianceStamped pm;
      pm.header.stamp = stamp;
      pm.header.frame_id = "map";
      pm.pose = ros_conv::toPoseWithCovariance(res.pose, res.covariance);
      out.write("/edgeloc/pose", stamp, pm);
      tf2_msgs::TFMessage tm;
      tm.transforms.push_back(stamped(res.map_to_odom.toIsometry(), "map", a.odom_frame, stamp));
      out.write("/tf", stamp, tm);
      ++poses;
    };

    for (const rosbag::MessageInstance& m : rosbag::View(in, rosbag::TopicQuery(topics))) {
      const std::string& t = m.getTopic();
      if (std::find(copy.begin(), copy.end(), t) != copy.end()) {
        out.write(t, m.getTime(), m, m.getConnectionHeader());
        continue;
      }
      if (a.max_frames >= 0 && frames >= a.max_frames) continue;
      ros::Time stamp;
      if (t == li || t == ri) {
        auto img = m.instantiate<sensor_msgs::Image>();
        stamp = img->header.stamp;
        (t == li ? pending[stamp].l : pending[stamp].r) = img;
      } else {
        auto ci = m.instantiate<sensor_msgs::CameraInfo>();
        stamp = ci->header.stamp;
        (t == lci ? pending[stamp].lc : pending[stamp].rc) = ci;
      }
      Pending& p = pending[stamp];
      if (p.l && p.r && p.lc && p.rc) {
        process(p);
        pending.erase(stamp);
        if (!a.quiet && frames % 20 == 0)
          std::fprintf(stderr, "\rlocalize_bag: %ld pairs, %ld poses, t = %.1f s of %.1f s   ",
                       frames, poses, (stamp - all.getBeginTime()).toSec(), duration);
      }
      // Frames whose partner never came are dropped once they are 1 s old.
      while (!pending.empty() && (stamp - pending.begin()->first).toSec() > 1.0) {
        ++skipped;
        ++problems["a left/right image or camera_info without its partner"];
        pending.erase(pending.begin());
      }
    }
    out.close();
    const double wall = ms(wall0, std::chrono::steady_clock::now()) / 1e3;
    auto median = [](std::vector<double> v) {
      if (v.empty()) return 0.0;
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    if (!a.quiet) std::fputc('\n', stderr);
    for (const auto& pr : problems)
      std::fprintf(stderr, "localize_bag: %ld frame(s) skipped: %s\n", pr.second, pr.first.c_str());
    const auto& d = localizer.diagnostics();
    if (a.json) {
      std::printf(
          "{\"frames\": %ld, \"skipped\": %ld, \"poses\": %ld, \"bag_duration_s\": %.3f, "
          "\"wall_s\": %.3f, \"realtime_factor\": %.2f, \"perception_ms_median\": %.3f, "
          "\"fusion_ms_median\": %.3f, \"localization_ms_median\": %.3f, \"lost_events\": %llu, "
          "\"global_searches\": %llu, \"outliers\": %llu, \"kidnaps\": %llu}\n",
          frames, skipped, poses, duration, wall, duration / std::max(wall, 1e-9), median(t_perc),
          median(t_fuse), median(t_loc), static_cast<unsigned long long>(d.lost_events),
          static_cast<unsigned long long>(d.global_searches),
          static_cast<unsigned long long>(d.outliers), static_cast<unsigned long long>(d.kidnaps));
    } else {
      std::printf("localize_bag: %ld stereo pairs (%ld skipped), %ld poses written to %s\n", frames,
                  skipped, poses, a.out.c_str());
      std::printf("  %.1f s of bag in %.1f s wall: %.1fx real time\n", duration, wall,
                  duration / std::max(wall, 1e-9));
      std::printf("  median per pair: perception %.2f ms, fusion %.3f ms, localization %.3f ms\n",
                  median(t_perc), median(t_fuse), median(t_loc));
      std::printf("  final state %s; lost events %llu, global searches %llu\n",
                  toString(localizer.state()), static_cast<unsigned long long>(d.lost_events),
                  static_cast<unsigned long long>(d.global_searches));
    }
    return poses > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "localize_bag: %s\n", e.what());
    return 1;
  }
}

// simulate: renders a scenario in a site's world and records a B21-like rosbag with ground truth.
// Needs no ROS master: the bag is written with the rosbag C++ API and simulated stamps.
// Topics (the bag contract, docs/simulator.md):
//   /stereo/{left,right}/image_raw (mono8), /stereo/{left,right}/camera_info, /b21/odom, /tf
//   (odom -> base_link), /tf_static (latched, once), /ptu/state, /ground_truth/pose,
//   /ground_truth/world (latched, once).
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/world.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/ros/image_input.h"
#include "edgeloc/sim/scenario.h"
#include "edgeloc/sim/simulator.h"
#include "edgeloc/tools/cli.h"
#include "edgeloc/tools/site_paths.h"

namespace fs = std::filesystem;
using namespace edgeloc;
using edgeloc::ros_conv::toPose;
using edgeloc::ros_conv::toTransform;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_simulate {

namespace {

constexpr double kEpoch = 1700000000.0;   // bag time of t = 0 [s]
constexpr double kImageLatency = 0.045;   // exposure -> message written [s]
constexpr double kOdomLatency = 0.004;    // [s]
constexpr double kExposurePhase = 0.033;  // first exposure after the first odometry sample [s]

const char* const kUsage =
    "Usage: simulate --world maps/<site>/world.yaml --scenario maps/<site>/scenarios/X.yaml\n"
    "                --out run.bag [--calib DIR] [--width W --height H] [--max-frames N]\n"
    "                [--seed S] [--realistic] [--reference-render] [--quiet]\n"
    "Renders the scenario's stereo pairs in the world and writes a rosbag with images,\n"
    "camera_info, odometry, tf, pan-tilt joint states and ground truth (no ROS master).\n"
    "  --calib DIR     left.yaml, right.yaml, head.yaml (default: <repo>/calib/b21, found\n"
    "                  from the world path maps/<site>/world.yaml)\n"
    "  --width/--height image size [px] (default: the calibration's, 640x480); the\n"
    "                  calibration is scaled and the scaled camera_info is recorded\n"
    "  --max-frames N  stop after N stereo frames (default: the whole scenario)\n"
    "  --seed S        override the scenario's seed\n"
    "  --supersample N samples per pixel axis, box-filtered like a sensor's pixel area\n"
    "                  (default 2; 1 puts every edge on a pixel boundary)\n"
    "  --realistic     the realistic profile (docs/simulator.md): the physical sensor model\n"
    "                  (shot/read noise, auto-exposure, motion blur, vignetting, L/R offset,\n"
    "                  sync jitter, dropped images), lens distortion recorded in camera_info\n"
    "                  when the calibration has none, a calibration error (+0.5 % baseline,\n"
    "                  0.3 deg head yaw) and odometry faults (wheel radius, bumps)\n"
    "  --reference-render  the renderer without its speed options (blending on, no back-face\n"
    "                  culling: the renderer before issue 14 item 4), for benchmarks\n";

ros::Time stampOf(double t) { return ros::Time(kEpoch + t); }

// camera_info from the calibration, through the package's one conversion seam.
sensor_msgs::CameraInfo toMsg(const CameraInfo& c, const std::string& frame, const ros::Time& t) {
  sensor_msgs::CameraInfo m = ros_conv::toMsg(c);
  m.header.stamp = t;
  m.header.frame_id = frame;
  return m;
}

sensor_msgs::ImagePtr toImage(const cv::Mat& img, const std::string& frame, const ros::Time& t) {
  auto m = boost::make_shared<sensor_msgs::Image>();
  m->header.stamp = t;
  m->header.frame_id = frame;
  m->height = static_cast<uint32_t>(img.rows);
  m->width = static_cast<uint32_t>(img.cols);
  m->encoding = "mono8";
  m->is_bigendian = 0;
  m->step = static_cast<uint32_t>(img.cols);
  m->data.resize(static_cast<size_t>(img.rows) * img.cols);
  for (int r = 0; r < img.rows; ++r)
    std::memcpy(&m->data[static_cast<size_t>(r) * img.cols], img.ptr(r),
                static_cast<size_t>(img.cols));
  return m;
}

geometry_msgs::TransformStamped tfOf(const Eigen::Isometry3d& T, const std::string& parent,
                                     const std::string& child, const ros::Time& t) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = t;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.transform = toTransform(T);
  return m;
}

/// Bag writes on a second thread (serialisation and LZ4 compression overlap rendering).
class BagWriter {
 public:
  explicit BagWriter(const std::string& path) {
    bag_.open(path, rosbag::bagmode::Write);
    bag_.setCompression(rosbag::compression::LZ4);
    thread_ = std::thread([this] { run(); });
  }
  ~BagWriter() { close(); }
  template <class M>
  void write(const std::string& topic, const ros::Time& t, const M& msg, bool latched = false) {
    auto m = boost::make_shared<M>(msg);
    push([this, topic, t, m, latched] {
      if (latched) {
        auto hdr = boost::make_shared<ros::M_string>();
        // rosbag stores a given connection header verbatim: it needs the type fields too.
        (*hdr)["type"] = ros::message_traits::datatype<M>();
        (*hdr)["md5sum"] = ros::message_traits::md5sum<M>();
        (*hdr)["message_definition"] = ros::message_traits::definition<M>();
        (*hdr)["topic"] = topic;
        (*hdr)["latching"] = "1";
        (*hdr)["callerid"] = "/simulate";
        bag_.write(topic, t, *m, hdr);
      } else {
        bag_.write(topic, t, *m);
      }
    });
  }
  void writeImage(const std::string& topic, const ros::Time& t, sensor_msgs::ImagePtr m) {
    push([this, topic, t, m] { bag_.write(topic, t, *m); });
  }
  void close() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> l(mu_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
    bag_.close();
    if (!error_.empty()) throw std::runtime_error(error_);
  }

 private:
  void push(std::function<void()> f) {
    std::unique_lock<std::mutex> l(mu_);
    full_.wait(l, [this] { return q_.size() < 400; });
    q_.push_back(std::move(f));
    cv_.notify_one();
  }
  void run() {
    for (;;) {
      std::function<void()> f;
      {
        std::unique_lock<std::mutex> l(mu_);
        cv_.wait(l, [this] { return done_ || !q_.empty(); });
        if (q_.empty()) return;
        f = std::move(q_.front());
        q_.pop_front();
      }
      full_.notify_one();
      try {
        f();
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> l(mu_);
        if (error_.empty()) error_ = std::string("bag write failed: ") + e.what();
      }
    }
  }
  rosbag::Bag bag_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_, full_;
  std::deque<std::function<void()>> q_;
  bool done_ = false;
  std::string error_;
};

}  // namespace

int run(int argc, char** argv) {
  std::string world_path, scenario_path, out_path, calib_dir;
  int width = 0, height = 0, supersample = sim::RenderOptions().supersample;
  long max_frames = -1;
  long seed = -1;
  bool quiet = false, realistic = false, reference_render = false;
  cli::Parser p("simulate", kUsage);
  p.value("--world", &world_path)
      .value("--scenario", &scenario_path)
      .value("--out", &out_path)
      .value("--calib", &calib_dir)
      .count("--width", &width, 0, 20000)
      .count("--height", &height, 0, 20000)
      .count("--supersample", &supersample, 1, 4)
      .count("--max-frames", &max_frames)
      .count("--seed", &seed, 0, 1e18)
      .flag("--realistic", &realistic)
      .flag("--reference-render", &reference_render)
      .flag("--quiet", &quiet);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (world_path.empty() || scenario_path.empty() || out_path.empty())
      throw std::invalid_argument("--world, --scenario and --out are required");
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  try {
    if (calib_dir.empty()) calib_dir = tools::defaultCalibDir(world_path);
    const World world = loadWorldYaml(world_path);
    sim::Scenario sc = sim::loadScenarioYaml(scenario_path);
    if (seed >= 0) sc.seed = static_cast<uint64_t>(seed);
    CameraInfo left = loadCameraInfoYaml(calib_dir + "/left.yaml");
    CameraInfo right = loadCameraInfoYaml(calib_dir + "/right.yaml");
    if (realistic) {
      sim::applyRealisticProfile(&sc);
      left = sim::withLensDistortion(left);
      right = sim::withLensDistortion(right);
    }
    const HeadGeometry head = loadHeadYaml(calib_dir + "/head.yaml");
    sim::SimulatorOptions so;
    so.render.width = width > 0 ? width : left.width;
    so.render.height = height > 0 ? height : left.height;
    so.render.supersample = supersample;
    if (reference_render) {
      so.render.cull_back_faces = false;
      so.render.opaque_no_blend = false;
      so.render.grey_target = false;
    }
    so.scene.seed = sc.seed;
    const auto t_build = std::chrono::steady_clock::now();
    sim::Simulator simr(world, sc, left, right, head, so);
    const std::string wall_msg = sim::checkPathAgainstWalls(world, simr.path());
    if (!wall_msg.empty())
      std::cerr << "simulate: warning: scenario " << scenario_path << ": " << wall_msg << "\n";
    const double build_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_build).count();

    BagWriter bag(out_path);
    const ros::Time t0 = stampOf(0.0);
    // Latched, once: the static part of the head, and which world this is.
    tf2_msgs::TFMessage st;
    st.transforms.push_back(tfOf(head.base_to_ptu, "base_link", "ptu_base_link", t0));
    st.transforms.push_back(
        tfOf(head.tilt_to_left_optical, "ptu_tilt_link", "left_camera_optical_frame", t0));
    Eigen::Isometry3d lr = Eigen::Isometry3d::Identity();
    lr.translation().x() = head.baseline;
    st.transforms.push_back(
        tfOf(lr, "left_camera_optical_frame", "right_camera_optical_frame", t0));
    bag.write("/tf_static", t0, st, true);
    std_msgs::String wm;
    wm.data = (world.name.empty() ? std::string("unknown") : world.name) + " " +
              fs::absolute(world_path).lexically_normal().string();
    bag.write("/ground_truth/world", t0, wm, true);

    const double T = simr.duration();
    const double dt_odom = 1.0 / sc.odom_rate, dt_cam = 1.0 / sc.camera_rate;
    const long n_frames_total = static_cast<long>(std::floor((T - kExposurePhase) / dt_cam)) + 1;
    const long n_frames = max_frames >= 0 ? std::min(max_frames, n_frames_total) : n_frames_total;
    const double t_end = n_frames > 0 ? kExposurePhase + (n_frames - 1) * dt_cam : 0.0;
    long k_odom = 0, k_cam = 0, dropped = 0;
    const auto t_start = std::chrono::steady_clock::now();
    auto writeTruth = [&](const sim::SimState& s, const ros::Time& stamp) {
      geometry_msgs::PoseStamped gt;
      gt.header.stamp = stamp;
      gt.header.frame_id = "map";
      gt.pose = toPose(s.truth.pose);
      bag.write("/ground_truth/pose", stamp, gt);
    };
    while (true) {
      const double to = k_odom * dt_odom, tc = kExposurePhase + k_cam * dt_cam;
      const bool odom_next = to <= tc || k_cam >= n_frames;
      const double t = odom_next ? to : tc;
      if (t > t_end + 1e-9 && k_cam >= n_frames) break;
      const ros::Time stamp = stampOf(t);
      if (odom_next) {
        const sim::SimState s = simr.advance(t);
        const ros::Time wt = stampOf(t + kOdomLatency);
        nav_msgs::Odometry od;
        od.header.stamp = stamp;
        od.header.frame_id = "odom";
        od.child_frame_id = "base_link";
        od.pose.pose = toPose(s.odom);
        od.pose.covariance[0] = s.odom_cov_diag.x();
        od.pose.covariance[7] = s.odom_cov_diag.y();
        od.pose.covariance[14] = 1e6;  // z, roll, pitch: not measured by a planar base
        od.pose.covariance[21] = 1e6;
        od.pose.covariance[28] = 1e6;
        od.pose.covariance[35] = s.odom_cov_diag.z();
        od.twist.twist.linear.x = s.odom_v;
        od.twist.twist.angular.z = s.odom_w;
        od.twist.covariance[0] = 1e-4 + 0.01 * s.odom_v * s.odom_v;
        od.twist.covariance[7] = 1e-6;
        od.twist.covariance[14] = od.twist.covariance[21] = od.twist.covariance[28] = 1e6;
        od.twist.covariance[35] = 1e-4 + 0.01 * s.odom_w * s.odom_w;
        bag.write("/b21/odom", wt, od);
        tf2_msgs::TFMessage tf;
        tf.transforms.push_back(tfOf(s.odom.toIsometry(), "odom", "base_link", stamp));
        bag.write("/tf", wt, tf);
        sensor_msgs::JointState js;
        js.header.stamp = stamp;
        js.name = {"ptu_pan", "ptu_tilt"};
        js.position = {s.truth.pan, s.truth.tilt};
        js.velocity = {s.truth.pan_rate, s.truth.tilt_rate};
        bag.write("/ptu/state", wt, js);
        writeTruth(s, stamp);
        ++k_odom;
      } else {
        const sim::SimFrame f = simr.frame(t);
        const ros::Time wt = stampOf(t + kImageLatency);
        // A dropped image is not written (nor its camera_info), as a lost frame of a driver.
        // Both are stamped with the pair's trigger time, as a stereo driver does: the sync
        // jitter is in the right camera's exposure (f.right_delay), not in its stamp.
        auto writeCamera = [&](const cv::Mat& img, const std::string& ns, const CameraInfo& info,
                               const std::string& frame) {
          if (img.empty()) {
            ++dropped;
            return;
          }
          bag.writeImage(ns + "/image_raw", wt, toImage(img, frame, stamp));
          bag.write(ns + "/camera_info", wt, toMsg(info, frame, stamp));
        };
        writeCamera(f.left, "/stereo/left", simr.leftInfo(), "left_camera_optical_frame");
        writeCamera(f.right, "/stereo/right", simr.rightInfo(), "right_camera_optical_frame");
        writeTruth(f.state, stamp);
        ++k_cam;
        if (!quiet && (k_cam % 10 == 0 || k_cam == n_frames)) {
          const double el =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
          std::fprintf(stderr,
                       "\r[simulate] frame %ld/%ld  t = %.1f/%.1f s  %.1f stereo frames/s   ",
                       k_cam, n_frames, t, t_end, k_cam / std::max(1e-9, el));
        }
      }
    }
    bag.close();
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (!quiet) std::fprintf(stderr, "\n");
    std::printf(
        "simulate: wrote %s: %ld stereo frames, %ld odometry samples, %.1f s of %s (%s); "
        "scene %.2f s, frames %.2f s = %.1f stereo frames/s%s\n",
        out_path.c_str(), k_cam, k_odom, t_end, sc.name.c_str(), world.name.c_str(), build_s, el,
        k_cam / std::max(1e-9, el),
        realistic
            ? (std::string("; realistic profile, ") + std::to_string(dropped) + " images dropped")
                  .c_str()
            : "");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "simulate: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace edgeloc_tool_simulate

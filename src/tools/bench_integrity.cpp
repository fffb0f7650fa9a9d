// bench_integrity: the localization-integrity benchmark of issue 12. For every selected scenario
// of every site under maps/ it renders the bag once into a cache (simulate), derives perturbed
// global maps from the site's world (make_map: survey noise, missing and spurious edges, several
// seeds), runs the whole pipeline on each (localize_bag, as subprocesses, --jobs in parallel)
// and scores the result bags with the ROS-free metrics of core/integrity_metrics.h: mean / max
// error, seconds of wrong pose while tracking, false kidnaps, wrong commits, poses outside their
// own 3 sigma, lost cycles.
//
//   bench_integrity [--site mmw4f] [--scenario hallway_people] [--cells exact,combined]
//                   [--seeds 2] [--jobs 2] [--json]
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "edgeloc/core/integrity_metrics.h"
#include "edgeloc/ros/conversions.h"
#include "edgeloc/sim/scenario.h"
#include "edgeloc/tools/cli.h"

namespace fs = std::filesystem;
using namespace edgeloc;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_bench_integrity {

namespace {

struct Cell {
  std::string name;
  double noise = 0.0, missing = 0.0, extra = 0.0;
  bool exact() const { return noise == 0.0 && missing == 0.0 && extra == 0.0; }
};

const std::vector<Cell>& allCells() {
  static const std::vector<Cell> cells = {
      {"exact", 0.0, 0.0, 0.0},     {"noise1cm", 0.01, 0.0, 0.0},   {"noise2cm", 0.02, 0.0, 0.0},
      {"missing5", 0.0, 0.05, 0.0}, {"missing10", 0.0, 0.10, 0.0},  {"extra5", 0.0, 0.0, 0.05},
      {"extra10", 0.0, 0.0, 0.10},  {"combined", 0.01, 0.05, 0.05}, {"harsh", 0.02, 0.10, 0.10},
  };
  return cells;
}

struct Args {
  std::string maps = "maps", cache = "build/integrity_cache", bin, calib = "calib/b21",
              params = "launch/params";
  std::vector<std::string> sites, scenarios, cells;
  int seeds = 2, jobs = 1;
  long max_frames = -1;
  bool json = false, keep = false, list = false, per_run = false;
  std::string json_out;  ///< also write the JSON object here
  std::string score;     ///< score this one result bag and exit
};

const char* const kUsage =
    "usage: bench_integrity [options]   (run from the repository root)\n"
    "Renders every selected scenario once (simulate, cached), derives perturbed maps from the\n"
    "site's world (make_map), runs localize_bag on each and prints per cell: mean / max error,\n"
    "max heading error, seconds of wrong pose (error > 0.5 m while 'tracking'), false kidnaps,\n"
    "wrong commits (commit / recovery / switch onto a pose > 0.5 m off), the fraction of poses\n"
    "outside their own 3 sigma, lost cycles (error > 0.3 m). Definitions:\n"
    "include/edgeloc/core/integrity_metrics.h, docs/integrity.md.\n"
    "  --site NAME        a site under --maps (repeatable or comma list) [every site]\n"
    "  --scenario NAME    a scenario name or SITE/NAME (repeatable or comma list) [every one]\n"
    "  --cells LIST       comma list of cells [every cell]:\n"
    "                     exact, noise1cm, noise2cm, missing5, missing10, extra5, extra10,\n"
    "                     combined (1 cm + 5 % missing + 5 % extra),\n"
    "                     harsh (2 cm + 10 % missing + 10 % extra)\n"
    "  --seeds N          map perturbation seeds 1..N per perturbed cell [2] (exact: one run)\n"
    "  --jobs N           renders and localize_bag runs in parallel [1]\n"
    "  --cache DIR        bags, maps and run results [build/integrity_cache]\n"
    "  --maps DIR         the sites [maps]\n"
    "  --bin DIR          simulate, make_map, localize_bag [the directory of this program]\n"
    "  --calib DIR        [calib/b21]    --params DIR  [launch/params]\n"
    "  --max-frames N     localize only the first N stereo pairs (quick checks)\n"
    "  --per-run          also print one row per run\n"
    "  --keep             keep the result bags (cache/runs/...) after scoring\n"
    "  --list             print the runs that would be made and exit\n"
    "  --json             print one JSON object (runs, scenario cells, cells)\n"
    "  --json-out FILE    write that JSON object to FILE as well (with the tables printed)\n"
    "  --score BAG        only score one localize_bag result bag (its metrics as JSON), exit\n";

std::vector<std::string> splitList(const std::string& v) {
  std::vector<std::string> out;
  std::stringstream ss(v);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// Declares the options into `p` and parses; false when --help was printed.
bool parse(edgeloc::cli::Parser& p, int argc, char** argv, Args* a) {
  auto into = [](std::vector<std::string>* out) {
    return [out](const std::string& v) {
      for (const auto& s : splitList(v)) out->push_back(s);
    };
  };
  p.list("--site", into(&a->sites))
      .list("--scenario", into(&a->scenarios))
      .list("--cells", into(&a->cells))
      .count("--seeds", &a->seeds, 1, 100000)
      .count("--jobs", &a->jobs, 1, 1024)
      .count("--max-frames", &a->max_frames)
      .value("--cache", &a->cache)
      .value("--maps", &a->maps)
      .value("--bin", &a->bin)
      .value("--calib", &a->calib)
      .value("--params", &a->params)
      .json(&a->json)
      .value("--json-out", &a->json_out)
      .flag("--keep", &a->keep)
      .flag("--list", &a->list)
      .flag("--per-run", &a->per_run)
      .value("--score", &a->score);
  if (!p.parse(argc, argv)) return false;
  for (const auto& c : a->cells) {
    const auto& all = allCells();
    if (std::none_of(all.begin(), all.end(), [&](const Cell& x) { return x.name == c; }))
      throw std::invalid_argument("--cells: unknown cell '" + c + "'");
  }
  return true;
}

std::string quote(const std::string& s) {
  std::string o = "'";
  for (const char c : s) {
    if (c == '\'')
      o += "'\\''";
    else
      o += c;
  }
  return o + "'";
}

// Runs `cmd` with /bin/sh; returns its exit status (-1: killed or not run) and the CPU time
// (user + system) of the shell and everything it waited for [s].
int runShell(const std::string& cmd, double* cpu_s) {
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  if (wait4(pid, &status, 0, &ru) < 0) return -1;
  *cpu_s =
      ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct Scenario {
  std::string site, name;
  fs::path world, file;
  bool start_known = true;
  Pose2 start;
  bool kidnap = false;
  double kidnap_time = 0.0;
};

struct Run {
  const Scenario* sc = nullptr;
  Cell cell;
  int seed = 0;  // 0: the exact map
  fs::path map, bag, result, log;
  // Results.
  bool ok = false;
  std::string error;
  IntegrityResult metrics;
  double wall_s = 0.0, cpu_s = 0.0, bag_s = 0.0, realtime_factor = 0.0,
         localization_ms_median = 0.0;
};

std::string label(const Run& r) { return r.sc->site + "/" + r.sc->name; }

double jsonField(const std::string& text, const std::string& key) {
  const std::regex re("\"" + key + "\": *([-0-9.eE+]+)");
  std::smatch m;
  if (std::regex_search(text, m, re)) return std::stod(m[1]);
  return std::numeric_limits<double>::quiet_NaN();
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string lastLines(const fs::path& p, int n) {
  std::vector<std::string> lines;
  std::ifstream in(p);
  std::string l;
  while (std::getline(in, l)) {
    lines.push_back(l);
    if (static_cast<int>(lines.size()) > n) lines.erase(lines.begin());
  }
  std::string o;
  for (const auto& x : lines) o += "    " + x + "\n";
  return o;
}

// The metrics of one localize_bag result bag.
IntegrityResult scoreResultBag(const fs::path& path, const IntegrityOptions& opt) {
  rosbag::Bag bag(path.string(), rosbag::bagmode::Read);
  Trajectory2 truth;
  std::vector<IntegrityCycle> cycles;
  std::vector<IntegrityPose> poses;
  std::map<double, Pose2> map_to_odom;
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery({"/ground_truth/pose", "/edgeloc/diagnostics",
                                             "/edgeloc/pose", "/tf"}))) {
    const std::string& t = m.getTopic();
    if (t == "/ground_truth/pose") {
      if (auto p = m.instantiate<geometry_msgs::PoseStamped>())
        truth.push_back({p->header.stamp.toSec(), ros_conv::pose2FromPose(p->pose)});
    } else if (t == "/edgeloc/diagnostics") {
      if (auto d = m.instantiate<diagnostic_msgs::DiagnosticArray>()) {
        for (const auto& s : d->status) {
          if (s.name != "edgeloc: localization") continue;
          IntegrityCycle c;
          c.t = d->header.stamp.toSec();
          c.state = s.message;
          for (const auto& kv : s.values)
            if (kv.key == "message") c.message = kv.value;
          cycles.push_back(c);
        }
      }
    } else if (t == "/edgeloc/pose") {
      if (auto p = m.instantiate<geometry_msgs::PoseWithCovarianceStamped>()) {
        IntegrityPose q;
        q.t = p->header.stamp.toSec();
        q.pose = ros_conv::pose2FromPose(p->pose.pose);
        q.covariance = ros_conv::planarCovariance(p->pose);
        poses.push_back(q);
      }
    } else if (auto tf = m.instantiate<tf2_msgs::TFMessage>()) {
      for (const auto& x : tf->transforms)
        if (x.header.frame_id == "map" && x.child_frame_id == "odom")
          map_to_odom[x.header.stamp.toSec()] = ros_conv::pose2FromTransform(x.transform);
    }
  }
  for (auto& q : poses) {
    auto it = map_to_odom.find(q.t);
    if (it != map_to_odom.end()) {
      q.has_map_to_odom = true;
      q.map_to_odom = it->second;
    }
  }
  const std::vector<double> kidnaps = detectTruthKidnaps(truth, opt);
  return computeIntegrity(truth, kidnaps, cycles, poses, opt);
}

// Runs fn(i) for i in [0, n) on `jobs` threads.
template <typename F>
void parallelFor(std::size_t n, int jobs, F fn) {
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < n;) fn(i);
    });
  for (auto& t : pool) t.join();
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string fmt(const char* f, double v) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return "never";
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void printHeader(const char* first) {
  std::printf("%-34s %-9s %4s %7s %7s %7s %7s %6s %6s %7s %7s %6s %6s %7s %7s\n", first, "cell",
              "runs", "mean_cm", "max_cm", "maxh_dg", "wrong_s", "f_kid", "w_com", "out3s_%",
              "oxcar_%", "lost", "lostst", "kid_rec", "kid_cov");
}

void printRow(const std::string& name, const std::string& cell, const IntegrityAggregate& a) {
  std::printf(
      "%-34s %-9s %4zu %7s %7s %7s %7s %6zu %6zu %7s %7s %6zu %6zu %7s %7s%s\n", name.c_str(),
      cell.c_str(), a.runs, fmt("%.1f", 100.0 * a.mean_position_error).c_str(),
      fmt("%.1f", 100.0 * a.max_position_error).c_str(),
      fmt("%.1f", rad2deg(a.max_heading_error)).c_str(), fmt("%.1f", a.wrong_pose_seconds).c_str(),
      a.false_kidnaps, a.wrong_commits, fmt("%.2f", 100.0 * a.fraction_outside_sigma).c_str(),
      fmt("%.2f", 100.0 * a.fraction_outside_sigma_uncarried).c_str(), a.lost_cycles,
      a.lost_state_cycles, fmt("%.1f", a.max_kidnap_recovery).c_str(),
      fmt("%.1f", a.max_kidnap_cover).c_str(),
      a.failed_runs ? ("  (" + std::to_string(a.failed_runs) + " failed)").c_str() : "");
}

}  // namespace

int run(int argc, char** argv) {
  Args a;
  edgeloc::cli::Parser p("bench_integrity", kUsage);
  try {
    if (!parse(p, argc, argv, &a)) return 0;
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  // With --json, stdout carries only the one JSON object (the result or {"error": ...}).
  edgeloc::cli::JsonStdout jout(p.jsonRequested());
  p.setJsonStdout(&jout);
  try {
    if (!a.score.empty()) {
      // One result bag (localize_bag --out, or a recording of the nodelets' topics) scored.
      if (!fs::exists(a.score)) throw std::runtime_error(a.score + ": no such file");
      const IntegrityResult r = scoreResultBag(a.score, IntegrityOptions());
      if (a.json) {
        jout.print(integrityJson(r));
      } else {
        std::printf("%s\n", integrityJson(r).c_str());
      }
      return 0;
    }
    if (a.bin.empty()) a.bin = fs::canonical("/proc/self/exe").parent_path().string();
    for (const char* tool : {"simulate", "make_map", "localize_bag"})
      if (!fs::exists(fs::path(a.bin) / tool))
        throw std::runtime_error(std::string("no ") + tool + " in " + a.bin + " (see --bin)");
    if (!fs::is_directory(a.maps))
      throw std::runtime_error(a.maps +
                               ": no such directory (run from the repository root or "
                               "give --maps)");

    // The scenarios.
    std::vector<Scenario> scenarios;
    std::vector<fs::path> site_dirs;
    for (const auto& d : fs::directory_iterator(a.maps))
      if (d.is_directory() && fs::exists(d.path() / "world.yaml") &&
          fs::is_directory(d.path() / "scenarios"))
        site_dirs.push_back(d.path());
    std::sort(site_dirs.begin(), site_dirs.end());
    std::set<std::string> matched_sites, matched_scenarios;
    for (const auto& sd : site_dirs) {
      const std::string site = sd.filename().string();
      if (!a.sites.empty() && std::find(a.sites.begin(), a.sites.end(), site) == a.sites.end())
        continue;
      matched_sites.insert(site);
      std::vector<fs::path> files;
      for (const auto& f : fs::directory_iterator(sd / "scenarios"))
        if (f.path().extension() == ".yaml") files.push_back(f.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        const std::string name = f.stem().string();
        if (!a.scenarios.empty()) {
          auto it = std::find_if(a.scenarios.begin(), a.scenarios.end(), [&](const std::string& s) {
            return s == name || s == site + "/" + name;
          });
          if (it == a.scenarios.end()) continue;
          matched_scenarios.insert(*it);
        }
        const sim::Scenario s = sim::loadScenarioYaml(f.string());
        Scenario sc;
        sc.site = site;
        sc.name = name;
        sc.world = sd / "world.yaml";
        sc.file = f;
        sc.start_known = s.start_known;
        sc.start = s.start;
        sc.kidnap = s.kidnap.enabled;
        sc.kidnap_time = s.kidnap.time;
        scenarios.push_back(sc);
      }
    }
    for (const auto& s : a.sites)
      if (!matched_sites.count(s)) throw std::runtime_error("--site " + s + ": no such site");
    for (const auto& s : a.scenarios)
      if (!matched_scenarios.count(s))
        throw std::runtime_error("--scenario " + s + ": no such scenario in the selected sites");
    if (scenarios.empty()) throw std::runtime_error("no scenario selected");

    std::vector<Cell> cells;
    for (const auto& c : allCells())
      if (a.cells.empty() || std::find(a.cells.begin(), a.cells.end(), c.name) != a.cells.end())
        cells.push_back(c);

    const fs::path cache(a.cache);
    std::vector<Run> runs;
    for (const auto& sc : scenarios)
      for (const auto& c : cells)
        for (int seed = c.exact() ? 0 : 1; seed <= (c.exact() ? 0 : a.seeds); ++seed) {
          Run r;
          r.sc = &sc;
          r.cell = c;
          r.seed = seed;
          const std::string tag = c.name + (seed ? "_s" + std::to_string(seed) : "");
          r.map = cache / "maps" / sc.site / (tag + ".yaml");
          r.bag = cache / "bags" / sc.site / (sc.name + ".bag");
          r.result = cache / "runs" / sc.site / sc.name / (tag + ".bag");
          r.log = cache / "runs" / sc.site / sc.name / (tag + ".log");
          runs.push_back(r);
        }
    if (a.list) {
      std::ostringstream os;  // --json: the same list as one object
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const Run& r = runs[i];
        if (!a.json)
          std::printf("%s %s seed %d%s\n", label(r).c_str(), r.cell.name.c_str(), r.seed,
                      fs::exists(r.bag) ? "" : " (bag to render)");
        os << (i ? ", " : "") << "{\"scenario\": \"" << label(r) << "\", \"cell\": \""
           << r.cell.name << "\", \"seed\": " << r.seed
           << ", \"bag_cached\": " << (fs::exists(r.bag) ? "true" : "false") << "}";
      }
      if (a.json) jout.print("{\"runs\": [" + os.str() + "]}");
      return 0;
    }
    const auto t_all = std::chrono::steady_clock::now();
    const std::string bin = a.bin + "/";

    // 1. Render the missing bags.
    std::vector<const Scenario*> to_render;
    for (const auto& sc : scenarios)
      if (!fs::exists(cache / "bags" / sc.site / (sc.name + ".bag"))) to_render.push_back(&sc);
    std::mutex io;
    std::map<std::string, double> render_s;
    parallelFor(to_render.size(), a.jobs, [&](std::size_t i) {
      const Scenario& sc = *to_render[i];
      const fs::path bag = cache / "bags" / sc.site / (sc.name + ".bag");
      fs::create_directories(bag.parent_path());
      const fs::path tmp = bag.string() + ".part", log = bag.string() + ".log";
      {
        std::lock_guard<std::mutex> l(io);
        std::fprintf(stderr, "bench_integrity: rendering %s/%s\n", sc.site.c_str(),
                     sc.name.c_str());
      }
      const auto t0 = std::chrono::steady_clock::now();
      const std::string cmd = quote(bin + "simulate") + " --world " + quote(sc.world.string()) +
                              " --scenario " + quote(sc.file.string()) + " --out " +
                              quote(tmp.string()) + " --quiet > " + quote(log.string()) + " 2>&1";
      double cpu = 0.0;
      const int rc = runShell(cmd, &cpu);
      std::lock_guard<std::mutex> l(io);
      if (rc == 0 && fs::exists(tmp)) {
        fs::rename(tmp, bag);
        render_s[sc.site + "/" + sc.name] = secondsSince(t0);
        std::fprintf(stderr, "bench_integrity: rendered %s/%s in %.0f s wall, %.0f s CPU\n",
                     sc.site.c_str(), sc.name.c_str(), secondsSince(t0), cpu);
      } else {
        std::fprintf(stderr, "bench_integrity: simulate failed for %s/%s (log %s):\n%s",
                     sc.site.c_str(), sc.name.c_str(), log.c_str(), lastLines(log, 5).c_str());
      }
    });

    // 2. The map variants (make_map is deterministic per seed: reused when present).
    std::set<std::string> made;
    for (const auto& r : runs) {
      if (made.count(r.map.string()) || fs::exists(r.map)) continue;
      made.insert(r.map.string());
      fs::create_directories(r.map.parent_path());
      std::ostringstream cmd;
      cmd << quote(bin + "make_map") << " --world " << quote(r.sc->world.string()) << " --out "
          << quote(r.map.string() + ".part");
      if (!r.cell.exact())
        cmd << " --survey-noise " << r.cell.noise << " --missing " << r.cell.missing << " --extra "
            << r.cell.extra << " --seed " << r.seed;
      cmd << " > /dev/null";
      double cpu = 0.0;
      if (runShell(cmd.str(), &cpu) != 0) throw std::runtime_error("make_map failed: " + cmd.str());
      fs::rename(r.map.string() + ".part", r.map);
    }

    // 3. localize_bag on every (scenario, map) and the metrics of its result.
    IntegrityOptions opt;
    std::atomic<std::size_t> done{0};
    parallelFor(runs.size(), a.jobs, [&](std::size_t i) {
      Run& r = runs[i];
      if (!fs::exists(r.bag)) {
        r.error = "no bag (rendering failed)";
        return;
      }
      fs::create_directories(r.result.parent_path());
      std::ostringstream cmd;
      cmd << quote(bin + "localize_bag") << " --bag " << quote(r.bag.string()) << " --out "
          << quote(r.result.string()) << " --map " << quote(r.map.string()) << " --calib "
          << quote(a.calib) << " --params " << quote(a.params) << " --json --quiet";
      if (r.sc->start_known) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " --initial %.6f,%.6f,%.6f", r.sc->start.x, r.sc->start.y,
                      r.sc->start.theta);
        cmd << buf;
      }
      if (a.max_frames >= 0) cmd << " --max-frames " << a.max_frames;
      const fs::path out = r.log.string() + ".json";
      cmd << " > " << quote(out.string()) << " 2> " << quote(r.log.string());
      const auto t0 = std::chrono::steady_clock::now();
      const int rc = runShell(cmd.str(), &r.cpu_s);
      r.wall_s = secondsSince(t0);
      const std::string js = readFile(out);
      r.realtime_factor = jsonField(js, "realtime_factor");
      r.bag_s = jsonField(js, "bag_duration_s");
      r.localization_ms_median = jsonField(js, "localization_ms_median");
      try {
        if (!fs::exists(r.result)) throw std::runtime_error("no result bag");
        // rosbag::Bag loads and unloads its encryptor plugins (class_loader) in its constructor
        // and destructor, which is not thread-safe: one bag open at a time.
        static std::mutex bag_mutex;
        std::lock_guard<std::mutex> bl(bag_mutex);
        r.metrics = scoreResultBag(r.result, opt);
        r.ok = true;
        if (rc != 0 && r.metrics.poses == 0) r.ok = false, r.error = "localize_bag: no pose";
      } catch (const std::exception& e) {
        r.error = e.what();
      }
      if (!a.keep) fs::remove(r.result);
      std::lock_guard<std::mutex> l(io);
      ++done;
      if (r.ok)
        std::fprintf(stderr,
                     "bench_integrity: [%zu/%zu] %s %s seed %d: %.1f s wall, %.1f s CPU for %.1f s "
                     "of bag, max %.2f m, wrong %.1f s, %zu false kidnaps, %zu wrong commits\n",
                     done.load(), runs.size(), label(r).c_str(), r.cell.name.c_str(), r.seed,
                     r.wall_s, r.cpu_s, r.bag_s, r.metrics.max_position_error,
                     r.metrics.wrong_pose_seconds, r.metrics.false_kidnaps,
                     r.metrics.wrong_commits);
      else
        std::fprintf(stderr, "bench_integrity: [%zu/%zu] %s %s seed %d FAILED: %s (log %s)\n%s",
                     done.load(), runs.size(), label(r).c_str(), r.cell.name.c_str(), r.seed,
                     r.error.c_str(), r.log.c_str(), lastLines(r.log, 5).c_str());
    });
    const double total_s = secondsSince(t_all);

    // Aggregates: per (scenario, cell) and per cell.
    std::vector<std::pair<std::string, std::string>> order;  // (scenario label, cell)
    std::map<std::pair<std::string, std::string>, IntegrityAggregate> per_sc;
    std::map<std::string, IntegrityAggregate> per_cell;
    double wall_sum = 0.0, cpu_sum = 0.0, bag_sum = 0.0;
    std::size_t wall_n = 0;
    for (const auto& r : runs) {
      const auto key = std::make_pair(label(r), r.cell.name);
      if (!per_sc.count(key)) order.push_back(key);
      if (r.ok) {
        per_sc[key].add(r.metrics);
        per_cell[r.cell.name].add(r.metrics);
        wall_sum += r.wall_s;
        cpu_sum += r.cpu_s;
        if (std::isfinite(r.bag_s)) bag_sum += r.bag_s;
        ++wall_n;
      } else {
        per_sc[key].addFailure();
        per_cell[r.cell.name].addFailure();
      }
    }

    if (a.json || !a.json_out.empty()) {
      std::ostringstream os;
      os << "{\"runs\": [";
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const Run& r = runs[i];
        os << (i ? ", " : "") << "{\"scenario\": \"" << label(r) << "\", \"cell\": \""
           << r.cell.name << "\", \"seed\": " << r.seed << ", \"ok\": " << (r.ok ? "true" : "false")
           << ", \"wall_s\": " << r.wall_s << ", \"cpu_s\": " << r.cpu_s
           << ", \"bag_s\": " << (std::isfinite(r.bag_s) ? std::to_string(r.bag_s) : "null")
           << ", \"realtime_factor\": "
           << (std::isfinite(r.realtime_factor) ? std::to_string(r.realtime_factor) : "null")
           << ", \"localization_ms_median\": "
           << (std::isfinite(r.localization_ms_median) ? std::to_string(r.localization_ms_median)
                                                       : "null");
        if (r.ok) os << ", \"metrics\": " << integrityJson(r.metrics);
        os << "}";
      }
      os << "], \"scenario_cells\": [";
      for (std::size_t i = 0; i < order.size(); ++i)
        os << (i ? ", " : "") << "{\"scenario\": \"" << order[i].first << "\", \"cell\": \""
           << order[i].second << "\", \"metrics\": " << integrityJson(per_sc[order[i]]) << "}";
      os << "], \"cells\": {";
      bool first = true;
      for (const auto& c : cells) {
        if (!per_cell.count(c.name)) continue;
        os << (first ? "" : ", ") << "\"" << c.name << "\": " << integrityJson(per_cell[c.name]);
        first = false;
      }
      os << "}, \"total_wall_s\": " << total_s
         << ", \"localize_wall_s_mean\": " << (wall_n ? wall_sum / wall_n : 0.0) << "}";
      if (!a.json_out.empty()) {
        std::ofstream f(a.json_out);
        f << os.str() << "\n";
        if (!f) throw std::runtime_error(a.json_out + ": cannot write");
      }
      if (a.json) {
        jout.print(os.str());
        return 0;
      }
    }

    std::printf(
        "columns: mean/max position error [cm], max heading error [deg], seconds of wrong pose\n"
        "(> 0.5 m while tracking), false kidnaps, wrong commits, %% of poses outside their own "
        "3 sigma,\nlost cycles (> 0.3 m), cycles in state lost, max kidnap recovery [s]\n\n");
    if (a.per_run) {
      printHeader("run");
      for (const auto& r : runs) {
        IntegrityAggregate one;
        if (r.ok)
          one.add(r.metrics);
        else
          one.addFailure();
        printRow(label(r) + (r.seed ? " s" + std::to_string(r.seed) : ""), r.cell.name, one);
      }
      std::printf("\n");
    }
    printHeader("scenario");
    for (const auto& k : order) printRow(k.first, k.second, per_sc[k]);
    std::printf("\n");
    printHeader("all selected scenarios");
    for (const auto& c : cells)
      if (per_cell.count(c.name)) printRow("all", c.name, per_cell[c.name]);
    std::printf(
        "\n%zu runs in %.0f s wall (%d jobs); localize_bag %.1f s wall per run on average, "
        "%.0f s CPU in all for %.0f s of bags (%.1fx real time per core)\n",
        runs.size(), total_s, a.jobs, wall_n ? wall_sum / wall_n : 0.0, cpu_sum, bag_sum,
        cpu_sum > 0 ? bag_sum / cpu_sum : 0.0);
    for (const auto& kv : render_s)
      std::printf("rendered %s in %.0f s\n", kv.first.c_str(), kv.second);
    return 0;
  } catch (const std::exception& e) {
    return p.error(edgeloc::cli::kExitFailed, e.what());
  }
}

}  // namespace edgeloc_tool_bench_integrity

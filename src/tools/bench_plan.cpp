// bench_plan: the quality of walls from a plan image (issue 16, item 3). For each site the walls
// of maps/<site>/map.yaml are rendered as a map_server plan (map_to_plan's core), written and
// read back as map_server YAML + PGM, imported (plan_to_map's core) and matched against the true
// faces: recall, precision, normal distance, angle. Variants: the plan as drawn, rotated, and
// with pixel noise. ROS-free; docs/mapping.md.
//   rosrun edgeloc bench_plan --maps maps [--json]
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/cli_args.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/plan_import.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;
namespace fs = std::filesystem;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_bench_plan {

namespace {

const char* const kUsage =
    "Usage: bench_plan [--maps DIR] [--site NAME ...] [options]\n"
    "Renders each site's walls (DIR/<site>/map.yaml) as a map_server plan, imports it with\n"
    "plan_to_map's extraction and matches the imported faces against the true ones. A true face\n"
    "is recovered when imported faces within --match-distance and 5 deg cover >= 90 % of it; an\n"
    "imported face is spurious when less than half of it lies on a true face. Distances are along\n"
    "the true face's normal (the largest over its covered points), over the recovered faces.\n"
    "Target (issue 16): every wall face within 2 cm; read here over the faces of at least 0.10 m\n"
    "(plan_to_map's --min-length: the 2-8 cm sides and fronts of frame trims are not extracted):\n"
    "all of them recovered, every recovered face within 2 cm.\n"
    "Options:\n"
    "  --maps DIR             the sites' directory (default maps)\n"
    "  --site NAME            a site (repeatable; default mmw4f, office_l, twin_wings)\n"
    "  --resolutions R,R      plan resolutions [m] (default 0.05,0.02)\n"
    "  --rotate-deg A         the rotated variant turns the building by A deg (default 3; 0: no\n"
    "                         rotated variant)\n"
    "  --noise P              the noisy variant flips each cell free <-> occupied with\n"
    "                         probability P (default 0.002; 0: no noisy variant)\n"
    "  --seed N               noise seed (default 1)\n"
    "  --match-distance D     matching distance [m] (default 0.05)\n"
    "  --work DIR             keep the plans written there (default: a temporary directory,\n"
    "                         removed at the end)\n"
    "  --list                 list the missed faces and those beyond 2 cm\n"
    "  --json                 print one JSON object on stdout\n"
    "  -h, --help             this text\n"
    "Exit status: 0 ok (also when the target is missed: see \"target_met\"), 1 input refused,\n"
    "2 bad arguments.\n";

struct Row {
  std::string site, variant;
  double resolution = 0;
  WallMatchResult m;
  std::size_t imported_walls = 0;
  double dominant_deg = 0;
  double ms = 0;
};

GlobalMap rotated(const GlobalMap& map, double angle) {
  const Eigen::Vector4d b = map.bounds();
  const Eigen::Vector2d c(0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3]));
  const double cs = std::cos(angle), sn = std::sin(angle);
  auto R = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d q = p - c;
    return Eigen::Vector2d(c.x() + cs * q.x() - sn * q.y(), c.y() + sn * q.x() + cs * q.y());
  };
  GlobalMap out = map;
  for (MapEdge& e : out.edges) e.p = R(e.p);
  for (MapWall& w : out.walls) {
    w.a = R(w.a);
    w.b = R(w.b);
  }
  return out;
}

std::string fixed(double v, int prec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

}  // namespace

int run(int argc, char** argv) {
  std::string maps_dir = "maps", work, resolutions = "0.05,0.02";
  std::vector<std::string> sites;
  double rotate_deg = 3.0, noise = 0.002, match_distance = 0.05;
  unsigned seed = 1;
  bool json = false, list = false;
  cli::Parser p("bench_plan", kUsage);
  p.value("--maps", &maps_dir)
      .list("--site", [&](const std::string& s) { sites.push_back(s); })
      .value("--resolutions", &resolutions)
      .number("--rotate-deg", &rotate_deg)
      .number("--noise", &noise)
      .count("--seed", &seed, 0, 4294967295.0)
      .number("--match-distance", &match_distance)
      .value("--work", &work)
      .flag("--list", &list)
      .json(&json);
  std::vector<double> res_list;
  try {
    if (!p.parse(argc, argv)) return 0;
    std::stringstream ss(resolutions);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const double r = parseNumber("--resolutions", cell);
      if (!(r > 0.0)) throw std::invalid_argument("--resolutions must be > 0 [m], got " + cell);
      res_list.push_back(r);
    }
    if (res_list.empty()) throw std::invalid_argument("--resolutions needs at least one value");
    if (!(noise >= 0.0 && noise < 0.5))
      throw std::invalid_argument("--noise must be in [0, 0.5), got " + p.get("--noise"));
    if (!(std::abs(rotate_deg) < 45.0))
      throw std::invalid_argument("--rotate-deg must be within (-45, 45) deg");
    if (!(match_distance > 0.0)) throw std::invalid_argument("--match-distance must be > 0 [m]");
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  if (sites.empty()) sites = {"mmw4f", "office_l", "twin_wings"};
  cli::JsonStdout jout(json);
  p.setJsonStdout(&jout);
  std::vector<Row> rows;
  bool own_work = false;
  try {
    if (work.empty()) {
      own_work = true;
      std::string tmpl = (fs::temp_directory_path() / "edgeloc_bench_plan_XXXXXX").string();
      if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary directory");
      work = tmpl;
    }
    WallMatchOptions mo;
    mo.max_distance = match_distance;
    for (const std::string& site : sites) {
      const std::string map_path = (fs::path(maps_dir) / site / "map.yaml").string();
      const GlobalMap map = loadGlobalMapYaml(map_path);
      if (map.walls.empty()) throw std::runtime_error(map_path + ": walls: the map has no walls");
      struct Variant {
        std::string name;
        double angle;
        double noise;
      };
      std::vector<Variant> variants = {{"as drawn", 0.0, 0.0}};
      if (rotate_deg != 0.0)
        variants.push_back(
            {"rotated " + fixed(rotate_deg, 1) + " deg", rotate_deg * M_PI / 180, 0});
      if (noise > 0.0) variants.push_back({"noise " + fixed(100 * noise, 1) + " %", 0.0, noise});
      for (const double r : res_list)
        for (const Variant& v : variants) {
          const auto t0 = std::chrono::steady_clock::now();
          const GlobalMap truth = v.angle != 0.0 ? rotated(map, v.angle) : map;
          PlanExportOptions eo;
          eo.resolution = r;
          OccupancyPlan plan = rasterisePlan(truth, eo);
          if (v.noise > 0.0) {
            std::mt19937 rng(seed);
            std::uniform_real_distribution<double> u(0.0, 1.0);
            for (int8_t& c : plan.cells)
              if (c != OccupancyPlan::kUnknown && u(rng) < v.noise)
                c = c == OccupancyPlan::kFree ? OccupancyPlan::kOccupied : OccupancyPlan::kFree;
          }
          std::string tag = site + "_" + fixed(r, 3) + "_" + std::to_string(rows.size());
          const std::string yaml = (fs::path(work) / tag / "plan.yaml").string();
          saveMapServerPlan(plan, yaml);
          const OccupancyPlan back = loadMapServerPlan(yaml);
          const PlanImportResult ir = extractWallFaces(back);
          Row row;
          row.site = site;
          row.variant = v.name;
          row.resolution = r;
          row.m = compareWalls(truth.walls, ir.walls, mo);
          row.imported_walls = ir.walls.size();
          row.dominant_deg = ir.dominant_angle * 180 / M_PI;
          row.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                       .count();
          rows.push_back(row);
          if (list) {
            for (std::size_t i : row.m.missed) {
              const MapWall& w = truth.walls[i];
              std::cerr << "  " << site << " " << r << " " << v.name << ": missed walls[" << i
                        << "] [" << w.a.x() << ", " << w.a.y() << "] -> [" << w.b.x() << ", "
                        << w.b.y() << "] (" << (w.b - w.a).norm() << " m)\n";
            }
            for (std::size_t i : row.m.spurious_faces) {
              const MapWall& w = ir.walls[i];
              std::cerr << "  " << site << " " << r << " " << v.name << ": spurious [" << w.a.x()
                        << ", " << w.a.y() << "] -> [" << w.b.x() << ", " << w.b.y() << "] ("
                        << (w.b - w.a).norm() << " m)\n";
            }
            for (std::size_t i = 0; i < truth.walls.size(); ++i) {
              if (!(row.m.face_distance[i] > 0.02)) continue;
              const MapWall& w = truth.walls[i];
              std::cerr << "  " << site << " " << r << " " << v.name << ": walls[" << i << "] ["
                        << w.a.x() << ", " << w.a.y() << "] -> [" << w.b.x() << ", " << w.b.y()
                        << "] (" << (w.b - w.a).norm() << " m) at " << row.m.face_distance[i]
                        << " m\n";
            }
          }
        }
    }
  } catch (const std::exception& e) {
    std::error_code ec;
    if (own_work && !work.empty()) fs::remove_all(work, ec);
    return p.error(cli::kExitFailed, e.what());
  }
  bool target_met = true;
  std::vector<std::pair<double, bool>> met_by_res;  // the plan as drawn, per resolution
  for (const double r : res_list) met_by_res.emplace_back(r, true);
  std::ostringstream table;
  table << "site        res[m]  variant          faces  recovered (>=0.1 m)   imported  spurious"
           "  dist max/median [cm]  >2cm  angle max[deg]  2cm target\n";
  std::vector<std::string> items;
  for (const Row& r : rows) {
    // Faces shorter than min_length (frame trims' sides, 2-8 cm) are not extracted by design:
    // the target is read over the faces the importer keeps.
    const bool met = r.m.recovered_long == r.m.true_long && r.m.max_distance <= 0.02;
    // The target is stated for the plan as drawn; the variants are reported beside it.
    if (r.variant == "as drawn") {
      target_met = target_met && met;
      for (auto& [res, ok] : met_by_res)
        if (res == r.resolution) ok = ok && met;
    }
    char line[400];
    std::snprintf(line, sizeof line,
                  "%-11s %-7.3f %-16s %5zu  %4zu %5.1f%% (%5.1f%%)   %6zu  %6zu     %5.2f / %5.2f"
                  "        %4zu  %8.2f        %s\n",
                  r.site.c_str(), r.resolution, r.variant.c_str(), r.m.true_faces, r.m.recovered,
                  100 * r.m.recall(), 100 * r.m.recallLong(), r.imported_walls, r.m.spurious,
                  100 * r.m.max_distance, 100 * r.m.median_distance, r.m.beyond_2cm,
                  r.m.max_angle * 180 / M_PI, met ? "met" : "MISSED");
    table << line;
    calib::Json j;
    j.add("site", r.site)
        .add("resolution", r.resolution)
        .add("variant", r.variant)
        .add("true_faces", static_cast<int>(r.m.true_faces))
        .add("recovered", static_cast<int>(r.m.recovered))
        .add("recall", r.m.recall())
        .add("true_faces_long", static_cast<int>(r.m.true_long))
        .add("recovered_long", static_cast<int>(r.m.recovered_long))
        .add("recall_long", r.m.recallLong())
        .add("imported", static_cast<int>(r.imported_walls))
        .add("spurious", static_cast<int>(r.m.spurious))
        .add("precision", r.m.precision())
        .add("max_distance", r.m.max_distance)
        .add("median_distance", r.m.median_distance)
        .add("beyond_2cm", static_cast<int>(r.m.beyond_2cm))
        .add("max_angle_deg", r.m.max_angle * 180 / M_PI)
        .add("dominant_angle_deg", r.dominant_deg)
        .add("target_met", met)
        .add("ms", r.ms);
    items.push_back(j.str());
  }
  if (json) {
    calib::Json by;
    for (const auto& [res, ok] : met_by_res) by.add(fixed(res, 3), ok);
    calib::Json j;
    j.add("maps", maps_dir)
        .add("match_distance", match_distance)
        .addRaw("cases", calib::jsonArray(items))
        .add("target_met", target_met)
        .addRaw("target_met_by_resolution", by.str());
    jout.print(j.str());
  } else {
    std::cout << table.str()
              << "bench_plan: 2 cm target (every face >= 0.10 m recovered, all within 2 cm, plan "
                 "as drawn, every site):";
    for (const auto& [res, ok] : met_by_res)
      std::cout << " " << fixed(res, 3) << " m " << (ok ? "met" : "missed") << ";";
    std::cout << (own_work ? std::string("\n") : " (plans in " + work + ")\n");
  }
  std::error_code ec;
  if (own_work) fs::remove_all(work, ec);
  return cli::kExitOk;
}

}  // namespace edgeloc_tool_bench_plan

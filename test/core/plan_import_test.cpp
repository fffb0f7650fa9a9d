// Floor plans (issue 16): wall faces from synthetic plans with known walls (a room, a corridor
// with a door gap, a rotated plan, a plain image), the map_server conventions (origin, row
// order, thresholds), export -> import round trips of the bundled sites, malformed inputs and
// options validation.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "edgeloc/core/plan_import.h"

using namespace edgeloc;
namespace fs = std::filesystem;

namespace {

std::string tempDir() {
  static std::string dir;
  if (dir.empty()) {
    char tmpl[] = "/tmp/edgeloc_plan_import_XXXXXX";
    dir = ::mkdtemp(tmpl);
  }
  return dir;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = tempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// A solid: a convex polygon (counter-clockwise). A cell is occupied when its centre is inside.
using Poly = std::vector<Eigen::Vector2d>;

bool inside(const Poly& p, const Eigen::Vector2d& q) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Eigen::Vector2d a = p[k], b = p[(k + 1) % p.size()];
    if ((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x() < 0) return false;
  }
  return true;
}

Poly rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Eigen::Vector2d rot(const Eigen::Vector2d& p, double a) {
  return {std::cos(a) * p.x() - std::sin(a) * p.y(), std::sin(a) * p.x() + std::cos(a) * p.y()};
}

// A plan of size [x0, x1] x [y0, y1] at resolution r: occupied inside `solids`, free inside
// `rooms` (and not in a solid), unknown elsewhere. `angle` rotates everything about the origin.
OccupancyPlan makePlan(double x0, double y0, double x1, double y1, double r,
                       const std::vector<Poly>& solids, const std::vector<Poly>& rooms,
                       double angle = 0.0) {
  OccupancyPlan p;
  p.resolution = r;
  p.origin = {x0, y0};
  p.width = static_cast<int>(std::lround((x1 - x0) / r));
  p.height = static_cast<int>(std::lround((y1 - y0) / r));
  p.cells.assign(static_cast<std::size_t>(p.width) * p.height, OccupancyPlan::kUnknown);
  p.source = "synthetic";
  for (int j = 0; j < p.height; ++j)
    for (int i = 0; i < p.width; ++i) {
      const Eigen::Vector2d c =
          rot(p.origin + Eigen::Vector2d((i + 0.5) * r, (j + 0.5) * r), -angle);
      bool solid = false, room = false;
      for (const Poly& s : solids) solid = solid || inside(s, c);
      for (const Poly& s : rooms) room = room || inside(s, c);
      if (solid)
        p.at(i, j) = OccupancyPlan::kOccupied;
      else if (room)
        p.at(i, j) = OccupancyPlan::kFree;
    }
  return p;
}

MapWall wall(double ax, double ay, double bx, double by, double angle = 0.0) {
  return {rot({ax, ay}, angle), rot({bx, by}, angle)};
}

// The inner faces of a room [0, 4] x [0, 3] (solid on the right walking a -> b: counter-
// clockwise around the free room).
std::vector<MapWall> roomFaces(double angle = 0.0) {
  return {wall(0, 3, 0, 0, angle), wall(4, 3, 0, 3, angle), wall(4, 0, 4, 3, angle),
          wall(0, 0, 4, 0, angle)};
}

std::vector<Poly> roomWalls() {
  const double t = 0.15;
  return {rect(-t, -t, 4 + t, 0), rect(-t, 3, 4 + t, 3 + t), rect(-t, 0, 0, 3),
          rect(4, 0, 4 + t, 3)};
}

void expectAllRecovered(const std::vector<MapWall>& truth, const PlanImportResult& r,
                        double max_dist, double max_angle_deg) {
  const WallMatchResult m = compareWalls(truth, r.walls);
  EXPECT_EQ(m.recovered, truth.size());
  EXPECT_EQ(m.spurious, 0u);
  EXPECT_EQ(r.walls.size(), truth.size());
  EXPECT_LE(m.max_distance, max_dist);
  EXPECT_LE(m.max_angle * 180.0 / M_PI, max_angle_deg);
  if (m.spurious || m.recovered != truth.size())
    for (const MapWall& w : r.walls)
      ADD_FAILURE() << "imported [" << w.a.transpose() << "] -> [" << w.b.transpose() << "]";
}

}  // namespace

TEST(PlanImport, RoomFacesOnTheCellBoundaries) {
  // Faces on cell edges (origin and walls on multiples of 0.05): recovered exactly, ends too.
  const OccupancyPlan plan = makePlan(-0.5, -0.5, 4.5, 3.5, 0.05, roomWalls(), {rect(0, 0, 4, 3)});
  const PlanImportResult r = extractWallFaces(plan);
  expectAllRecovered(roomFaces(), r, 1e-9, 1e-6);
  // Orientation: solid on the right of a -> b, as make_map writes walls.
  for (const MapWall& t : roomFaces()) {
    bool found = false;
    for (const MapWall& w : r.walls)
      found = found || ((w.a - t.a).norm() < 1e-9 && (w.b - t.b).norm() < 1e-9);
    EXPECT_TRUE(found) << "face [" << t.a.transpose() << "] -> [" << t.b.transpose() << "]";
  }
  EXPECT_NEAR(r.dominant_angle, 0.0, 1e-9);
}

TEST(PlanImport, FaceOffTheCellGridIsPlacedOnTheBoundaryNotACellCentre) {
  // The room's east wall face at x = 4.013 with 0.02 m cells: the cells whose centre lies in the
  // wall start at x = 4.02 (centre 4.03), so the boundary the plan shows is x = 4.02.
  std::vector<Poly> walls = roomWalls();
  walls[3] = rect(4.013, 0, 4.2, 3);
  walls[0] = rect(-0.15, -0.15, 4.2, 0);
  walls[1] = rect(-0.15, 3, 4.2, 3.15);
  const OccupancyPlan plan = makePlan(-0.5, -0.5, 4.5, 3.5, 0.02, walls, {rect(0, 0, 4.013, 3)});
  const PlanImportResult r = extractWallFaces(plan);
  bool found = false;
  for (const MapWall& w : r.walls)
    if (std::abs(w.a.x() - w.b.x()) < 1e-9 && w.a.x() > 3.9) {
      EXPECT_NEAR(w.a.x(), 4.02, 1e-9);
      found = true;
    }
  EXPECT_TRUE(found);
}

TEST(PlanImport, CorridorWithADoorGap) {
  // A corridor [0, 8] x [0, 2], walls 0.15 m; a 0.9 m doorway in the north wall at x in
  // [3, 3.9] opening into unknown space (its jambs are faces too).
  const double t = 0.15;
  const std::vector<Poly> solids = {rect(-t, -t, 8 + t, 0), rect(-t, 2, 3, 2 + t),
                                    rect(3.9, 2, 8 + t, 2 + t), rect(-t, 0, 0, 2),
                                    rect(8, 0, 8 + t, 2)};
  const std::vector<Poly> rooms = {rect(0, 0, 8, 2), rect(3, 2, 3.9, 2 + t)};
  const OccupancyPlan plan = makePlan(-0.5, -0.5, 8.5, 2.5, 0.05, solids, rooms);
  const std::vector<MapWall> truth = {
      wall(0, 2, 0, 0),   wall(3, 2, 0, 2), wall(3, 2 + t, 3, 2), wall(3.9, 2, 3.9, 2 + t),
      wall(8, 2, 3.9, 2), wall(8, 0, 8, 2), wall(0, 0, 8, 0)};
  const PlanImportResult r = extractWallFaces(plan);
  expectAllRecovered(truth, r, 1e-9, 1e-6);
  // The gap stays open: no face crosses the doorway.
  for (const MapWall& w : r.walls)
    EXPECT_FALSE(std::abs(w.a.y() - 2) < 1e-6 && std::abs(w.b.y() - 2) < 1e-6 &&
                 std::min(w.a.x(), w.b.x()) < 3.45 && std::max(w.a.x(), w.b.x()) > 3.45);
}

TEST(PlanImport, RotatedPlanSnapsToItsOwnAxes) {
  const double a = 7.0 * M_PI / 180.0;
  const OccupancyPlan plan =
      makePlan(-1.0, -0.5, 4.5, 4.0, 0.02, roomWalls(), {rect(0, 0, 4, 3)}, a);
  const PlanImportResult r = extractWallFaces(plan);
  EXPECT_NEAR(r.dominant_angle, a, 0.2 * M_PI / 180.0);
  EXPECT_EQ(r.snapped, r.walls.size());
  // A staircase boundary: faces within a cell (least squares over the cell edges), and their
  // ends within a few cells of the corners.
  expectAllRecovered(roomFaces(a), r, 0.02, 0.2);
}

TEST(PlanImport, PlainImageWithScaleAndOrigin) {
  // The room as a PNG (dark walls, white floor, grey outside), 0.05 m per pixel, lower-left
  // corner at (-0.5, -0.5): image row 0 is the top.
  const OccupancyPlan plan = makePlan(-0.5, -0.5, 4.5, 3.5, 0.05, roomWalls(), {rect(0, 0, 4, 3)});
  cv::Mat im(plan.height, plan.width, CV_8U);
  for (int j = 0; j < plan.height; ++j)
    for (int i = 0; i < plan.width; ++i)
      im.at<uint8_t>(plan.height - 1 - j, i) = plan.at(i, j) == OccupancyPlan::kOccupied ? 0
                                               : plan.at(i, j) == OccupancyPlan::kFree   ? 255
                                                                                         : 128;
  const std::string png = tempDir() + "/room.png";
  ASSERT_TRUE(cv::imwrite(png, im));
  PlanImageOptions io;
  io.resolution = 0.05;
  io.origin = {-0.5, -0.5};
  const OccupancyPlan loaded = loadPlanImage(png, io);
  EXPECT_EQ(loaded.cells, plan.cells);
  expectAllRecovered(roomFaces(), extractWallFaces(loaded), 1e-9, 1e-6);
  // negate: white walls on black.
  cv::Mat inv = 255 - im;
  const std::string png2 = tempDir() + "/room_negated.png";
  ASSERT_TRUE(cv::imwrite(png2, inv));
  io.negate = true;
  EXPECT_EQ(loadPlanImage(png2, io).cells, plan.cells);
}

TEST(PlanImport, MapServerConventions) {
  // A 3 x 2 PGM whose top-left pixel is black: it is cell (0, 1) (rows top-down), covering
  // x in [1, 1.1], y in [2.1, 2.2] with origin (1, 2) and 0.1 m cells. 205 is unknown, 254 free.
  cv::Mat im(2, 3, CV_8U, cv::Scalar(254));
  im.at<uint8_t>(0, 0) = 0;
  im.at<uint8_t>(1, 2) = 205;
  ASSERT_TRUE(cv::imwrite(tempDir() + "/tiny.pgm", im));
  const std::string yaml = write("tiny.yaml",
                                 "image: tiny.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\n"
                                 "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyPlan p = loadMapServerPlan(yaml);
  ASSERT_EQ(p.width, 3);
  ASSERT_EQ(p.height, 2);
  EXPECT_EQ(p.at(0, 1), OccupancyPlan::kOccupied);
  EXPECT_EQ(p.at(2, 0), OccupancyPlan::kUnknown);
  EXPECT_EQ(p.at(1, 1), OccupancyPlan::kFree);
  EXPECT_EQ(p.count(OccupancyPlan::kOccupied), 1u);
  EXPECT_NEAR((p.toMap(0, 1) - Eigen::Vector2d(1.0, 2.1)).norm(), 0.0, 1e-12);
  // MRPT reads the same file: cell (i, j) centred at xMin + (i + 0.5) r, as map_server and rviz.
  mrpt::maps::COccupancyGridMap2D g;
  ASSERT_TRUE(g.loadFromROSMapServerYAML(yaml));
  EXPECT_NEAR(g.idx2x(0), 1.05, 1e-5);
  EXPECT_NEAR(g.idx2y(1), 2.15, 1e-5);
  EXPECT_LT(g.getCell(0, 1), 0.25f);
  // An origin off the resolution's multiples: the plan keeps the YAML's origin exactly.
  const std::string off = write("tiny_off.yaml",
                                "image: tiny.pgm\nresolution: 0.1\norigin: [1.03, 2.0, 0.0]\n"
                                "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NEAR(loadMapServerPlan(off).origin.x(), 1.03, 1e-12);
  // MRPT 2.5.8's setSize rounds its limits to multiples of the resolution (1.03 -> 1.0, a 3 cm
  // shift): why loadMapServerPlan takes the geometry from the YAML, not from MRPT's grid.
  ASSERT_TRUE(g.loadFromROSMapServerYAML(off));
  EXPECT_NEAR(g.getXMin(), 1.0, 1e-5) << "MRPT no longer rounds the origin: update the comment";
  // An absolute image path (MRPT joins it to the YAML's directory) is read as well.
  const std::string abs_yaml =
      write("tiny_abs.yaml", "image: " + tempDir() +
                                 "/tiny.pgm\nresolution: 0.1\norigin: [1, 2, 0]\n"
                                 "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_EQ(loadMapServerPlan(abs_yaml).cells, p.cells);
}

TEST(PlanExport, RoundTripOfEveryBundledSite) {
  // map_to_plan -> plan_to_map on each site's map at 0.02 m: every face at least 0.10 m long
  // (the default min_length) recovered within 2 cm, nothing spurious; the YAML loads in MRPT.
  for (const std::string site : {"mmw4f", "office_l", "twin_wings"}) {
    SCOPED_TRACE(site);
    const GlobalMap map =
        loadGlobalMapYaml(std::string(EDGELOC_SOURCE_DIR) + "/maps/" + site + "/map.yaml");
    PlanExportOptions eo;
    eo.resolution = 0.02;
    const OccupancyPlan plan = rasterisePlan(map, eo);
    const std::string yaml = tempDir() + "/" + site + "/plan.yaml";
    const std::string pgm = saveMapServerPlan(plan, yaml);
    EXPECT_TRUE(fs::exists(pgm));
    mrpt::maps::COccupancyGridMap2D g;
    ASSERT_TRUE(g.loadFromROSMapServerYAML(yaml));
    EXPECT_EQ(static_cast<int>(g.getSizeX()), plan.width);
    EXPECT_EQ(static_cast<int>(g.getSizeY()), plan.height);
    const OccupancyPlan back = loadMapServerPlan(yaml);
    EXPECT_EQ(back.cells, plan.cells);
    EXPECT_NEAR((back.origin - plan.origin).norm(), 0.0, 1e-9);
    const PlanImportResult r = extractWallFaces(back);
    const WallMatchResult m = compareWalls(map.walls, r.walls);
    EXPECT_EQ(m.recovered_long, m.true_long)
        << m.true_long - m.recovered_long << " long faces missed";
    EXPECT_LE(m.max_distance, 0.02);
    // twin_wings: map walls[132] (x = 9.2) faces into the closed hollow between corridor D and
    // the atrium; its free space ends at the back of the atrium wall's band, which the import
    // reads as a face (x = 10.9) the map does not have.
    EXPECT_LE(m.spurious, site == "twin_wings" ? 1u : 0u);
  }
}

TEST(PlanImport, MalformedInputsAreNamed) {
  cv::Mat im(4, 4, CV_8U, cv::Scalar(254));
  ASSERT_TRUE(cv::imwrite(tempDir() + "/ok.pgm", im));
  const std::string good =
      "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n";
  struct Case {
    std::string name, text, expect;
  };
  const std::vector<Case> cases = {
      {"syntax.yaml", "image: [ok.pgm\n", "not valid YAML"},
      {"missing_image.yaml",
       "image: nothing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
       "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
       "nothing.pgm' does not exist"},
      {"no_image_key.yaml", "resolution: 0.05\norigin: [0, 0, 0]\n", "image: missing"},
      {"zero_res.yaml",
       "image: ok.pgm\nresolution: 0\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
       "free_thresh: 0.196\n",
       "resolution: must be > 0"},
      {"neg_res.yaml",
       "image: ok.pgm\nresolution: -0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
       "free_thresh: 0.196\n",
       "resolution: must be > 0"},
      {"word_res.yaml",
       "image: ok.pgm\nresolution: fine\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
       "free_thresh: 0.196\n",
       "resolution: must be a number, got 'fine'"},
      {"origin.yaml",
       "image: ok.pgm\nresolution: 0.05\norigin: 3\nnegate: 0\noccupied_thresh: 0.65\n"
       "free_thresh: 0.196\n",
       "origin: must be a list"},
      {"thresh.yaml",
       "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.2\n"
       "free_thresh: 0.6\n",
       "free_thresh: must be in [0, occupied_thresh"},
      {"negate.yaml",
       "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: maybe\n"
       "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
       "negate: must be 0 or 1"},
      {"raw.yaml", good + "mode: raw\n", "mode: 'raw' is not supported"},
      {"dup.yaml", good + "resolution: 0.1\n", "resolution: duplicate key"},
      {"not_image.yaml",
       "image: not_image.yaml\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
       "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
       "is not an image"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write(c.name, c.text);
    try {
      loadMapServerPlan(path);
      ADD_FAILURE() << "accepted";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
    }
  }
  EXPECT_THROW(loadMapServerPlan(tempDir() + "/no_such.yaml"), std::runtime_error);
  // An empty plan (all free) has no face.
  const OccupancyPlan empty = loadMapServerPlan(write("empty.yaml", good));
  try {
    extractWallFaces(empty);
    ADD_FAILURE() << "an empty plan was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no boundary between free and occupied"),
              std::string::npos)
        << e.what();
  }
  // A plain image with zero resolution, a missing plain image.
  PlanImageOptions io;
  io.resolution = 0.0;
  EXPECT_THROW(loadPlanImage(tempDir() + "/ok.pgm", io), std::invalid_argument);
  io.resolution = 0.05;
  EXPECT_THROW(loadPlanImage(tempDir() + "/none.png", io), std::runtime_error);
  // Export of a map without walls.
  GlobalMap none;
  none.name = "none";
  none.edges.push_back({{1, 1}, ""});
  EXPECT_THROW(rasterisePlan(none), std::invalid_argument);
}

TEST(PlanImport, OptionsValidation) {
  auto expectField = [](const auto& o, const std::string& field) {
    try {
      o.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  PlanImportOptions().validate();
  PlanImageOptions().validate();
  PlanExportOptions().validate();
  WallMatchOptions().validate();
  {
    PlanImportOptions o;
    o.despeckle_cells = -1;
    expectField(o, "despeckle_cells");
    o = {};
    o.fit_tolerance_cells = 0.0;
    expectField(o, "fit_tolerance_cells");
    o = {};
    o.snap_tolerance = M_PI / 2;
    expectField(o, "snap_tolerance");
    o = {};
    o.merge_offset_cells = NAN;
    expectField(o, "merge_offset_cells");
    o = {};
    o.merge_gap_cells = -1;
    expectField(o, "merge_gap_cells");
    o = {};
    o.min_length = -0.1;
    expectField(o, "min_length");
  }
  {
    PlanImageOptions o;
    o.resolution = 0.0;
    expectField(o, "resolution");
    o = {};
    o.occupied_thresh = 1.5;
    expectField(o, "occupied_thresh");
    o = {};
    o.free_thresh = 0.7;
    expectField(o, "free_thresh");
    o = {};
    o.origin.x() = INFINITY;
    expectField(o, "origin");
  }
  {
    PlanExportOptions o;
    o.resolution = -1;
    expectField(o, "resolution");
    o = {};
    o.wall_thickness = 0;
    expectField(o, "wall_thickness");
    o = {};
    o.margin = -1;
    expectField(o, "margin");
    o = {};
    o.free_band = NAN;
    expectField(o, "free_band");
  }
  {
    WallMatchOptions o;
    o.max_distance = 0;
    expectField(o, "max_distance");
    o = {};
    o.coverage = 1.5;
    expectField(o, "coverage");
  }
}

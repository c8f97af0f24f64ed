#include "scenario_maps.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace g2t::e2e {

runtime::OccupancyGrid rasterize(const TestScenario& s, double res, bool with_obstacles) {
  const int w = static_cast<int>(std::lround(s.width_m / res)), h = static_cast<int>(std::lround(s.height_m / res));
  std::vector<uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  for (int iy = 0; iy < h; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      bool occ = ix == 0 || iy == 0 || ix == w - 1 || iy == h - 1;
      const double x0 = s.origin_x_m + ix * res, y0 = s.origin_y_m + iy * res;
      for (const Box& b : with_obstacles ? s.obstacles : std::vector<Box>{}) {
        if (x0 < b.x1 && x0 + res > b.x0 && y0 < b.y1 && y0 + res > b.y0) occ = true;
      }
      cells[static_cast<std::size_t>(iy) * w + ix] = occ ? 1 : 0;
    }
  }
  return runtime::OccupancyGrid(w, h, res, s.origin_x_m, s.origin_y_m, std::move(cells));
}

test_support::CheckGrid toCheckGrid(const runtime::OccupancyGrid& g) {
  return {g.width(), g.height(), g.resolution(), g.originX(), g.originY(), g.cells()};
}

std::string writeScenarioFiles(const TestScenario& s, const runtime::OccupancyGrid& g, const std::string& dir) {
  const std::string base = dir + "/" + s.name;
  {
    std::ofstream pgm(base + ".pgm", std::ios::binary);
    pgm << "P5\n" << g.width() << " " << g.height() << "\n255\n";
    for (int row = 0; row < g.height(); ++row) {  // image row 0 is the top (largest y)
      const int iy = g.height() - 1 - row;
      for (int ix = 0; ix < g.width(); ++ix) pgm.put(static_cast<char>(g.occupied(ix, iy) ? 0 : 255));
    }
    if (!pgm) throw std::runtime_error("cannot write " + base + ".pgm");
  }
  {
    std::ofstream y(base + ".yaml");
    y << std::setprecision(17) << "image: " << s.name << ".pgm\nresolution: " << g.resolution() << "\norigin: ["
      << g.originX() << ", " << g.originY() << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  }
  auto pose = [](const Pose& p) {
    std::ostringstream os;
    os << std::setprecision(17) << "{x: " << p.x << ", y: " << p.y << ", heading: " << p.heading
       << ", steering: " << p.steering << "}";
    return os.str();
  };
  const std::string path = base + ".scenario.yaml";
  std::ofstream sc(path);
  sc << "name: " << s.name << "\nmap: " << s.name << ".yaml\nstart: " << pose(s.start) << "\ngoal: " << pose(s.goal)
     << "\n";
  if (!sc) throw std::runtime_error("cannot write " + path);
  return path;
}

std::vector<TestScenario> e2eScenarios() {
  std::vector<TestScenario> v;
  // A wall across the straight line: drive round its end and back onto the line. The map's origin is off
  // the lattice's cell corners (footprints rasterised, not mapped by symmetry).
  v.push_back({"wall_detour", 70.0, 40.0, -1.1, -0.6, {{30.0, -1.0, 32.0, 17.0}}, {6.0, 10.0, 0.0, 0.0},
               {50.0, 10.0, 0.0, 0.0}});
  // Reverse into a 4.5 m wide slot between two blocks.
  v.push_back({"reverse_slot", 60.0, 45.0, 0.0, 0.0, {{14.0, 0.0, 25.5, 15.0}, {30.0, 0.0, 41.5, 15.0}},
               {5.0, 30.0, 0.0, 0.0}, {27.75 - 0.25, 5.0, M_PI / 2, 0.0}});
  // Turn round a median strip: from heading 0 below it to heading pi above it.
  v.push_back({"u_turn", 80.0, 50.0, 0.0, 0.0, {{0.0, 17.0, 62.0, 21.0}}, {6.0, 11.0, 0.0, 0.0},
               {30.0, 27.0, M_PI, 0.0}});
  // A chicane: walls from the bottom and from the top, 50 m apart, leave 14 m gaps on alternate sides, so the
  // rig swings up and down through them, turning left and right next to the walls' ends. Its plan passes
  // close to the walls (E2ETight checks it), which is what makes the test catch a body drawn in the wrong
  // place: the bodies pass near obstacles while the articulation angles are far from zero.
  v.push_back({"chicane", 140.0, 30.0, 0.0, 0.0, {{30.0, 0.0, 32.0, 16.0}, {80.0, 14.0, 82.0, 30.0}},
               {4.0, 15.0, 0.0, 0.0}, {110.0, 15.0, 0.0, 0.0}});
  return v;
}

test_support::CheckGrid dilate(const test_support::CheckGrid& g, int cells) {
  test_support::CheckGrid out = g;
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (!g.blocked(ix, iy)) continue;
      for (int dy = -cells; dy <= cells; ++dy) {
        for (int dx = -cells; dx <= cells; ++dx) {
          const int x = ix + dx, y = iy + dy;
          if (x >= 0 && y >= 0 && x < g.width && y < g.height) out.occupied[static_cast<std::size_t>(y) * g.width + x] = 1;
        }
      }
    }
  }
  return out;
}

}  // namespace g2t::e2e

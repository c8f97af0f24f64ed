#pragma once
// Small planning problems the end-to-end tests generate: rectangular maps with a solid border and box
// obstacles, written as ROS map_server YAML + PGM and a scenario file for lattice-plan.
#include <ostream>
#include <string>
#include <vector>

#include "g2t/runtime/occupancy_grid.hpp"
#include "plan_check.hpp"
#include "temp_dir.hpp"

namespace g2t::e2e {

struct Box {
  double x0, y0, x1, y1;  ///< world m, x0 < x1, y0 < y1
};

struct Pose {
  double x, y, heading, steering;
};

struct TestScenario {
  std::string name;
  double width_m = 0, height_m = 0, origin_x_m = 0, origin_y_m = 0;
  std::vector<Box> obstacles;
  Pose start, goal;
};
/// gtest prints a parameter by name.
inline void PrintTo(const TestScenario& s, std::ostream* os) { *os << s.name; }

/// The grid of `s` at `resolution_m`: a one-cell occupied border, and (with_obstacles) every cell whose
/// square overlaps an obstacle's interior occupied.
runtime::OccupancyGrid rasterize(const TestScenario& s, double resolution_m = 0.25, bool with_obstacles = true);
test_support::CheckGrid toCheckGrid(const runtime::OccupancyGrid& g);

/// Writes NAME.pgm, NAME.yaml and NAME.scenario.yaml into `dir`; returns the scenario file's path.
std::string writeScenarioFiles(const TestScenario& s, const runtime::OccupancyGrid& g, const std::string& dir);

/// The scenarios of the end-to-end test: each needs its obstacles (planning without them is cheaper).
std::vector<TestScenario> e2eScenarios();

/// `g` with every occupied cell grown by `cells` cells in x and y (a square structuring element): a plan that
/// stays in free space on it keeps at least cells x resolution from every obstacle.
test_support::CheckGrid dilate(const test_support::CheckGrid& g, int cells);

/// A fresh directory, removed with its contents on destruction; path() as a string.
class TempDir : public g2t::testing::TempDir {
 public:
  TempDir() : g2t::testing::TempDir("g2t_e2e"), text_(g2t::testing::TempDir::path().string()) {}
  const std::string& path() const { return text_; }

 private:
  std::string text_;
};

}  // namespace g2t::e2e

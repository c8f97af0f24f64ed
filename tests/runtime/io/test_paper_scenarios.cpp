// The three paper scenarios in configs/scenarios load, have the documented sizes, a solid border, and
// free start and goal positions.
#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "io_test_support.hpp"

namespace g2t::io::test {
namespace {

struct PaperMap {
  const char* name;
  int width, height;
};

class PaperScenario : public ::testing::TestWithParam<PaperMap> {};

TEST_P(PaperScenario, MapAndScenarioAgree) {
  const PaperMap m = GetParam();
  const std::string dir = sourceDir() + "/configs/scenarios/";
  const Scenario s = loadScenario(dir + m.name + ".scenario.yaml");
  EXPECT_EQ(s.name, m.name);
  EXPECT_FALSE(s.description.empty());
  ASSERT_TRUE(s.reference.has_value());
  EXPECT_GT(s.reference->planning_time_ms, 0.0);
  EXPECT_GT(s.reference->expanded_edges, 0);

  const runtime::OccupancyGrid g = loadMap(s.map_path);
  EXPECT_EQ(g.width(), m.width);
  EXPECT_EQ(g.height(), m.height);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.25);
  EXPECT_DOUBLE_EQ(g.originX(), 0.0);
  EXPECT_DOUBLE_EQ(g.originY(), 0.0);
  for (int ix = 0; ix < g.width(); ++ix) {
    ASSERT_TRUE(g.occupied(ix, 0) && g.occupied(ix, g.height() - 1)) << "border gap at column " << ix;
  }
  for (int iy = 0; iy < g.height(); ++iy) {
    ASSERT_TRUE(g.occupied(0, iy) && g.occupied(g.width() - 1, iy)) << "border gap at row " << iy;
  }
  EXPECT_FALSE(g.occupiedAt(s.start.x, s.start.y)) << "start (" << s.start.x << ", " << s.start.y << ")";
  EXPECT_FALSE(g.occupiedAt(s.goal.x, s.goal.y)) << "goal (" << s.goal.x << ", " << s.goal.y << ")";
  // Not trivially empty: more than the border is occupied, and most of the map is free.
  std::size_t occupied = 0;
  for (uint8_t c : g.cells()) occupied += c != 0;
  const std::size_t border = 2 * static_cast<std::size_t>(g.width() + g.height()) - 4;
  EXPECT_GT(occupied, border);
  EXPECT_LT(occupied, g.cells().size() / 2);
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperScenario,
                         ::testing::Values(PaperMap{"open_area", 480, 400}, PaperMap{"reverse_parking", 480, 400},
                                           PaperMap{"parking_lot", 800, 440}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace g2t::io::test

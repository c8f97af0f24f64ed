// Plan SVG writer: structure of the document, direction colours, map rectangles merged, bad input rejected.
#include <cmath>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/plan_output.hpp"
#include "io_test_support.hpp"
#include "plan_fixture.hpp"

namespace g2t::io::test {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

runtime::OccupancyGrid openArea() { return loadMap(sourceDir() + "/configs/scenarios/open_area.yaml"); }

TEST(PlanSvg, BothDirectionsMapAndTitle) {
  TempDir dir;
  const model::VehicleParams veh;
  PlanReport r = syntheticPlan(veh, 50.0, 47.5, 0.0, {{0.25, 1, 30.0}, {-0.2, -1, 20.0}, {0.0, 1, 10.0}});
  r.scenario = "open_area <test>";
  const std::string p = dir.file("plan.svg");
  writePlanSvg(r, openArea(), veh, p);
  const std::string svg = readFile(p);
  ASSERT_EQ(svg.rfind("<svg", 0), 0u) << svg.substr(0, 80);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(count(svg, "<g"), count(svg, "</g>"));
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"forward\""), 2u);
  EXPECT_EQ(count(svg, "class=\"backward\""), 1u);
  EXPECT_NE(svg.find("stroke=\"#1864ab\""), std::string::npos);  // forward colour
  EXPECT_NE(svg.find("stroke=\"#e8590c\""), std::string::npos);  // backward colour
  EXPECT_NE(svg.find("open_area &lt;test&gt;"), std::string::npos);  // title, escaped
  EXPECT_NE(svg.find("found"), std::string::npos);
  EXPECT_NE(svg.find("cost 123.46"), std::string::npos);
  EXPECT_NE(svg.find("76.5 ms"), std::string::npos);
  EXPECT_NE(svg.find(" m</text>"), std::string::npos);  // scale bar label
  // The map's 0.25 m cells are merged: far fewer rectangles than occupied cells (the border alone is 1756).
  EXPECT_LT(count(svg, "<rect"), 200u);
  // Vehicle outlines every 8 m of trailer arc length (none within 4 m of the goal): 3 polygons per rig.
  const std::size_t group = svg.find("class=\"outlines\"");
  ASSERT_NE(group, std::string::npos);
  const std::string outlines = svg.substr(group, svg.find("</g>", group) - group);
  const double length = r.path.back().s;
  const std::size_t expected = static_cast<std::size_t>(std::floor((length - 4.0) / 8.0));
  EXPECT_EQ(count(outlines, "<polygon"), 3 * expected) << "path length " << length << " m";
  // Start rig, goal rig and goal box (dashed), two heading arrows.
  EXPECT_EQ(count(svg, "<polygon") - count(outlines, "<polygon"), 3u + 3u + 1u + 2u);
  EXPECT_EQ(count(svg, "stroke-dasharray=\"6 3\""), 1u);
}

TEST(PlanSvg, ForwardOnlyHasNoBackwardColourOnThePath) {
  TempDir dir;
  const model::VehicleParams veh;
  const PlanReport r = syntheticPlan(veh, 30.0, 30.0, 0.5, {{0.1, 1, 25.0}});
  writePlanSvg(r, openArea(), veh, dir.file("f.svg"));
  const std::string svg = readFile(dir.file("f.svg"));
  EXPECT_EQ(count(svg, "class=\"forward\""), 1u);
  EXPECT_EQ(count(svg, "class=\"backward\""), 0u);
}

TEST(PlanSvg, FailedPlanStillDrawsMapStartAndGoal) {
  TempDir dir;
  PlanReport r;
  r.status = "no_path";
  r.cost = std::nan("");
  r.start = {20, 30, 0, 0, 0, 0, 0};
  r.goal = {60, 85, -M_PI / 2, 0.2, 0.25, 0, 0};
  writePlanSvg(r, openArea(), model::VehicleParams{}, dir.file("n.svg"));
  const std::string svg = readFile(dir.file("n.svg"));
  EXPECT_NE(svg.find("no_path"), std::string::npos);
  EXPECT_NE(svg.find("cost n/a"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"forward\""), 0u);
  EXPECT_GE(count(svg, "<polygon"), 7u);  // two rigs + goal box
}

TEST(PlanSvg, RejectsBadInput) {
  TempDir dir;
  const model::VehicleParams veh;
  PlanReport r = syntheticPlan(veh, 30.0, 30.0, 0.0, {{0.1, 1, 5.0}});
  r.goal.steering = 1.2;  // no equilibrium
  EXPECT_THROW(writePlanSvg(r, openArea(), veh, dir.file("a.svg")), std::invalid_argument);
  r.goal.steering = 0.0;
  SvgOptions opt;
  opt.outline_spacing_m = 0.0;
  EXPECT_THROW(writePlanSvg(r, openArea(), veh, dir.file("b.svg"), opt), std::invalid_argument);
  EXPECT_THROW(writePlanSvg(r, openArea(), veh, dir.file("missing/c.svg")), OutputError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("a.svg")));
}

}  // namespace
}  // namespace g2t::io::test

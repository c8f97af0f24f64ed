// End to end: plans with a library the factory built (fixture e2e_library), through the Planner API and
// through lattice-plan, each judged by the independent checker (tests/support/plan_check.hpp): it
// re-simulates eq. (1) with its own RK4 from the start through every joint to the goal, checks the bounds
// of eq. (4) and the exact body rectangles against the map.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/wait.h>

#include "g2t/model/lattice.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"
#include "plan_check.hpp"
#include "plan_from_result.hpp"
#include "scenario_maps.hpp"

using namespace g2t;
using namespace g2t::e2e;
using test_support::checkPlan;
using test_support::PlanUnderTest;

namespace {

const schema::Library& library() {
  static const schema::Library lib = runtime::loadLibrary(G2T_E2E_LIBRARY);
  return lib;
}

/// What the Planner returned, in the checker's terms (lattice endpoints from their indices).
PlanUnderTest fromResult(const runtime::PlanResult& r) { return test_support::planFromResult(library().lattice, r); }

/// Planner options without a wall-clock limit (the result must not depend on the machine's load); the
/// expansion limit stays.
runtime::PlannerOptions options() {
  runtime::PlannerOptions o;
  o.limits.max_time_s = 1e9;
  return o;
}

runtime::PlanResult plan(runtime::Planner& planner, const runtime::OccupancyGrid& grid, const TestScenario& s) {
  return planner.plan(grid, runtime::ContinuousState{s.start.x, s.start.y, s.start.heading, s.start.steering},
                      runtime::ContinuousState{s.goal.x, s.goal.y, s.goal.heading, s.goal.steering});
}

/// Runs a command line; returns its exit status (-1 if it did not exit normally).
int run(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

class E2E : public ::testing::TestWithParam<TestScenario> {};

}  // namespace

TEST(E2ELibrary, IsARealFactoryLibrary) {
  const schema::Library& lib = library();
  EXPECT_EQ(lib.lattice.headingCount(), 16);
  EXPECT_EQ(lib.lattice.alphaCount(), 3);
  EXPECT_GT(lib.primitives.size(), 1000u);
  EXPECT_TRUE(lib.heuristic.has_value());
  std::size_t solved = 0;
  for (const auto& o : lib.ocps) solved += o.status == schema::OcpStatus::kSolved;
  EXPECT_EQ(solved, lib.ocps.size());
  EXPECT_GT(solved, 100u);
}

TEST(E2ELibrary, HeuristicTableStoresOneStartPerSymmetryOrbit) {
  // The factory's table (not a test helper's): one slab per D4 orbit of start (heading, alpha_e); a
  // reflection maps alpha_e index a to A - 1 - a (Phi is symmetric). 16 headings x 3: 7 orbits.
  const schema::Library& lib = library();
  ASSERT_TRUE(lib.heuristic.has_value());
  const schema::HeuristicTable& t = *lib.heuristic;
  const model::HeadingSet hs = lib.lattice.headingSet();
  const int A = lib.lattice.alphaCount();
  auto orbit = [&](int h, int a) {
    std::set<std::pair<int, int>> o;
    for (const auto& s : model::gridSymmetries()) o.insert({model::mapHeading(hs, s, h), s.reflects() ? A - 1 - a : a});
    return o;
  };
  ASSERT_EQ(t.start_heading.size(), t.start_alpha.size());
  EXPECT_EQ(t.start_heading.size(), 7u);
  std::set<std::pair<int, int>> covered;
  for (std::size_t i = 0; i < t.start_heading.size(); ++i) {
    for (const auto& e : orbit(t.start_heading[i], t.start_alpha[i])) {
      EXPECT_TRUE(covered.insert(e).second) << "start (" << e.first << ", " << e.second << ") in two slabs' orbits";
    }
  }
  EXPECT_EQ(covered.size(), static_cast<std::size_t>(hs.size() * A));  // every start is served by a slab
}

TEST_P(E2E, PlannerPlanIsDrivableAndCollisionFree) {
  const TestScenario& s = GetParam();
  runtime::Planner planner(library(), options());
  const runtime::OccupancyGrid grid = rasterize(s);
  const runtime::PlanResult r = plan(planner, grid, s);
  ASSERT_EQ(r.status, runtime::PlanStatus::kFound) << runtime::toString(r.status);
  EXPECT_EQ(r.start.offsets.position_m, 0.0);  // the scenarios are on the lattice
  EXPECT_EQ(r.goal.offsets.position_m, 0.0);
  const auto report = checkPlan(library(), toCheckGrid(grid), fromResult(r));
  EXPECT_TRUE(report.ok()) << report.summary();
  std::string ids;
  for (const auto& m : r.motions) ids += " " + std::to_string(m.primitive) + (m.direction == schema::Direction::kForward ? "+" : "-");
  std::printf("[ %s ] primitives%s; cost %.2f m, %zu expansions; checker %s\n", s.name.c_str(), ids.c_str(), r.cost,
              r.stats.expanded, report.summary().c_str());
}

TEST_P(E2E, ObstaclesMatter) {
  // Without its obstacles the same problem has a strictly cheaper plan that the checker rejects on the
  // real map: the obstacles are in the way of the free-space solution.
  const TestScenario& s = GetParam();
  runtime::Planner planner(library(), options());
  const runtime::OccupancyGrid grid = rasterize(s), open = rasterize(s, 0.25, false);
  const runtime::PlanResult with = plan(planner, grid, s), without = plan(planner, open, s);
  ASSERT_EQ(with.status, runtime::PlanStatus::kFound);
  ASSERT_EQ(without.status, runtime::PlanStatus::kFound);
  EXPECT_LT(without.cost, with.cost - 1.0);
  const auto open_report = checkPlan(library(), toCheckGrid(open), fromResult(without));
  EXPECT_TRUE(open_report.ok()) << open_report.summary();
  const auto report = checkPlan(library(), toCheckGrid(grid), fromResult(without));
  EXPECT_FALSE(report.ok());
  bool footprint = false;
  for (const auto& f : report.failures) footprint |= f.rfind("footprint", 0) == 0;
  EXPECT_TRUE(footprint) << report.summary();
}

TEST_P(E2E, LatticePlanJsonIsDrivableAndMatchesTheApi) {
  const TestScenario& s = GetParam();
  TempDir dir;
  const runtime::OccupancyGrid grid = rasterize(s);
  const std::string scenario = writeScenarioFiles(s, grid, dir.path());
  const std::string json = dir.path() + "/" + s.name + ".plan.json";
  // --no-refine: this test compares the program's lattice plan with the API's (tests/refine checks refined paths).
  ASSERT_EQ(run(std::string("'") + G2T_LATTICE_PLAN_EXE + "' --no-refine --max-time 1e9 --library '" + G2T_E2E_LIBRARY + "' '" + scenario +
                "' --json '" + json + "' > '" + dir.path() + "/out.txt'"),
            0)
      << slurp(dir.path() + "/out.txt");
  const PlanUnderTest p = test_support::planFromJson(slurp(json));
  const auto report = checkPlan(library(), toCheckGrid(grid), p);
  EXPECT_TRUE(report.ok()) << report.summary();
  // The program plans what the API plans.
  runtime::Planner planner(library(), options());
  const PlanUnderTest api = fromResult(plan(planner, grid, s));
  EXPECT_EQ(p.primitives, api.primitives);
  EXPECT_NEAR(p.cost, api.cost, 1e-9 * api.cost);
  ASSERT_EQ(p.path.size(), api.path.size());
  for (std::size_t i = 0; i < p.path.size(); ++i) {
    EXPECT_EQ(p.path[i].x3, api.path[i].x3) << i;  // JSON keeps doubles exactly (17 digits)
    EXPECT_EQ(p.path[i].theta3, api.path[i].theta3) << i;
  }
}

TEST(E2ETight, ChicanePlanPassesCloseToTheWalls) {
  // The premise of the chicane scenario: its plan passes within 0.5 m of a wall while turning, so a wrong body
  // pose in the model (the runtime's footprints and the factory's come from it, the checker's does not) would
  // let the planner drive a real body into a wall, and PlannerPlanIsDrivableAndCollisionFree/chicane fail. On
  // the map with every obstacle grown by 0.5 m the same plan must fail the check, on its footprint.
  const TestScenario s = e2eScenarios().back();
  ASSERT_EQ(s.name, "chicane");
  runtime::Planner planner(library(), options());
  const runtime::OccupancyGrid grid = rasterize(s);
  const runtime::PlanResult r = plan(planner, grid, s);
  ASSERT_EQ(r.status, runtime::PlanStatus::kFound) << runtime::toString(r.status);
  const PlanUnderTest p = fromResult(r);
  ASSERT_TRUE(checkPlan(library(), toCheckGrid(grid), p).ok());
  const int cells = static_cast<int>(std::lround(0.5 / grid.resolution()));
  const auto report = checkPlan(library(), dilate(toCheckGrid(grid), cells), p);
  ASSERT_FALSE(report.ok());
  for (const auto& f : report.failures) EXPECT_EQ(f.rfind("footprint", 0), 0u) << f;
}

INSTANTIATE_TEST_SUITE_P(Scenarios, E2E, ::testing::ValuesIn(e2eScenarios()),
                         [](const ::testing::TestParamInfo<TestScenario>& i) { return i.param.name; });

TEST(E2EChecker, RejectsPlansThatAreNotDrivable) {
  // The checker itself can fail: a valid plan, then the same plan broken in one way at a time.
  const TestScenario s = e2eScenarios()[1];
  runtime::Planner planner(library(), options());
  const runtime::OccupancyGrid grid = rasterize(s);
  const runtime::PlanResult r = plan(planner, grid, s);
  ASSERT_EQ(r.status, runtime::PlanStatus::kFound);
  const PlanUnderTest good = fromResult(r);
  const test_support::CheckGrid cg = toCheckGrid(grid);
  ASSERT_TRUE(checkPlan(library(), cg, good).ok());
  auto failsWith = [&](const PlanUnderTest& p, const std::string& check, const schema::Library& lib) {
    const auto rep = checkPlan(lib, cg, p);
    bool found = false;
    for (const auto& f : rep.failures) found |= f.rfind(check, 0) == 0;
    return found;
  };
  {  // a path sample 1 cm off the motion
    PlanUnderTest p = good;
    p.path[p.path.size() / 2].y3 += 0.01;
    EXPECT_TRUE(failsWith(p, "path", library()));
  }
  {  // wrong cost
    PlanUnderTest p = good;
    p.cost += 0.01;
    EXPECT_TRUE(failsWith(p, "cost", library()));
  }
  {  // the goal moved by one lattice step
    PlanUnderTest p = good;
    p.goal.x3 += library().lattice.resolution_m;
    EXPECT_TRUE(failsWith(p, "chain", library()));
  }
  {  // a library whose stored steering of one used primitive is off by 1 mrad: its rig no longer reaches the joint
    schema::Library lib = library();
    schema::Primitive& q = lib.primitives[good.primitives[good.primitives.size() / 2]];
    for (std::size_t i = 1; i + 1 < q.samples(); ++i) q.states[i * 7 + 5] += 1e-3;
    EXPECT_TRUE(failsWith(good, "resimulation", lib) || failsWith(good, "joint", lib));
  }
  {  // a stored state 1 cm off (what the path is assembled from)
    schema::Library lib = library();
    schema::Primitive& q = lib.primitives[good.primitives[0]];
    q.states[(q.samples() / 2) * 7 + 1] += 0.01;
    EXPECT_TRUE(failsWith(good, "resimulation", lib));
  }
  {  // an obstacle cell under the rig half-way
    test_support::CheckGrid blocked = cg;
    const auto& mid = good.path[good.path.size() / 2];
    const long ix = static_cast<long>(std::floor((mid.x3 - cg.origin_x_m) / cg.resolution_m));
    const long iy = static_cast<long>(std::floor((mid.y3 - cg.origin_y_m) / cg.resolution_m));
    blocked.occupied[static_cast<std::size_t>(iy) * cg.width + ix] = 1;
    const auto rep = checkPlan(library(), blocked, good);
    ASSERT_FALSE(rep.ok());
    EXPECT_EQ(rep.failures[0].rfind("footprint", 0), 0u) << rep.summary();
  }
}

TEST(E2ENoPath, EnclosedGoalHasNoPath) {
  TestScenario s = e2eScenarios()[1];
  s.name = "enclosed";
  s.obstacles.push_back({22.0, 14.0, 33.0, 16.0});  // a lid on the slot
  runtime::Planner planner(library(), options());
  const runtime::OccupancyGrid grid = rasterize(s);
  const runtime::PlanResult r = plan(planner, grid, s);
  EXPECT_EQ(r.status, runtime::PlanStatus::kNoPath) << runtime::toString(r.status);
  TempDir dir;
  const std::string scenario = writeScenarioFiles(s, grid, dir.path());
  EXPECT_EQ(run(std::string("'") + G2T_LATTICE_PLAN_EXE + "' --max-time 1e9 --library '" + G2T_E2E_LIBRARY + "' '" + scenario +
                "' > /dev/null"),
            2);
}

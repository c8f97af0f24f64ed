// Issue 13, runtime/io part: maps the planner cannot handle are refused at once (items 4, 5), file readers
// never block on or swallow a device (item 2), and plan outputs go through the one atomic writer, which
// writes devices, FIFOs and links to them directly, "-" to standard output and refuses "" (item 6).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <thread>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/pgm.hpp"
#include "g2t/io/plan_output.hpp"
#include "g2t/runtime/occupancy_grid.hpp"
#include "io_test_support.hpp"
#include "plan_fixture.hpp"

namespace g2t::io::test {
namespace {

PlanReport samplePlan() { return syntheticPlan(model::VehicleParams{}, 1.0, 1.0, 0.0, {{0.0, 1, 2.0}}); }

void expectOutputError(const std::function<void()>& fn, std::initializer_list<std::string> fragments) {
  try {
    fn();
    ADD_FAILURE() << "no OutputError thrown";
  } catch (const OutputError& e) {
    for (const std::string& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

const std::string kImage = std::string("P5 2 2 255\n") + std::string(4, '\xff');
std::string mapYaml(const std::string& resolution, const std::string& origin) {
  return "image: m.pgm\nresolution: " + resolution + "\norigin: " + origin +
         "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

TEST(Reliability, SubCentimetreResolutionIsRefusedByTheLoader) {  // item 4
  TempDir dir;
  dir.write("m.pgm", kImage);
  const std::string p = dir.write("m.yaml", mapYaml("1e-9", "[0, 0, 0]"));
  expectInputError([&] { loadMap(p); }, {"m.yaml", "'resolution'", "at least 0.01 m"});
  EXPECT_THROW(runtime::OccupancyGrid(2, 2, 0.005, 0, 0, std::vector<uint8_t>(4)), std::invalid_argument);
  EXPECT_NO_THROW(runtime::OccupancyGrid(2, 2, 0.01, 0, 0, std::vector<uint8_t>(4)));
}

TEST(Reliability, TooManyCellsAreRefusedBeforeAllocating) {  // item 4
  try {
    runtime::OccupancyGrid(6000, 6000, 0.05, 0, 0, {});
    ADD_FAILURE() << "accepted 36e6 cells";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("limit of 33554432 cells"), std::string::npos) << e.what();
  }
  TempDir dir;
  dir.write("big.pgm", "P5 6000 6000 255\n");  // header only: refused by its size, not by truncation
  expectInputError([&] { readPgm(dir.file("big.pgm")); }, {"big.pgm", "limit of 33554432 pixels"});
}

TEST(Reliability, FarOriginsAreRefusedAndFarPointsAreOutside) {  // item 5
  TempDir dir;
  dir.write("m.pgm", kImage);
  for (const char* origin : {"[1e19, 0, 0]", "[0, -1e19, 0]", "[999999.9, 0, 0]"}) {
    const std::string p = dir.write("m.yaml", mapYaml("0.5", origin));
    expectInputError([&] { loadMap(p); }, {"m.yaml", "origin"});
  }
  const runtime::OccupancyGrid g(2, 2, 0.5, 0, 0, std::vector<uint8_t>(4, 0));
  EXPECT_FALSE(g.occupiedAt(0.1, 0.1));
  for (double far : {1e19, -1e19, 3e9, std::nan("")}) {
    EXPECT_TRUE(g.occupiedAt(far, 0.1)) << far;  // no undefined float-to-int conversion: outside
    EXPECT_TRUE(g.occupiedAt(0.1, far)) << far;
  }
}

TEST(Reliability, DevicesAndFifosAreRefusedAtOnce) {  // item 2 (the map side)
  TempDir dir;
  const std::string fifo = dir.file("fifo.pgm");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Without the check these calls never return (a FIFO without a writer blocks in open, /dev/zero reads
  // forever): the test's ctest timeout is the guard, not a clock here.
  expectInputError([&] { readPgm("/dev/zero"); }, {"/dev/zero", "not a regular file"});
  expectInputError([&] { readPgm(fifo); }, {"fifo.pgm", "not a regular file"});
  dir.write("m.yaml", mapYaml("0.5", "[0, 0, 0]"));
  expectInputError([&] { loadMap(fifo); }, {"fifo.pgm", "not a regular file"});
}

TEST(Reliability, PlanOutputToDevNullKeepsTheDevice) {  // item 6
  const PlanReport r = samplePlan();
  writePlanJson(r, "/dev/null");
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  TempDir dir;
  const std::string link = dir.file("null.json");
  std::filesystem::create_symlink("/dev/null", link);
  writePlanSvg(r, runtime::OccupancyGrid(4, 4, 1.0, -2, -2, std::vector<uint8_t>(16)), model::VehicleParams{}, link);
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_TRUE(std::filesystem::is_character_file(link));
}

TEST(Reliability, PlanOutputIntoAFifoIsWrittenDirectly) {  // item 6
  TempDir dir;
  const std::string fifo = dir.file("plan.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    got.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  });
  writePlanJson(samplePlan(), fifo);
  reader.join();
  EXPECT_NE(got.find("\"format\": \"g2t-plan\""), std::string::npos);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(Reliability, SymlinkToARegularFileStaysALink) {  // item 6
  TempDir dir;
  const std::string real = dir.write("real.json", "old");
  const std::string link = dir.file("link.json");
  std::filesystem::create_symlink(real, link);
  writePlanJson(samplePlan(), link);
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_NE(readFile(real).find("g2t-plan"), std::string::npos);
}

TEST(Reliability, EmptyPathIsRefusedAndDashIsStdout) {  // items 6, 12
  expectOutputError([] { writePlanJson(samplePlan(), ""); }, {"empty"});
  ::testing::internal::CaptureStdout();
  writePlanJson(samplePlan(), "-");
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("\"format\": \"g2t-plan\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists("-"));
}

}  // namespace
}  // namespace g2t::io::test

namespace g2t::io::test {
namespace {

TEST(Reliability, OnlyTheDocumentedStatusesAreWritten) {  // item 13
  PlanReport r = syntheticPlan(model::VehicleParams{}, 1.0, 1.0, 0.0, {{0.0, 1, 2.0}});
  TempDir dir;
  for (const char* s : kPlanStatuses) {
    r.status = s;
    EXPECT_NO_THROW(writePlanJson(r, dir.file("p.json"))) << s;
  }
  const std::string doc = readFile(sourceDir() + "/schema/plan_format.md");
  for (const char* s : kPlanStatuses) EXPECT_NE(doc.find(std::string("\"") + s + "\""), std::string::npos) << s;
  for (const char* old : {"success", "timeout"}) {
    r.status = old;
    EXPECT_THROW(writePlanJson(r, dir.file("p.json")), std::invalid_argument) << old;
    EXPECT_EQ(doc.find(std::string("\"") + old + "\""), std::string::npos) << old << " is still documented";
  }
}

}  // namespace
}  // namespace g2t::io::test

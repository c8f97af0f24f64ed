// Map loader on small hand-made maps: thresholds, unknown-as-occupied, row flip, negate, 16-bit, P2.
#include "g2t/io/map_loader.hpp"

#include "io_test_support.hpp"

namespace g2t::io::test {
namespace {

std::string mapYaml(const std::string& image, int negate = 0, const std::string& extra = "") {
  return "image: " + image + "\nresolution: 0.5\norigin: [-2.0, 3.0, 0.0]\nnegate: " + std::to_string(negate) +
         "\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
}

// A 3 x 2 image. Top row (image row 0): black, white, mid-grey (unknown); bottom row: white, near-white
// (p = 0.1, free), dark grey (p = 0.8, occupied). With negate = 0 black is occupied.
const std::string kPixels("\x00\xff\x80\xff\xe6\x33", 6);

TEST(MapLoader, ThresholdsUnknownAndRowFlip) {
  TempDir dir;
  dir.write("m.pgm", "P5\n3 2\n255\n" + kPixels);
  const runtime::OccupancyGrid g = loadMap(dir.write("m.yaml", mapYaml("m.pgm")));
  ASSERT_EQ(g.width(), 3);
  ASSERT_EQ(g.height(), 2);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.5);
  EXPECT_DOUBLE_EQ(g.originX(), -2.0);
  EXPECT_DOUBLE_EQ(g.originY(), 3.0);
  // Grid row 1 (the highest y) is image row 0.
  EXPECT_TRUE(g.occupied(0, 1));   // black
  EXPECT_FALSE(g.occupied(1, 1));  // white
  EXPECT_TRUE(g.occupied(2, 1));   // unknown -> occupied
  EXPECT_FALSE(g.occupied(0, 0));  // white
  EXPECT_FALSE(g.occupied(1, 0));  // p = 0.098 < free_thresh
  EXPECT_TRUE(g.occupied(2, 0));   // p = 0.8
  // World lookup: the lowest row starts at y = 3.0, the top-left pixel covers x in [-2, -1.5), y in [3.5, 4).
  EXPECT_TRUE(g.occupiedAt(-1.75, 3.75));
  EXPECT_FALSE(g.occupiedAt(-1.75, 3.25));
}

TEST(MapLoader, Negate) {
  TempDir dir;
  dir.write("m.pgm", "P5\n3 2\n255\n" + kPixels);
  const runtime::OccupancyGrid g = loadMap(dir.write("m.yaml", mapYaml("m.pgm", 1)));
  // p = value / 255: black is free, white occupied, 0x80 unknown, 0xe6 (0.90) occupied, 0x33 (0.2) unknown.
  EXPECT_FALSE(g.occupied(0, 1));
  EXPECT_TRUE(g.occupied(1, 1));
  EXPECT_TRUE(g.occupied(2, 1));
  EXPECT_TRUE(g.occupied(0, 0));
  EXPECT_TRUE(g.occupied(1, 0));
  EXPECT_TRUE(g.occupied(2, 0));
  dir.write("n.pgm", std::string("P5 1 1 255\n") + std::string("\x10", 1));  // p = 0.063: free when negated
  EXPECT_FALSE(loadMap(dir.write("n.yaml", mapYaml("n.pgm", 1))).occupied(0, 0));
}

TEST(MapLoader, SixteenBitScaledByMaxval) {
  TempDir dir;
  // maxval 1000: 1000 = white (free), 0 = black, 500 = p 0.5 (unknown), 150 = p 0.85 (occupied), 900 = p 0.1.
  std::string px;
  for (int v : {1000, 0, 500, 150, 900}) px += std::string{static_cast<char>(v >> 8), static_cast<char>(v & 0xff)};
  dir.write("w.pgm", "P5\n5 1\n1000\n" + px);
  const runtime::OccupancyGrid g = loadMap(dir.write("w.yaml", mapYaml("w.pgm")));
  EXPECT_FALSE(g.occupied(0, 0));
  EXPECT_TRUE(g.occupied(1, 0));
  EXPECT_TRUE(g.occupied(2, 0));
  EXPECT_TRUE(g.occupied(3, 0));
  EXPECT_FALSE(g.occupied(4, 0));
}

TEST(MapLoader, AsciiImageInSubfolderAndTrinaryMode) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("img"));
  // 2 x 3, maxval 4: rows from the top: (4 0) (4 4) (0 2).
  dir.write("img/a.pgm", "P2\n# ascii\n2 3\n4\n4 0\n4 4\n0 2\n");
  const runtime::OccupancyGrid g = loadMap(dir.write("a.yaml", mapYaml("img/a.pgm", 0, "mode: trinary\n")));
  ASSERT_EQ(g.height(), 3);
  EXPECT_FALSE(g.occupied(0, 2));
  EXPECT_TRUE(g.occupied(1, 2));
  EXPECT_FALSE(g.occupied(0, 1));
  EXPECT_FALSE(g.occupied(1, 1));
  EXPECT_TRUE(g.occupied(0, 0));
  EXPECT_TRUE(g.occupied(1, 0));  // p = 0.5: unknown
}

TEST(MapLoader, AbsoluteImagePath) {
  TempDir dir;
  const std::string img = dir.write("abs.pgm", "P2 1 1 255 255\n");
  TempDir other;
  EXPECT_FALSE(loadMap(other.write("m.yaml", mapYaml(img))).occupied(0, 0));
}

}  // namespace
}  // namespace g2t::io::test

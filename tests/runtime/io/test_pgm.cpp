// PGM reader: P5 8/16-bit, P2, header comments, and every malformed-file error.
#include "g2t/io/pgm.hpp"

#include "io_test_support.hpp"

namespace g2t::io::test {
namespace {

TEST(Pgm, ReadsBinary8BitWithComments) {
  TempDir dir;
  const std::string p = dir.write("a.pgm", std::string("P5\n# made by hand\n3 # width\n2\n255\n") +
                                               std::string("\x00\x10\xff\x80\x7f\x01", 6));
  const PgmImage img = readPgm(p);
  EXPECT_EQ(img.width, 3);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.maxval, 255);
  EXPECT_EQ(img.samples, (std::vector<uint16_t>{0, 16, 255, 128, 127, 1}));
}

TEST(Pgm, ReadsBinary16BitBigEndian) {
  TempDir dir;
  const std::string p = dir.write("b.pgm", std::string("P5 2 1 65535\n") + std::string("\x01\x02\xff\xfe", 4));
  const PgmImage img = readPgm(p);
  EXPECT_EQ(img.maxval, 65535);
  EXPECT_EQ(img.samples, (std::vector<uint16_t>{0x0102, 0xfffe}));
}

TEST(Pgm, ReadsAscii) {
  TempDir dir;
  const std::string p = dir.write("c.pgm", "P2\n# comment\n2 2\n# another\n15\n0 15\n7\n  3\n");
  const PgmImage img = readPgm(p);
  EXPECT_EQ(img.maxval, 15);
  EXPECT_EQ(img.samples, (std::vector<uint16_t>{0, 15, 7, 3}));
}

TEST(Pgm, Errors) {
  TempDir dir;
  expectInputError([&] { readPgm(dir.file("missing.pgm")); }, {"missing.pgm", "not found"});
  const std::string magic = dir.write("magic.pgm", "P6\n1 1\n255\n\x01");
  expectInputError([&] { readPgm(magic); }, {"magic.pgm", "P5"});
  const std::string zero = dir.write("zero.pgm", "P5\n0 4\n255\n");
  expectInputError([&] { readPgm(zero); }, {"zero.pgm", "0 x 4"});
  const std::string zero_h = dir.write("zeroh.pgm", "P2\n4 0\n255\n");
  expectInputError([&] { readPgm(zero_h); }, {"zeroh.pgm", "4 x 0"});
  const std::string short5 = dir.write("short5.pgm", std::string("P5\n3 2\n255\n") + std::string("\x00\x01\x02", 3));
  expectInputError([&] { readPgm(short5); }, {"short5.pgm", "truncated", "6 bytes"});
  const std::string short16 = dir.write("short16.pgm", std::string("P5\n2 1\n1000\n") + std::string("\x00\x01\x02", 3));
  expectInputError([&] { readPgm(short16); }, {"short16.pgm", "truncated", "4 bytes"});
  const std::string short2 = dir.write("short2.pgm", "P2\n3 3\n255\n1 2 3 4 5 6 7 8\n");
  expectInputError([&] { readPgm(short2); }, {"short2.pgm", "truncated"});
  const std::string spaces = dir.write("spaces.pgm", "P2\n3 1\n255\n10 20          \n");
  expectInputError([&] { readPgm(spaces); }, {"spaces.pgm", "truncated", "after 2"});
  const std::string nohdr = dir.write("nohdr.pgm", "P5\n3 2");
  expectInputError([&] { readPgm(nohdr); }, {"nohdr.pgm", "maxval"});
  const std::string above = dir.write("above.pgm", "P2\n2 1\n10\n3 11\n");
  expectInputError([&] { readPgm(above); }, {"above.pgm", "above maxval"});
  const std::string garbage = dir.write("garbage.pgm", "P2\n2 1\n10\n3 x\n");
  expectInputError([&] { readPgm(garbage); }, {"garbage.pgm", "pixel value"});
  const std::string glued = dir.write("glued.pgm", "P5 1 1 255#c\n\x01");
  expectInputError([&] { readPgm(glued); }, {"glued.pgm", "whitespace"});
  const std::string maxval0 = dir.write("maxval0.pgm", "P2\n1 1\n0\n0\n");
  expectInputError([&] { readPgm(maxval0); }, {"maxval0.pgm", "maxval"});
}

}  // namespace
}  // namespace g2t::io::test

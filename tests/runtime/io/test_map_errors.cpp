// Map loader: every malformed YAML gives an InputError naming the file and the key.
#include "g2t/io/map_loader.hpp"

#include "io_test_support.hpp"

namespace g2t::io::test {
namespace {

const std::string kGood =
    "image: m.pgm\nresolution: 0.25\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

/// kGood with the line starting with `key` replaced by `line` (or removed when `line` is empty).
std::string withLine(const std::string& key, const std::string& line) {
  std::string out;
  std::size_t start = 0;
  while (start < kGood.size()) {
    const std::size_t end = kGood.find('\n', start);
    const std::string l = kGood.substr(start, end - start);
    out += l.rfind(key + ":", 0) == 0 ? (line.empty() ? "" : line + "\n") : l + "\n";
    start = end + 1;
  }
  return out;
}

class MapErrors : public ::testing::Test {
 protected:
  void SetUp() override { dir.write("m.pgm", std::string("P5 2 2 255\n") + std::string(4, '\xff')); }
  void expectError(const std::string& yaml, std::initializer_list<std::string> fragments) {
    const std::string p = dir.write("bad.yaml", yaml);
    std::vector<std::string> all{"bad.yaml"};
    all.insert(all.end(), fragments.begin(), fragments.end());
    try {
      loadMap(p);
      ADD_FAILURE() << "no InputError for:\n" << yaml;
    } catch (const InputError& e) {
      for (const std::string& f : all) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
  TempDir dir;
};

TEST_F(MapErrors, GoodFileLoads) { EXPECT_EQ(loadMap(dir.write("good.yaml", kGood)).width(), 2); }

TEST_F(MapErrors, MissingFile) {
  expectInputError([&] { loadMap(dir.file("nope.yaml")); }, {"nope.yaml", "not found"});
}

TEST_F(MapErrors, UnknownKey) { expectError(kGood + "resoltion: 0.5\n", {"unknown key 'resoltion'", "line 7"}); }
TEST_F(MapErrors, DuplicateKey) { expectError(kGood + "negate: 1\n", {"'negate'", "twice"}); }
TEST_F(MapErrors, MissingKey) {
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    expectError(withLine(key, ""), {"missing required key '" + std::string(key) + "'"});
  }
}
TEST_F(MapErrors, WrongTypes) {
  expectError(withLine("resolution", "resolution: fine"), {"'resolution'", "number"});
  expectError(withLine("resolution", "resolution: .inf"), {"'resolution'", "finite"});
  expectError(withLine("origin", "origin: 0.0"), {"'origin'", "list of 3"});
  expectError(withLine("origin", "origin: [0.0, 0.0]"), {"'origin'", "list of 3"});
  expectError(withLine("origin", "origin: [0.0, x, 0.0]"), {"'origin'", "element 1"});
  expectError(withLine("negate", "negate: 0.5"), {"'negate'", "integer"});
  expectError(withLine("image", "image: [a, b]"), {"'image'", "text"});
  expectError(withLine("free_thresh", "free_thresh:"), {"'free_thresh'", "no value"});
  expectError("- a\n- b\n", {"top level"});
  expectError("image: [unclosed\n", {"syntax error", "line"});
}
TEST_F(MapErrors, BadValues) {
  expectError(withLine("resolution", "resolution: 0"), {"'resolution'", "at least 0.01 m"});
  expectError(withLine("origin", "origin: [0.0, 0.0, 0.3]"), {"'origin'", "yaw"});
  expectError(withLine("negate", "negate: 2"), {"'negate'", "0 or 1"});
  expectError(withLine("occupied_thresh", "occupied_thresh: 1.5"), {"'occupied_thresh'", "[0, 1]"});
  expectError(withLine("free_thresh", "free_thresh: -0.1"), {"'free_thresh'", "[0, 1]"});
  expectError(withLine("free_thresh", "free_thresh: 0.65"), {"'free_thresh'", "below occupied_thresh"});
  expectError(withLine("free_thresh", "free_thresh: 0.7"), {"'free_thresh'", "below occupied_thresh"});
  expectError(kGood + "mode: scale\n", {"'mode'", "'scale'", "trinary"});
  expectError(kGood + "mode: raw\n", {"'mode'", "'raw'"});
}
TEST_F(MapErrors, ImageProblemsNameTheImage) {
  expectInputError([&] { loadMap(dir.write("a.yaml", withLine("image", "image: absent.pgm"))); },
                   {"a.yaml", "'image'", "absent.pgm", "not found"});
  dir.write("bad.pgm", "P7\n");
  expectInputError([&] { loadMap(dir.write("b.yaml", withLine("image", "image: bad.pgm"))); }, {"bad.pgm", "P5"});
  dir.write("trunc.pgm", std::string("P5 4 4 255\n") + std::string(10, '\xff'));
  expectInputError([&] { loadMap(dir.write("c.yaml", withLine("image", "image: trunc.pgm"))); },
                   {"trunc.pgm", "truncated"});
  dir.write("empty.pgm", "P5 0 0 255\n");
  expectInputError([&] { loadMap(dir.write("d.yaml", withLine("image", "image: empty.pgm"))); },
                   {"empty.pgm", "0 x 0"});
}

}  // namespace
}  // namespace g2t::io::test

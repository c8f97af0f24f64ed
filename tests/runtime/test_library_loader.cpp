// loadLibrary: HDF5 round trip through g2t_schema, then the runtime's own validation.
#include <gtest/gtest.h>

#include <cstdio>

#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/schema/library_io.hpp"
#include "synthetic_library.hpp"

using namespace g2t::runtime;

TEST(LibraryLoader, RoundTripsTheSyntheticLibrary) {
  const auto lib = synth::makeSyntheticLibrary();
  const std::string path = std::string(G2T_BINARY_DIR) + "/test_runtime_loader.h5";
  g2t::schema::writeLibrary(lib, path);
  const auto back = loadLibrary(path);
  ASSERT_EQ(back.primitives.size(), lib.primitives.size());
  EXPECT_EQ(back.primitives[10].states, lib.primitives[10].states);
  EXPECT_NO_THROW(PrimitiveSet{back});
  std::remove(path.c_str());
  EXPECT_ANY_THROW(loadLibrary(path));
}

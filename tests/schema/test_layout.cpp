// The file documents itself: every group has a description, every dataset `units` and `description`, every
// value attribute `x` has `x.units` and `x.description` (schema/README.md). Checked with raw HDF5 calls.
#include <hdf5.h>
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "g2t/schema/library_io.hpp"
#include "synthetic_library.hpp"

namespace g2t::schema::test {
namespace {

struct Seen {
  std::vector<std::string> problems;
  std::set<std::string> datasets;
};

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

herr_t collectAttr(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::set<std::string>*>(out)->insert(name);
  return 0;
}

herr_t visit(hid_t obj, const char* name, const H5O_info_t* info, void* out) {
  auto* seen = static_cast<Seen*>(out);
  const std::string path = std::string("/") + (std::string(name) == "." ? "" : name);
  std::set<std::string> attrs;
  const hid_t o = H5Oopen(obj, name, H5P_DEFAULT);
  H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, nullptr, collectAttr, &attrs);
  H5Oclose(o);
  if (info->type == H5O_TYPE_DATASET) {
    seen->datasets.insert(path);
    if (!attrs.count("units") || !attrs.count("description")) seen->problems.push_back(path + " lacks units/description");
  } else if (path != "/" && !attrs.count("description")) {
    seen->problems.push_back(path + " lacks description");
  }
  for (const std::string& a : attrs) {
    if (a == "units" || a == "description" || a == "columns" || a == "column_units" || endsWith(a, ".units") ||
        endsWith(a, ".description")) {
      continue;
    }
    if (!attrs.count(a + ".units") || !attrs.count(a + ".description")) {
      seen->problems.push_back(path + "@" + a + " lacks .units/.description");
    }
  }
  return 0;
}

TEST(SchemaLayout, EveryObjectIsDocumented) {
  const std::string dir = scratchDir("layout_documented");
  writeLibrary(syntheticLibrary(), dir + "/lib.h5");
  const hid_t f = H5Fopen((dir + "/lib.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  Seen seen;
  ASSERT_GE(H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, visit, &seen, H5O_INFO_BASIC), 0);
  H5Fclose(f);
  EXPECT_TRUE(seen.problems.empty()) << seen.problems.front();
  for (const char* d : {"/lattice/heading_vectors", "/primitives/traj_states", "/ocps/status",
                        "/provenance/ocp_solve_time_s", "/provenance/config_text", "/heuristic/cost"}) {
    EXPECT_TRUE(seen.datasets.count(d)) << d;
  }
}

}  // namespace
}  // namespace g2t::schema::test

// readLibrary(): checked reading of the layout in schema/README.md, then validateLibrary().
#include <sys/stat.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <new>

#include "g2t/schema/library_io.hpp"
#include "g2t/schema/validate.hpp"
#include "bound_table.hpp"
#include "footprint_table.hpp"
#include "h5_reader.hpp"
#include "layout.hpp"
#include "mapped_floats.hpp"
#include "seal.hpp"
#include "trajectory_file.hpp"

namespace g2t::schema {
namespace {

using h5::Data;
using h5::Node;
using h5::Reader;

/// Column `name` of group `g`, required to have exactly `n` elements; read only if `load`.
template <typename T>
std::vector<T> column(const Reader& r, const Node& g, const std::string& name, hsize_t n, const std::string& why,
                      bool load = true) {
  Data d = r.open<T>(g, name, 1);
  r.requireDims(d, {n}, why);
  return load ? r.read<T>(d) : std::vector<T>{};
}

/// An int8 enum column, read without conversion (raw values, range-checked by validateLibrary()).
std::vector<int8_t> enumColumn(const Reader& r, const Node& g, const std::string& name, hsize_t n,
                               const std::vector<std::pair<const char*, int8_t>>& members, const std::string& why,
                               bool load = true) {
  h5::Expect e{H5T_ENUM, 1, H5T_SGN_2, "int8 enum", &members};
  Data d = r.open(g, name, 1, e);
  r.requireDims(d, {n}, why);
  std::vector<int8_t> v;
  if (!load) return v;
  h5::Datatype t(H5Dget_type(d.ds.get()));
  if (!t.valid()) r.fail(d.path, "cannot get type");
  v.resize(static_cast<std::size_t>(n));
  r.read(d, t.get(), v.data());
  return v;
}

void readVehicle(const Reader& r, const Node& root, model::VehicleParams& v) {
  h5::Group g = r.group(root, "vehicle");
  const Node n{g.get(), "/vehicle"};
  v.name = r.text(n, "name");
  v.geometry.L1 = r.attr<double>(n, "L1");
  v.geometry.L2 = r.attr<double>(n, "L2");
  v.geometry.L3 = r.attr<double>(n, "L3");
  v.geometry.M1 = r.attr<double>(n, "M1");
  v.limits.beta3_max = r.attr<double>(n, "beta3_max");
  v.limits.beta2_max = r.attr<double>(n, "beta2_max");
  v.limits.alpha_max = r.attr<double>(n, "alpha_max");
  v.limits.alpha_margin = r.attr<double>(n, "alpha_margin");
  v.limits.omega_max = r.attr<double>(n, "omega_max");
  v.limits.u_max = r.attr<double>(n, "u_max");
  const std::pair<const char*, model::BodyRect*> bodies[] = {
      {"trailer", &v.footprint.trailer}, {"dolly", &v.footprint.dolly}, {"truck", &v.footprint.truck}};
  for (const auto& [body, rect] : bodies) {
    const std::string b = std::string("footprint_") + body;
    rect->x_min = r.attr<double>(n, b + "_x_min");
    rect->x_max = r.attr<double>(n, b + "_x_max");
    rect->width = r.attr<double>(n, b + "_width");
  }
}

void readLattice(const Reader& r, const Node& root, LatticeInfo& l) {
  h5::Group g = r.group(root, "lattice");
  const Node n{g.get(), "/lattice"};
  l.resolution_m = r.attr<double>(n, "resolution_m");
  Data hv = r.open<int32_t>(n, "heading_vectors", 2);
  const hsize_t H = hv.dims[0];
  r.requireDims(hv, {H, 2}, "one (x, y) row per heading");
  const std::vector<int32_t> vec = r.read<int32_t>(hv);
  for (hsize_t k = 0; k < H; ++k) l.heading_vectors.push_back({vec[2 * k], vec[2 * k + 1]});
  l.heading_angles = column<double>(r, n, "heading_angles", H, "one per row of /lattice/heading_vectors");
  Data ad = r.open<double>(n, "alpha_e", 1);
  const hsize_t A = ad.dims[0];
  l.alpha_e = r.read<double>(ad);
  l.beta3e = column<double>(r, n, "beta3e", A, "one per /lattice/alpha_e");
  l.beta2e = column<double>(r, n, "beta2e", A, "one per /lattice/alpha_e");
}

void readCost(const Reader& r, const Node& root, CostParams& c) {
  h5::Group g = r.group(root, "cost");
  const Node n{g.get(), "/cost"};
  c.backward_factor = r.attr<double>(n, "backward_factor");
  c.direction_switch_cost = r.attr<double>(n, "direction_switch_cost");
}

/// The trajectory rows into the primitives, a batch of primitives at a time (about 64 Ki rows), so that the
/// only temporary is one batch, not a second copy of the whole datasets.
void readTrajectories(const Reader& r, const Data& td, const Data& sd, const Data& ud, const std::vector<uint64_t>& offset,
                      std::vector<Primitive>& out) {
  constexpr hsize_t kBatchRows = hsize_t{1} << 16;
  std::vector<double> t, states, u;
  for (std::size_t first = 0; first < out.size();) {
    std::size_t last = first + 1;  // batch [first, last): at least one primitive
    while (last < out.size() && offset[last + 1] - offset[first] <= kBatchRows) ++last;
    const hsize_t row0 = offset[first], rows = offset[last] - row0;
    t.resize(rows);
    u.resize(rows);
    states.resize(7 * rows);
    r.readRows(td, row0, rows, H5T_NATIVE_DOUBLE, t.data());
    r.readRows(sd, row0, rows, H5T_NATIVE_DOUBLE, states.data());
    r.readRows(ud, row0, rows, H5T_NATIVE_DOUBLE, u.data());
    for (std::size_t i = first; i < last; ++i) {
      const auto b = static_cast<std::ptrdiff_t>(offset[i] - row0), e = static_cast<std::ptrdiff_t>(offset[i + 1] - row0);
      out[i].t.assign(t.begin() + b, t.begin() + e);
      out[i].u.assign(u.begin() + b, u.begin() + e);
      out[i].states.assign(states.begin() + 7 * b, states.begin() + 7 * e);
    }
    first = last;
  }
}

/// The records, and the trajectories when `load_traj`; with `rows` the trajectory datasets stay open there
/// instead (samples on demand).
void readPrimitives(const Reader& r, const Node& root, std::vector<Primitive>& out, bool load_traj,
                    detail::TrajectoryRows* rows = nullptr) {
  h5::Group g = r.group(root, "primitives");
  const Node n{g.get(), "/primitives"};
  Data sh = r.open<int32_t>(n, "start_heading", 1);
  const hsize_t P = sh.dims[0];
  const std::string why = "one per primitive, as /primitives/start_heading";
  const auto start_heading = r.read<int32_t>(sh);
  const auto start_alpha = column<int32_t>(r, n, "start_alpha", P, why);
  const auto end_heading = column<int32_t>(r, n, "end_heading", P, why);
  const auto end_alpha = column<int32_t>(r, n, "end_alpha", P, why);
  const auto dx = column<int32_t>(r, n, "dx", P, why);
  const auto dy = column<int32_t>(r, n, "dy", P, why);
  const auto direction = enumColumn(r, n, "direction", P, layout::directionMembers(), why);
  const auto level = column<int8_t>(r, n, "level", P, why);
  const auto T = column<double>(r, n, "T", P, why);
  const auto length = column<double>(r, n, "length_m", P, why);
  const auto cost = column<double>(r, n, "cost", P, why);
  const auto ocp = column<int32_t>(r, n, "ocp", P, why);
  const auto symmetry = column<int8_t>(r, n, "symmetry", P, why);
  const auto pos_err = column<double>(r, n, "verify_pos_err_m", P, why);
  const auto ang_err = column<double>(r, n, "verify_ang_err_rad", P, why);
  const auto reduced = column<uint8_t>(r, n, "reduced_away", P, why);
  // Optional (files written before replacements were recorded have neither dataset).
  std::vector<uint64_t> rb_offset;
  std::vector<int32_t> rb;
  if (r.has(n, "replaced_by_offset") || r.has(n, "replaced_by")) {
    rb_offset = column<uint64_t>(r, n, "replaced_by_offset", P + 1, "P + 1 offsets into /primitives/replaced_by");
    Data rd = r.open<int32_t>(n, "replaced_by", 1);
    const hsize_t Q = rd.dims[0];
    if (rb_offset[0] != 0) r.fail("/primitives/replaced_by_offset[0]", "is " + std::to_string(rb_offset[0]) + ", must be 0");
    for (hsize_t i = 1; i <= P; ++i) {
      if (rb_offset[i] < rb_offset[i - 1]) {
        r.fail("/primitives/replaced_by_offset[" + std::to_string(i) + "]", "offsets must not decrease");
      }
    }
    if (rb_offset[P] != Q) {
      r.fail("/primitives/replaced_by_offset[" + std::to_string(P) + "]",
             "last offset " + std::to_string(rb_offset[P]) + " does not equal the " + std::to_string(Q) +
                 " entries of /primitives/replaced_by");
    }
    rb = r.read<int32_t>(rd);
  }

  const auto offset = column<uint64_t>(r, n, "traj_offset", P + 1, "P + 1 offsets into the trajectory rows");
  Data td = r.open<double>(n, "traj_t", 1);
  const hsize_t S = td.dims[0];
  Data sd = r.open<double>(n, "traj_states", 2);
  r.requireDims(sd, {S, 7}, "7 states per row of /primitives/traj_t");
  Data ud = r.open<double>(n, "traj_u", 1);
  r.requireDims(ud, {S}, "one per row of /primitives/traj_t");
  if (offset[0] != 0) r.fail("/primitives/traj_offset[0]", "is " + std::to_string(offset[0]) + ", must be 0");
  for (hsize_t i = 1; i <= P; ++i) {
    if (offset[i] < offset[i - 1]) {
      r.fail("/primitives/traj_offset[" + std::to_string(i) + "]",
             "value " + std::to_string(offset[i]) + " is less than the previous offset " +
                 std::to_string(offset[i - 1]) + " (offsets must not decrease)");
    }
  }
  if (offset[P] != S) {
    r.fail("/primitives/traj_offset[" + std::to_string(P) + "]", "last offset " + std::to_string(offset[P]) +
                                                                      " does not equal the " + std::to_string(S) +
                                                                      " rows of /primitives/traj_t");
  }
  out.resize(static_cast<std::size_t>(P));
  for (std::size_t i = 0; i < out.size(); ++i) {
    Primitive& p = out[i];
    p.start_heading = start_heading[i];
    p.start_alpha = start_alpha[i];
    p.end_heading = end_heading[i];
    p.end_alpha = end_alpha[i];
    p.dx = dx[i];
    p.dy = dy[i];
    p.direction = static_cast<Direction>(direction[i]);
    p.level = level[i];
    p.T = T[i];
    p.length_m = length[i];
    p.cost = cost[i];
    p.ocp = ocp[i];
    p.symmetry = symmetry[i];
    p.verify_pos_err_m = pos_err[i];
    p.verify_ang_err_rad = ang_err[i];
    if (reduced[i] > 1) r.fail("/primitives/reduced_away[" + std::to_string(i) + "]", "value " + std::to_string(reduced[i]) + " is not 0 or 1");
    p.reduced_away = reduced[i] == 1;
    if (!rb_offset.empty()) {
      p.replaced_by.assign(rb.begin() + static_cast<std::ptrdiff_t>(rb_offset[i]),
                           rb.begin() + static_cast<std::ptrdiff_t>(rb_offset[i + 1]));
    }
  }
  if (rows) {
    rows->t = std::move(td);
    rows->states = std::move(sd);
    rows->u = std::move(ud);
    rows->offset = offset;
  } else if (load_traj) {
    readTrajectories(r, td, sd, ud, offset, out);
  }
}

/// Returns the number of OCP records; fills `out` only if `load`.
std::size_t readOcps(const Reader& r, const Node& root, std::vector<OcpRecord>& out, bool load) {
  h5::Group g = r.group(root, "ocps");
  const Node n{g.get(), "/ocps"};
  Data sh = r.open<int32_t>(n, "start_heading", 1);
  const hsize_t N = sh.dims[0];
  const std::string why = "one per OCP, as /ocps/start_heading";
  const auto start_heading = load ? r.read<int32_t>(sh) : std::vector<int32_t>{};
  const auto start_alpha = column<int32_t>(r, n, "start_alpha", N, why, load);
  const auto end_heading = column<int32_t>(r, n, "end_heading", N, why, load);
  const auto end_alpha = column<int32_t>(r, n, "end_alpha", N, why, load);
  const auto dx = column<int32_t>(r, n, "dx", N, why, load);
  const auto dy = column<int32_t>(r, n, "dy", N, why, load);
  const auto level = column<int8_t>(r, n, "level", N, why, load);
  const auto status = enumColumn(r, n, "status", N, layout::statusMembers(), why, load);
  const auto ipopt = column<int32_t>(r, n, "ipopt_status", N, why, load);
  const auto iterations = column<int32_t>(r, n, "iterations", N, why, load);
  const auto objective = column<double>(r, n, "objective", N, why, load);
  h5::Group pg = r.group(root, "provenance");
  const auto times = column<double>(r, {pg.get(), "/provenance"}, "ocp_solve_time_s", N, why, load);
  if (!load) return static_cast<std::size_t>(N);
  out.resize(static_cast<std::size_t>(N));
  for (std::size_t i = 0; i < out.size(); ++i) {
    OcpRecord& o = out[i];
    o.start_heading = start_heading[i];
    o.start_alpha = start_alpha[i];
    o.end_heading = end_heading[i];
    o.end_alpha = end_alpha[i];
    o.dx = dx[i];
    o.dy = dy[i];
    o.level = level[i];
    o.status = static_cast<OcpStatus>(status[i]);
    o.ipopt_status = ipopt[i];
    o.iterations = iterations[i];
    o.objective = objective[i];
    o.solve_time_s = times[i];
  }
  return out.size();
}

void readProvenance(const Reader& r, const Node& root, Provenance& p) {
  h5::Group g = r.group(root, "provenance");
  const Node n{g.get(), "/provenance"};
  p.config_sha256 = r.text(n, "config_sha256");
  p.factory_version = r.text(n, "factory_version");
  p.ipopt_version = r.text(n, "ipopt_version");
  p.hdf5_version = r.text(n, "hdf5_version");
  p.eigen_version = r.text(n, "eigen_version");
  p.tbb_version = r.text(n, "tbb_version");
  p.host = r.text(n, "host");
  p.start_time = r.text(n, "start_time");
  p.end_time = r.text(n, "end_time");
  p.workers = r.attr<int32_t>(n, "workers");
  p.attempted = r.attr<int64_t>(n, "attempted");
  p.solved = r.attr<int64_t>(n, "solved");
  p.failed = r.attr<int64_t>(n, "failed");
  p.rejected = r.attr<int64_t>(n, "rejected");
  p.config_text = r.textDataset(n, "config_text");
  p.solver_options = r.textDataset(n, "solver_options");
}

/// The heuristic table; its values mapped from the file when `in_place` and they are stored plainly there.
std::optional<HeuristicTable> readHeuristic(const Reader& r, const Node& root, const LatticeInfo& l, bool load, bool in_place) {
  if (!r.has(root, "heuristic")) return std::nullopt;
  h5::Group g = r.group(root, "heuristic");
  const Node n{g.get(), "/heuristic"};
  HeuristicTable h;
  h.radius_cells = r.attr<int32_t>(n, "radius_cells");
  if (r.hasAttr(n, "cost_cap_m")) h.cost_cap_m = r.attr<double>(n, "cost_cap_m");  // optional: older files
  if (h.radius_cells < 0 || h.radius_cells > 4096) {
    r.fail("/heuristic@radius_cells", "value " + std::to_string(h.radius_cells) + " is out of range [0, 4096]");
  }
  Data sh = r.open<int32_t>(n, "start_heading", 1);
  const hsize_t K = sh.dims[0];
  const hsize_t W = 2 * static_cast<hsize_t>(h.radius_cells) + 1;
  const hsize_t HA = static_cast<hsize_t>(l.headingCount()) * static_cast<hsize_t>(l.alphaCount());
  const auto start_alpha = column<int32_t>(r, n, "start_alpha", K, "one per /heuristic/start_heading", load);
  Data cd = r.open<float>(n, "cost", 3);
  r.requireDims(cd, {K, HA, W * W}, "K slabs x H*A end states x W*W cells");
  if (!load) return std::nullopt;
  h.start_heading = r.read<int32_t>(sh);
  h.start_alpha = start_alpha;
  if (in_place) h.mapped = detail::mapFloats(r, cd);
  if (!h.mapped) h.cost = r.read<float>(cd);
  return h;
}

/// `owner` holds `file`; with opt.samples_on_demand it passes to Library::samples_on_demand.
Library readOpen(const std::string& path, hid_t file, const ReadOptions& opt, h5::File* owner) {
  hsize_t size = 0;
  if (H5Fget_filesize(file, &size) < 0) Reader(path, 0).fail("/", "cannot get the file size");
  const Reader r(path, size);
  const Node root{file, "/"};
  if (!r.hasAttr(root, "format")) {
    r.fail("/@format", std::string("missing root attribute 'format': not a g2t primitive library (expected '") +
                           layout::kFormatTag + "')");
  }
  const std::string format = r.text(root, "format");
  if (format != layout::kFormatTag) {
    r.fail("/@format", "is '" + format + "', expected '" + layout::kFormatTag + "': not a g2t primitive library");
  }
  Library lib;
  lib.schema_version = r.attr<int32_t>(root, "schema_version");
  if (lib.schema_version != kSchemaVersion) {
    r.fail("/@schema_version", "the file has schema_version " + std::to_string(lib.schema_version) +
                                   "; this reader supports schema_version " + std::to_string(kSchemaVersion) + " only");
  }
  readVehicle(r, root, lib.vehicle);
  readLattice(r, root, lib.lattice);
  readCost(r, root, lib.cost);
  const bool on_demand = opt.load_trajectories && opt.samples_on_demand && owner;
  detail::TrajectoryRows rows;
  readPrimitives(r, root, lib.primitives, opt.load_trajectories, on_demand ? &rows : nullptr);
  const std::size_t ocp_count = readOcps(r, root, lib.ocps, opt.load_ocps);
  readProvenance(r, root, lib.provenance);
  lib.heuristic = readHeuristic(r, root, lib.lattice, opt.load_heuristic, opt.heuristic_in_place && owner);
  lib.footprints = detail::readFootprints(r, root, opt.load_footprints);
  lib.bounds = detail::readBounds(r, root, lib.lattice, opt.load_bounds);
  validateLibrary(lib, path, ocp_count);
  // Last: from here on the Library owns the file (its destruction takes the HDF5 lock this call holds).
  if (on_demand) lib.samples_on_demand = detail::fileTrajectories(r, std::move(*owner), std::move(rows), *opt.samples_on_demand);
  return lib;
}

}  // namespace

namespace {

Library readOpened(const std::string& name, h5::File f, const ReadOptions& options, bool may_keep_open) {
  if (!f.valid()) Reader(name, 0).fail("/", "cannot open as HDF5: corrupt or truncated");
  try {
    return readOpen(name, f.get(), options, may_keep_open ? &f : nullptr);
  } catch (const std::bad_alloc&) {
    throw FormatError(name, "/", "out of memory while reading (implausible sizes?)");
  } catch (const std::length_error&) {
    throw FormatError(name, "/", "implausible sizes while reading");
  }
}

/// STRONG: closing the file also closes anything HDF5 left open internally on an error path (seen with
/// corrupt object headers), so no identifier outlives the call.
h5::Plist accessPlist(const std::string& name) {
  h5::Plist fapl(H5Pcreate(H5P_FILE_ACCESS));
  // A small chunk cache (default 1 MiB per open dataset): datasets are read whole once, or - samples on
  // demand - a few 32 KiB chunks per primitive, so the cache only costs memory.
  if (!fapl.valid() || H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG) < 0 ||
      H5Pset_cache(fapl.get(), 0, 101, 128 * 1024, 0.75) < 0) {
    Reader(name, 0).fail("/", "cannot create a file access property list");
  }
  return fapl;
}

}  // namespace

Library readLibrary(const std::string& path, const ReadOptions& options) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw FormatError(path, "/", std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw FormatError(path, "/", "not a regular file");
  if (st.st_size == 0) throw FormatError(path, "/", "empty file (0 bytes), not a primitive library");
  // Both before HDF5 parses a byte: the seal, then the checksummed format.
  layout::requireChecksummedFormat(detail::checkSealedFile(path, static_cast<std::uint64_t>(st.st_size)), path);
  h5::Session session;
  h5::Plist fapl = accessPlist(path);
  Library lib = readOpened(path, h5::File(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get())), options, true);
  H5garbage_collect();  // HDF5's free lists of the read (a few MB) back to the heap
  return lib;
}

Library readLibraryImage(const void* bytes, std::size_t size, const std::string& name, const ReadOptions& options) {
  if (size == 0) throw FormatError(name, "/", "empty file (0 bytes), not a primitive library");
  const std::string_view hdf5 = detail::checkSealedImage(bytes, size, name);  // before HDF5 parses a byte
  layout::requireChecksummedFormat(hdf5, name);
  h5::Session session;
  h5::Plist fapl = accessPlist(name);
  // The core driver reads the caller's buffer (copied once by HDF5); nothing touches the disk.
  if (H5Pset_fapl_core(fapl.get(), 1 << 20, 0) < 0 || H5Pset_file_image(fapl.get(), const_cast<char*>(hdf5.data()), hdf5.size()) < 0) {
    Reader(name, 0).fail("/", "cannot set up the in-memory file");
  }
  static std::atomic<unsigned> counter{0};
  const std::string image_name = "g2t-read-image-" + std::to_string(counter++);
  return readOpened(name, h5::File(H5Fopen(image_name.c_str(), H5F_ACC_RDONLY, fapl.get())), options, false);
}

}  // namespace g2t::schema

// writeLibrary(): validation, the HDF5 layout of schema/README.md built in memory and closed, the seal, then
// the one atomic writer.
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "g2t/common/files.hpp"
#include "g2t/schema/library_io.hpp"
#include "g2t/schema/validate.hpp"
#include "bound_table.hpp"
#include "footprint_table.hpp"
#include "h5_writer.hpp"
#include "seal.hpp"
#include "layout.hpp"

namespace g2t::schema {
namespace {

using h5::Node;

void writeVehicle(const h5::Writer& w, const Node& root, const model::VehicleParams& v) {
  h5::Group g = w.group(root, "vehicle", "the rig: geometry of eq. (1), limits of eq. (4), body footprints");
  const Node n{g.get(), "/vehicle"};
  w.attrText(n, "name", v.name, "name of the rig");
  const model::Geometry& ge = v.geometry;
  w.attr(n, "L1", ge.L1, "m", "truck wheelbase: rear axle to front axle");
  w.attr(n, "L2", ge.L2, "m", "dolly axle to the truck's off-axle hitch");
  w.attr(n, "L3", ge.L3, "m", "trailer rear axle to dolly axle");
  w.attr(n, "M1", ge.M1, "m", "off-axle hitch behind the truck's rear axle (> 0 behind)");
  const model::Limits& l = v.limits;
  w.attr(n, "beta3_max", l.beta3_max, "rad", "bound on |trailer-dolly angle beta3|");
  w.attr(n, "beta2_max", l.beta2_max, "rad", "bound on |dolly-truck angle beta2|");
  w.attr(n, "alpha_max", l.alpha_max, "rad", "physical steering limit |alpha|");
  w.attr(n, "alpha_margin", l.alpha_margin, "1", "primitives use |alpha| <= alpha_margin * alpha_max");
  w.attr(n, "omega_max", l.omega_max, "rad/m", "bound on |steering rate omega| per metre of truck travel");
  w.attr(n, "u_max", l.u_max, "rad/m^2", "bound on |steering acceleration u|");
  const std::pair<const char*, const model::BodyRect*> bodies[] = {
      {"trailer", &v.footprint.trailer}, {"dolly", &v.footprint.dolly}, {"truck", &v.footprint.truck}};
  for (const auto& [body, r] : bodies) {
    const std::string b = std::string("footprint_") + body;
    const std::string frame = std::string(" of the ") + body + " rectangle in its body frame (x forward from its axle)";
    w.attr(n, b + "_x_min", r->x_min, "m", "rear edge" + frame);
    w.attr(n, b + "_x_max", r->x_max, "m", "front edge" + frame);
    w.attr(n, b + "_width", r->width, "m", "width (y within +-width/2)" + frame);
  }
}

void writeLattice(const h5::Writer& w, const Node& root, const LatticeInfo& l) {
  h5::Group g = w.group(root, "lattice", "the state lattice: grid, headings Theta, equilibrium steering angles Phi");
  const Node n{g.get(), "/lattice"};
  w.attr(n, "resolution_m", l.resolution_m, "m", "grid spacing r of x3 and y3");
  const hsize_t H = l.heading_vectors.size(), A = l.alpha_e.size();
  std::vector<int32_t> vec;
  for (const model::GridVec& v : l.heading_vectors) {
    vec.push_back(v.x);
    vec.push_back(v.y);
  }
  w.dataset(n, "heading_vectors", vec, {H, 2}, "cells", "heading k points along the integer grid vector (x, y)");
  w.dataset(n, "heading_angles", l.heading_angles, {H}, "rad", "theta3 of heading k: atan2(y, x), in (-pi, pi]");
  w.dataset(n, "alpha_e", l.alpha_e, {A}, "rad", "equilibrium steering angles, ascending");
  w.dataset(n, "beta3e", l.beta3e, {A}, "rad", "equilibrium trailer-dolly angle for alpha_e[a]");
  w.dataset(n, "beta2e", l.beta2e, {A}, "rad", "equilibrium dolly-truck angle for alpha_e[a]");
}

void writeCost(const h5::Writer& w, const Node& root, const CostParams& c) {
  h5::Group g = w.group(root, "cost", "what a planner adds up; primitive costs are in /primitives/cost");
  const Node n{g.get(), "/cost"};
  w.attr(n, "backward_factor", c.backward_factor, "1", "cost per metre of trailer path backward / forward");
  w.attr(n, "direction_switch_cost", c.direction_switch_cost, "m",
         "added by the planner between consecutive primitives of opposite direction");
}

template <typename T, typename F>
std::vector<T> column(const std::vector<Primitive>& ps, F f) {
  std::vector<T> v;
  v.reserve(ps.size());
  for (const Primitive& p : ps) v.push_back(static_cast<T>(f(p)));
  return v;
}

template <typename T, typename F>
std::vector<T> ocpColumn(const std::vector<OcpRecord>& os, F f) {
  std::vector<T> v;
  v.reserve(os.size());
  for (const OcpRecord& o : os) v.push_back(static_cast<T>(f(o)));
  return v;
}

void writePrimitives(const h5::Writer& w, const Node& root, const std::vector<Primitive>& ps) {
  h5::Group g = w.group(root, "primitives",
                        "motion primitives, one row per primitive in every column; position invariant");
  const Node n{g.get(), "/primitives"};
  const hsize_t P = ps.size();
  const std::string idx = "index into /lattice/";
  w.dataset(n, "start_heading", column<int32_t>(ps, [](auto& p) { return p.start_heading; }), {P}, "1", idx + "heading_angles of the start state");
  w.dataset(n, "start_alpha", column<int32_t>(ps, [](auto& p) { return p.start_alpha; }), {P}, "1", idx + "alpha_e of the start state");
  w.dataset(n, "end_heading", column<int32_t>(ps, [](auto& p) { return p.end_heading; }), {P}, "1", idx + "heading_angles of the end state");
  w.dataset(n, "end_alpha", column<int32_t>(ps, [](auto& p) { return p.end_alpha; }), {P}, "1", idx + "alpha_e of the end state");
  w.dataset(n, "dx", column<int32_t>(ps, [](auto& p) { return p.dx; }), {P}, "cells", "end x minus start x");
  w.dataset(n, "dy", column<int32_t>(ps, [](auto& p) { return p.dy; }), {P}, "cells", "end y minus start y");
  {
    h5::Datatype dir = layout::enumType(layout::directionMembers());
    if (!dir.valid()) w.fail("/primitives/direction", "cannot create the direction enum type");
    const auto v = column<int8_t>(ps, [](auto& p) { return static_cast<int8_t>(p.direction); });
    w.dataset(n, "direction", v.data(), {P}, dir.get(), dir.get(), "1", "sign of v: backward = -1, forward = 1");
  }
  w.dataset(n, "level", column<int8_t>(ps, [](auto& p) { return p.level; }), {P}, "1", "complexity level, 0 = the roomiest");
  w.dataset(n, "T", column<double>(ps, [](auto& p) { return p.T; }), {P}, "m", "duration in metres of truck travel (|v| = 1)");
  w.dataset(n, "length_m", column<double>(ps, [](auto& p) { return p.length_m; }), {P}, "m", "trailer rear-axle path length");
  w.dataset(n, "cost", column<double>(ps, [](auto& p) { return p.cost; }), {P}, "m",
            "g(p) = length_m, times /cost@backward_factor when backward");
  w.dataset(n, "ocp", column<int32_t>(ps, [](auto& p) { return p.ocp; }), {P}, "1",
            "row of /ocps this primitive was made from, -1 = none");
  w.dataset(n, "symmetry", column<int8_t>(ps, [](auto& p) { return p.symmetry; }), {P}, "1",
            "element of the grid symmetry group D4 (0-3: rotation by 90 deg * s, 4-7: same after y -> -y) mapping the OCP's solution here");
  w.dataset(n, "verify_pos_err_m", column<double>(ps, [](auto& p) { return p.verify_pos_err_m; }), {P}, "m",
            "end position error after independent re-integration");
  w.dataset(n, "verify_ang_err_rad", column<double>(ps, [](auto& p) { return p.verify_ang_err_rad; }), {P}, "rad",
            "largest end angle error after independent re-integration");
  w.dataset(n, "reduced_away", column<uint8_t>(ps, [](auto& p) { return p.reduced_away ? 1 : 0; }), {P}, "1",
            "1 = removed by the reduction of Section IV-B (kept for traceability; planners skip it)");
  std::vector<uint64_t> rb_offset{0};
  std::vector<int32_t> rb;
  for (const Primitive& p : ps) {
    rb.insert(rb.end(), p.replaced_by.begin(), p.replaced_by.end());
    rb_offset.push_back(rb.size());
  }
  w.dataset(n, "replaced_by_offset", rb_offset, {P + 1}, "1",
            "replacement of primitive i is replaced_by[replaced_by_offset[i] .. replaced_by_offset[i+1]-1]");
  w.dataset(n, "replaced_by", rb, {rb.size()}, "1",
            "rows of /primitives: the kept primitives chaining a reduced primitive's transition (Section IV-B)");

  std::vector<uint64_t> offset{0};
  std::vector<double> t, states, u;
  for (const Primitive& p : ps) {
    t.insert(t.end(), p.t.begin(), p.t.end());
    states.insert(states.end(), p.states.begin(), p.states.end());
    u.insert(u.end(), p.u.begin(), p.u.end());
    offset.push_back(t.size());
  }
  const hsize_t S = t.size();
  w.dataset(n, "traj_offset", offset, {P + 1}, "1",
            "samples of primitive i are rows traj_offset[i] .. traj_offset[i+1]-1 of traj_t, traj_states, traj_u");
  w.dataset(n, "traj_t", t, {S}, "m", "time = metres of truck travel since the primitive's start", true);
  h5::Dataset ds = w.dataset(n, "traj_states", states, {S, 7}, "see column_units",
                             "state per sample in the start state's frame translated to the origin (theta3 world-oriented)",
                             true);
  const Node dn{ds.get(), "/primitives/traj_states"};
  w.rawText(dn, "columns", layout::kStateColumns);
  w.rawText(dn, "column_units", layout::kStateUnits);
  w.dataset(n, "traj_u", u, {S}, "rad/m^2", "control: steering acceleration", true);
}

void writeOcps(const h5::Writer& w, const Node& root, const std::vector<OcpRecord>& os) {
  h5::Group g = w.group(root, "ocps", "every attempted optimal-control problem (forward TPBVP from a canonical state)");
  const Node n{g.get(), "/ocps"};
  const hsize_t N = os.size();
  const std::string idx = "index into /lattice/";
  w.dataset(n, "start_heading", ocpColumn<int32_t>(os, [](auto& o) { return o.start_heading; }), {N}, "1", idx + "heading_angles");
  w.dataset(n, "start_alpha", ocpColumn<int32_t>(os, [](auto& o) { return o.start_alpha; }), {N}, "1", idx + "alpha_e");
  w.dataset(n, "end_heading", ocpColumn<int32_t>(os, [](auto& o) { return o.end_heading; }), {N}, "1", idx + "heading_angles");
  w.dataset(n, "end_alpha", ocpColumn<int32_t>(os, [](auto& o) { return o.end_alpha; }), {N}, "1", idx + "alpha_e");
  w.dataset(n, "dx", ocpColumn<int32_t>(os, [](auto& o) { return o.dx; }), {N}, "cells", "target displacement x");
  w.dataset(n, "dy", ocpColumn<int32_t>(os, [](auto& o) { return o.dy; }), {N}, "cells", "target displacement y");
  w.dataset(n, "level", ocpColumn<int8_t>(os, [](auto& o) { return o.level; }), {N}, "1", "complexity level");
  {
    h5::Datatype st = layout::enumType(layout::statusMembers());
    if (!st.valid()) w.fail("/ocps/status", "cannot create the status enum type");
    const auto v = ocpColumn<int8_t>(os, [](auto& o) { return static_cast<int8_t>(o.status); });
    w.dataset(n, "status", v.data(), {N}, st.get(), st.get(), "1",
              "solved, infeasible, failed, timeout, crashed, rejected (see the enum type)");
  }
  w.dataset(n, "ipopt_status", ocpColumn<int32_t>(os, [](auto& o) { return o.ipopt_status; }), {N}, "1",
            "Ipopt ApplicationReturnStatus");
  w.dataset(n, "iterations", ocpColumn<int32_t>(os, [](auto& o) { return o.iterations; }), {N}, "1", "Ipopt iterations");
  w.dataset(n, "objective", ocpColumn<double>(os, [](auto& o) { return o.objective; }), {N}, "rad^2/m",
            "integral of 10 omega^2 + u^2 over truck travel (plus any configured time weight)");
}

void writeProvenance(const h5::Writer& w, const Node& root, const Provenance& p, const std::vector<OcpRecord>& os) {
  h5::Group g = w.group(root, "provenance",
                        "where the library came from; the only part that differs between runs of the same config");
  const Node n{g.get(), "/provenance"};
  w.attrText(n, "config_sha256", p.config_sha256, "hex SHA-256 of config_text");
  w.attrText(n, "factory_version", p.factory_version, "git describe of the factory");
  w.attrText(n, "ipopt_version", p.ipopt_version, "Ipopt version used");
  w.attrText(n, "hdf5_version", p.hdf5_version, "HDF5 version used by the factory");
  w.attrText(n, "eigen_version", p.eigen_version, "Eigen version used");
  w.attrText(n, "tbb_version", p.tbb_version, "TBB version used");
  w.attrText(n, "host", p.host, "machine the factory ran on");
  w.attrText(n, "start_time", p.start_time, "factory start, ISO 8601 UTC");
  w.attrText(n, "end_time", p.end_time, "factory end, ISO 8601 UTC");
  w.attr(n, "workers", p.workers, "1", "number of solver workers");
  w.attr(n, "attempted", p.attempted, "1", "OCPs attempted");
  w.attr(n, "solved", p.solved, "1", "OCPs solved");
  w.attr(n, "failed", p.failed, "1", "OCPs failed");
  w.attr(n, "rejected", p.rejected, "1", "OCPs rejected by verification");
  w.textDataset(n, "config_text", p.config_text, "the full resolved factory config, YAML");
  w.textDataset(n, "solver_options", p.solver_options, "Ipopt options used, one 'name value' per line");
  w.dataset(n, "ocp_solve_time_s", ocpColumn<double>(os, [](auto& o) { return o.solve_time_s; }), {os.size()}, "s",
            "wall time of /ocps row i (timing, not reproducible); NaN = unknown");
}

void writeHeuristic(const h5::Writer& w, const Node& root, const HeuristicTable& h, const LatticeInfo& l) {
  h5::Group g = w.group(root, "heuristic", "free-space cost-to-go table (HLUT) for A*");
  const Node n{g.get(), "/heuristic"};
  w.attr(n, "radius_cells", h.radius_cells, "cells", "table covers |dx|, |dy| <= R; W = 2R + 1");
  w.attr(n, "cost_cap_m", h.cost_cap_m, "m", "entries hold min(true free-space cost, cost_cap_m); 0 = unknown");
  const hsize_t K = h.start_heading.size(), W = 2 * static_cast<hsize_t>(h.radius_cells) + 1;
  const hsize_t HA = static_cast<hsize_t>(l.headingCount()) * static_cast<hsize_t>(l.alphaCount());
  w.dataset(n, "start_heading", h.start_heading, {K}, "1", "start heading index of slab k");
  w.dataset(n, "start_alpha", h.start_alpha, {K}, "1", "start alpha index of slab k");
  w.dataset(n, "cost", h.valueBytes(), {K, HA, W * W}, h5::TypeOf<float>::file(), h5::TypeOf<float>::mem(), "m",  // held or mapped
            "cost[k][end_heading * A + end_alpha][(dy + R) * W + (dx + R)]; +inf = unreachable within R", true);
}

void writeContents(const h5::Writer& w, hid_t file, const Library& lib) {
  const Node root{file, "/"};
  w.attrText(root, "format", layout::kFormatTag, "identifies a g2t motion-primitive library");
  w.attr(root, "schema_version", static_cast<int32_t>(kSchemaVersion), "1",
         "layout version; readers refuse other versions");
  writeVehicle(w, root, lib.vehicle);
  writeLattice(w, root, lib.lattice);
  writeCost(w, root, lib.cost);
  writePrimitives(w, root, lib.primitives);
  writeOcps(w, root, lib.ocps);
  writeProvenance(w, root, lib.provenance, lib.ocps);
  if (lib.heuristic) writeHeuristic(w, root, *lib.heuristic, lib.lattice);
  if (lib.footprints) detail::writeFootprints(w, root, *lib.footprints);
  if (lib.bounds) detail::writeBounds(w, root, *lib.bounds);
}

/// The core driver's memory (file image callbacks): HDF5 allocates and grows its in-memory file here, and
/// the buffer it releases when the file is *closed* is kept - the file exactly as HDF5 would have written
/// it to disk, superblock final (unlike H5Fget_file_image of the open file, whose superblock-v2 checksum
/// HDF5 1.10.8 gets wrong). Only the core driver's own buffer passes through (no initial image is set).
struct Image {
  char* mem = nullptr;      ///< the driver's current buffer (ours once the file is closed)
  std::size_t size = 0;     ///< its allocated size (rounded up to the driver's increment)
  bool closed = false;
  ~Image() { std::free(mem); }

  static void* allocate(std::size_t size, H5FD_file_image_op_t, void* udata) {
    return track(static_cast<Image*>(udata), std::malloc(size), size);
  }
  static void* copy(void* dest, const void* src, std::size_t size, H5FD_file_image_op_t, void*) {
    return std::memcpy(dest, src, size);
  }
  static void* resize(void* ptr, std::size_t size, H5FD_file_image_op_t, void* udata) {
    Image* im = static_cast<Image*>(udata);
    void* p = std::realloc(ptr, size);
    if (p == nullptr) return nullptr;  // HDF5 keeps `ptr` and fails the write
    if (ptr == im->mem) im->mem = nullptr;
    return track(im, p, size);
  }
  static herr_t release(void* ptr, H5FD_file_image_op_t op, void* udata) {
    Image* im = static_cast<Image*>(udata);
    if (ptr != nullptr && ptr == im->mem && op == H5FD_FILE_IMAGE_OP_FILE_CLOSE) {
      im->closed = true;  // keep it: the closed file
      return 0;
    }
    if (ptr == im->mem) im->mem = nullptr;
    std::free(ptr);
    return 0;
  }
  static void* sameData(void* udata) { return udata; }
  static herr_t noFree(void*) { return 0; }

 private:
  static void* track(Image* im, void* p, std::size_t size) {
    if (p != nullptr) {
      im->mem = static_cast<char*>(p);
      im->size = size;
    }
    return p;
  }
};

/// The length of the closed file in `im`: the end-of-file address of its version-2 superblock (at the
/// user block's end; HDF5 file format specification: signature, version, offset and length sizes, flags,
/// base, extension, end-of-file and root addresses, checksum).
std::size_t fileLength(const h5::Writer& w, const Image& im) {
  const std::size_t sb = detail::kSealBytes;
  const unsigned char* p = reinterpret_cast<const unsigned char*>(im.mem) + sb;
  if (im.size < sb + 48 || std::memcmp(p, "\x89HDF\r\n\x1a\n", 8) != 0 || p[8] != 2 || p[9] != 8) {
    w.fail("/", "HDF5 did not leave a version-2 superblock with 8-byte addresses after the user block");
  }
  std::uint64_t eof = 0;
  for (int k = 7; k >= 0; --k) eof = (eof << 8) | p[28 + k];
  if (eof < sb + 48 || eof > im.size) w.fail("/", "the superblock's end-of-file address is outside HDF5's buffer");
  return static_cast<std::size_t>(eof);
}

/// Builds the file in memory (HDF5's core driver, no backing store) in the checksummed format with a
/// 512-byte user block and closes it; returns the closed file's length in `im`. HDF5 never touches the
/// disk: a full disk fails in the one atomic writer (with HDF5 writing, a failed write at close left it to
/// crash at process exit, issue 13 item 1).
std::size_t buildFile(const h5::Writer& w, const Library& lib, Image& im) {
  h5::Plist fcpl = w.fileCreationPlist();
  w.check(H5Pset_userblock(fcpl.get(), detail::kSealBytes), "/", "cannot reserve the 512-byte user block for the seal");
  h5::Plist fapl(w.check(H5Pcreate(H5P_FILE_ACCESS), "/", "cannot create a file access property list"));
  // SEMI: closing fails loudly if any object were still open (it never should be).
  w.check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI), "/", "cannot set the close degree");
  w.check(H5Pset_libver_bounds(fapl.get(), layout::kLibverLow, layout::kLibverHigh), "/",
          "cannot select the checksummed (1.8) file format");
  w.check(H5Pset_fapl_core(fapl.get(), 1 << 20, /*backing_store=*/0), "/", "cannot select the in-memory driver");
  H5FD_file_image_callbacks_t cb{&Image::allocate, &Image::copy,     &Image::resize, &Image::release,
                                 &Image::sameData, &Image::noFree, &im};
  w.check(H5Pset_file_image_callbacks(fapl.get(), &cb), "/", "cannot set the file image callbacks");
  static std::atomic<unsigned> counter{0};
  const std::string name = "g2t-image-" + std::to_string(counter++);  // never created on disk
  h5::File f(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  if (!f.valid()) w.fail("/", "cannot create the in-memory file");
  writeContents(w, f.get(), lib);
  w.check(f.close(), "/", "cannot close the in-memory file");
  if (!im.closed) w.fail("/", "HDF5 did not hand over the closed in-memory file");
  return fileLength(w, im);
}

}  // namespace

void writeLibrary(const Library& lib, const std::string& path, const WriteOptions& options) {
  if (path.empty()) throw FormatError(path, "/", "the output path is empty");
  if (options.deflate_level < 0 || options.deflate_level > 9) {
    throw FormatError(path, "/", "deflate_level " + std::to_string(options.deflate_level) + " is not in 0..9");
  }
  if (lib.samples_on_demand) {
    throw FormatError(path, "/primitives", "the library's trajectories are read on demand (ReadOptions::samples_on_demand); "
                                           "read it with its samples to write it");
  }
  validateLibrary(lib, path);
  Image im;
  std::size_t length = 0;
  {
    h5::Session session;
    length = buildFile(h5::Writer(path, options.deflate_level), lib, im);
  }
  // The seal (seal.hpp) into the 512-byte user block, over the bytes after it.
  const std::string seal = detail::sealFor(std::string_view(im.mem + detail::kSealBytes, length - detail::kSealBytes));
  std::memcpy(im.mem, seal.data(), detail::kSealBytes);
  try {
    common::writeFileAtomically(path, std::string_view(im.mem, length));
  } catch (const common::FileError& e) {
    const std::string msg = e.what();  // "<path>: <problem>"
    throw FormatError(path, "/", msg.rfind(path + ": ", 0) == 0 ? msg.substr(path.size() + 2) : msg);
  }
}

}  // namespace g2t::schema

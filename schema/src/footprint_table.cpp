// The optional /footprints group: a precomputed swept-footprint table (schema/README.md).
#include "footprint_table.hpp"

#include <algorithm>

#include "g2t/schema/format_error.hpp"
#include "table_hash.hpp"

namespace g2t::schema::detail {
namespace {

using h5::Data;
using h5::Node;

template <typename T, typename F>
std::vector<T> column(const std::vector<FootprintBlock>& b, F f) {
  std::vector<T> v(b.size());
  std::transform(b.begin(), b.end(), v.begin(), f);
  return v;
}

}  // namespace

uint64_t footprintChecksum(const FootprintTable& t) {
  TableHash h;
  h.add(static_cast<uint64_t>(t.version));
  h.add(t.key);
  uint64_t res = 0;
  static_assert(sizeof res == sizeof t.map_resolution_m);
  std::copy_n(reinterpret_cast<const unsigned char*>(&t.map_resolution_m), sizeof res, reinterpret_cast<unsigned char*>(&res));
  h.add(res);
  h.add(static_cast<uint64_t>(t.block_cells));
  h.add(t.total_cells);
  h.add(t.reused_motions);
  h.add(t.runs.size());
  for (const FootprintRun& r : t.runs) {
    h.add((static_cast<uint64_t>(static_cast<uint16_t>(r.dy)) << 32) |
          (static_cast<uint64_t>(static_cast<uint16_t>(r.dx_begin)) << 16) | static_cast<uint16_t>(r.dx_end));
  }
  h.add(t.blocks.size());
  for (const FootprintBlock& b : t.blocks) {
    h.add((static_cast<uint64_t>(static_cast<uint16_t>(b.cx)) << 48) |
          (static_cast<uint64_t>(static_cast<uint16_t>(b.cy)) << 32) | static_cast<uint32_t>(b.r2));
    h.add((static_cast<uint64_t>(b.run_begin) << 32) | (static_cast<uint64_t>(b.run_count) << 16) |
          static_cast<uint16_t>(b.dx_begin));
  }
  for (const auto* v : {&t.run_offset, &t.block_offset}) {
    h.add(v->size());
    for (uint32_t x : *v) h.add(static_cast<uint64_t>(x));
  }
  h.add(t.box.size());
  for (const CellBox& b : t.box) {
    h.add((static_cast<uint64_t>(static_cast<uint32_t>(b.min_dx)) << 32) | static_cast<uint32_t>(b.max_dx));
    h.add((static_cast<uint64_t>(static_cast<uint32_t>(b.min_dy)) << 32) | static_cast<uint32_t>(b.max_dy));
  }
  return h.h;
}

void writeFootprints(const h5::Writer& w, const Node& root, const FootprintTable& t) {
  static_assert(sizeof(FootprintRun) == 3 * sizeof(int16_t) && sizeof(CellBox) == 4 * sizeof(int32_t));
  h5::Group g = w.group(root, "footprints", "precomputed swept-footprint table of the runtime (optional)");
  const Node n{g.get(), "/footprints"};
  w.attr(n, "version", t.version, "1", "the runtime's footprint-table layout version");
  w.attr(n, "key", t.key, "1", "hash of every input of the table, as the runtime computes it");
  w.attr(n, "checksum", footprintChecksum(t), "1", "hash of the group's values (readers check it)");
  w.attr(n, "map_resolution_m", t.map_resolution_m, "m", "checker cell size c the table is for");
  w.attr(n, "block_cells", t.block_cells, "cells", "block size B");
  w.attr(n, "total_cells", t.total_cells, "cells", "cells represented by all footprints");
  w.attr(n, "reused_motions", t.reused_motions, "1", "motions mapped from a symmetric one");
  const hsize_t R = t.runs.size(), B = t.blocks.size(), F = t.box.size();
  w.dataset(n, "runs", t.runs.data(), {R, 3}, H5T_STD_I16LE, H5T_NATIVE_INT16, "cells", "row runs: dy, dx_begin, dx_end");
  w.dataset(n, "block_cx", column<int16_t>(t.blocks, [](const FootprintBlock& b) { return b.cx; }), {B}, "cells", "block centre dx");
  w.dataset(n, "block_cy", column<int16_t>(t.blocks, [](const FootprintBlock& b) { return b.cy; }), {B}, "cells", "block centre dy");
  w.dataset(n, "block_r2", column<int32_t>(t.blocks, [](const FootprintBlock& b) { return b.r2; }), {B}, "cells^2",
            "largest squared distance from the centre to a cell of the block");
  w.dataset(n, "block_run_begin", column<uint32_t>(t.blocks, [](const FootprintBlock& b) { return b.run_begin; }), {B},
            "1", "first run of the block (row of runs)");
  w.dataset(n, "block_run_count", column<uint16_t>(t.blocks, [](const FootprintBlock& b) { return b.run_count; }), {B},
            "1", "runs of the block");
  w.dataset(n, "block_dx_begin", column<int16_t>(t.blocks, [](const FootprintBlock& b) { return b.dx_begin; }), {B},
            "cells", "first column of the block");
  w.dataset(n, "run_offset", t.run_offset, {F + 1}, "1", "runs of footprint f: rows run_offset[f] .. run_offset[f+1]-1");
  w.dataset(n, "block_offset", t.block_offset, {F + 1}, "1", "blocks of footprint f");
  w.dataset(n, "box", t.box.data(), {F, 4}, H5T_STD_I32LE, H5T_NATIVE_INT32, "cells",
            "extent of footprint f: min_dx, max_dx, min_dy, max_dy (inclusive)");
}

std::optional<FootprintTable> readFootprints(const h5::Reader& r, const Node& root, bool load) {
  if (!r.has(root, "footprints")) return std::nullopt;
  h5::Group g = r.group(root, "footprints");
  const Node n{g.get(), "/footprints"};
  FootprintTable t;
  t.version = r.attr<int32_t>(n, "version");
  t.key = r.attr<uint64_t>(n, "key");
  const uint64_t checksum = r.attr<uint64_t>(n, "checksum");
  t.map_resolution_m = r.attr<double>(n, "map_resolution_m");
  t.block_cells = r.attr<int32_t>(n, "block_cells");
  t.total_cells = r.attr<uint64_t>(n, "total_cells");
  t.reused_motions = r.attr<uint64_t>(n, "reused_motions");
  Data runs = r.open<int16_t>(n, "runs", 2);
  const hsize_t R = runs.dims[0];
  r.requireDims(runs, {R, 3}, "dy, dx_begin, dx_end per run");
  Data box = r.open<int32_t>(n, "box", 2);
  const hsize_t F = box.dims[0];
  r.requireDims(box, {F, 4}, "min_dx, max_dx, min_dy, max_dy per footprint");
  Data cx = r.open<int16_t>(n, "block_cx", 1);
  const hsize_t B = cx.dims[0];
  const std::string why = "one per block, as /footprints/block_cx";
  Data cy = r.open<int16_t>(n, "block_cy", 1), r2 = r.open<int32_t>(n, "block_r2", 1);
  Data rb = r.open<uint32_t>(n, "block_run_begin", 1), rc = r.open<uint16_t>(n, "block_run_count", 1);
  Data dx = r.open<int16_t>(n, "block_dx_begin", 1);
  for (const Data* d : {&cy, &r2, &rb, &rc, &dx}) r.requireDims(*d, {B}, why);
  Data ro = r.open<uint32_t>(n, "run_offset", 1), bo = r.open<uint32_t>(n, "block_offset", 1);
  r.requireDims(ro, {F + 1}, "one per footprint + 1");
  r.requireDims(bo, {F + 1}, "one per footprint + 1");
  if (!load) return std::nullopt;
  h5::resizeLarge(t.runs, R);
  r.read(runs, H5T_NATIVE_INT16, t.runs.data());
  t.box.resize(F);
  r.read(box, H5T_NATIVE_INT32, t.box.data());
  h5::resizeLarge(t.blocks, B);
  // One column at a time into the blocks (a column's copy is the only temporary).
  auto scatter = [&](const Data& d, auto member) {
    using T = std::remove_reference_t<decltype(t.blocks[0].*member)>;
    const std::vector<T> v = r.read<T>(d);
    for (std::size_t i = 0; i < v.size(); ++i) t.blocks[i].*member = v[i];
  };
  scatter(cx, &FootprintBlock::cx);
  scatter(cy, &FootprintBlock::cy);
  scatter(r2, &FootprintBlock::r2);
  scatter(rb, &FootprintBlock::run_begin);
  scatter(rc, &FootprintBlock::run_count);
  scatter(dx, &FootprintBlock::dx_begin);
  t.run_offset = r.read<uint32_t>(ro);
  t.block_offset = r.read<uint32_t>(bo);
  if (footprintChecksum(t) != checksum) {
    r.fail("/footprints@checksum", "does not match the group's values (damaged or edited file)");
  }
  return t;
}

void checkFootprints(const Library& lib, const FootprintTable& t, const std::string& file) {
  auto fail = [&](const std::string& object, const std::string& problem) { throw FormatError(file, object, problem); };
  if (t.version < 1) fail("/footprints@version", "value " + std::to_string(t.version) + " must be >= 1");
  if (!(t.map_resolution_m > 0.0 && t.map_resolution_m <= 1e3)) fail("/footprints@map_resolution_m", "must be in (0, 1000] m");
  if (t.block_cells < 1 || t.block_cells > 64) fail("/footprints@block_cells", "must be in [1, 64]");
  std::size_t kept = 0;
  for (const Primitive& p : lib.primitives) kept += p.reduced_away ? 0 : 1;
  const std::size_t F = kept + static_cast<std::size_t>(lib.lattice.headingCount()) * lib.lattice.alphaCount();
  if (t.box.size() != F) {
    fail("/footprints/box", std::to_string(t.box.size()) + " footprints, expected one per kept primitive and per (heading, alpha): " +
                                std::to_string(F));
  }
  auto offsets = [&](const std::vector<uint32_t>& o, std::size_t total, const char* name) {
    const std::string obj = std::string("/footprints/") + name;
    if (o.size() != F + 1) fail(obj, std::to_string(o.size()) + " offsets, expected " + std::to_string(F + 1));
    if (o[0] != 0) fail(obj + "[0]", "must be 0");
    for (std::size_t f = 1; f <= F; ++f) {
      if (o[f] < o[f - 1]) fail(obj + "[" + std::to_string(f) + "]", "offsets must not decrease");
    }
    if (o[F] != total) fail(obj + "[" + std::to_string(F) + "]", "last offset must equal the " + std::to_string(total) + " entries");
  };
  offsets(t.run_offset, t.runs.size(), "run_offset");
  offsets(t.block_offset, t.blocks.size(), "block_offset");
  for (std::size_t i = 0; i < t.runs.size(); ++i) {
    if (t.runs[i].dx_end <= t.runs[i].dx_begin) fail("/footprints/runs[" + std::to_string(i) + "]", "empty or reversed run");
  }
  for (std::size_t i = 0; i < t.blocks.size(); ++i) {
    const FootprintBlock& b = t.blocks[i];
    if (b.r2 < 0 || static_cast<uint64_t>(b.run_begin) + b.run_count > t.runs.size()) {
      fail("/footprints/block_run_begin[" + std::to_string(i) + "]", "block runs outside /footprints/runs or negative r2");
    }
  }
  // Every run of a footprint inside its box, every block's runs inside its footprint's runs: a checker
  // that trusts the box (no bounds tests inside the map) never reads outside it.
  for (std::size_t f = 0; f < F; ++f) {
    const CellBox& b = t.box[f];
    for (uint32_t i = t.run_offset[f]; i < t.run_offset[f + 1]; ++i) {
      const FootprintRun& run = t.runs[i];
      if (run.dy < b.min_dy || run.dy > b.max_dy || run.dx_begin < b.min_dx || run.dx_end - 1 > b.max_dx) {
        fail("/footprints/runs[" + std::to_string(i) + "]", "outside the box of footprint " + std::to_string(f));
      }
    }
    for (uint32_t i = t.block_offset[f]; i < t.block_offset[f + 1]; ++i) {
      const FootprintBlock& k = t.blocks[i];
      if (k.run_begin < t.run_offset[f] || static_cast<uint64_t>(k.run_begin) + k.run_count > t.run_offset[f + 1]) {
        fail("/footprints/block_run_begin[" + std::to_string(i) + "]", "runs outside footprint " + std::to_string(f));
      }
    }
  }
}

}  // namespace g2t::schema::detail

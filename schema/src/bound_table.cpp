// The optional /bounds group: the heuristic's precomputed per-library bound tables (schema/README.md).
#include "bound_table.hpp"

#include <cmath>
#include <cstring>

#include "g2t/schema/format_error.hpp"
#include "table_hash.hpp"

namespace g2t::schema::detail {
namespace {

using h5::Data;
using h5::Node;

std::size_t classes(const LatticeInfo& l) {
  return static_cast<std::size_t>(l.headingCount()) * static_cast<std::size_t>(l.alphaCount());
}

}  // namespace

uint64_t boundChecksum(const BoundTable& t) {
  TableHash h;
  h.add(static_cast<uint64_t>(static_cast<uint32_t>(t.version)));
  h.add(t.key);
  h.add(t.heading_rate);
  h.add(static_cast<uint64_t>(static_cast<uint32_t>(t.directions)));
  h.add(static_cast<uint64_t>(static_cast<uint32_t>(t.lateral_offset_cells)));
  h.add(static_cast<uint64_t>(static_cast<uint32_t>(t.lateral_tables)));
  h.add(t.directional);
  h.add(t.lateral);
  return h.h;
}

void writeBounds(const h5::Writer& w, const Node& root, const BoundTable& t) {
  h5::Group g = w.group(root, "bounds", "precomputed per-library heuristic bound tables of the runtime (optional)");
  const Node n{g.get(), "/bounds"};
  w.attr(n, "version", t.version, "1", "the runtime's bound-table layout version");
  w.attr(n, "key", t.key, "1", "hash of every input of the tables, as the runtime computes it");
  w.attr(n, "checksum", boundChecksum(t), "1", "hash of the group's values (readers check it)");
  w.attr(n, "heading_rate", t.heading_rate, "rad/m", "kappa_max: largest total trailer heading change per metre of a kept primitive");
  w.attr(n, "directions", t.directions, "1", "K: directions of the directional bound (0: none)");
  w.attr(n, "lateral_offset_cells", t.lateral_offset_cells, "cells", "P: cross-offset cap of the lateral bound (0: none)");
  w.attr(n, "lateral_tables", t.lateral_tables, "1", "lateral tables: 1 (rotation-symmetric set) or 4 (0: none)");
  w.dataset(n, "directional", t.directional, {static_cast<hsize_t>(t.directional.size())}, "m",
            "D_u[start][last][goal][arrival][k] (start, goal = heading * A + alpha; last, arrival 0 any / 1 forward / "
            "2 backward), rounded down to float32");
  w.dataset(n, "lateral", t.lateral, {static_cast<hsize_t>(t.lateral.size())}, "m",
            "D[table][start][last][goal][offset + P], rounded down to float32");
}

std::optional<BoundTable> readBounds(const h5::Reader& r, const Node& root, const LatticeInfo& l, bool load) {
  if (!r.has(root, "bounds")) return std::nullopt;
  h5::Group g = r.group(root, "bounds");
  const Node n{g.get(), "/bounds"};
  BoundTable t;
  t.version = r.attr<int32_t>(n, "version");
  t.key = r.attr<uint64_t>(n, "key");
  const uint64_t checksum = r.attr<uint64_t>(n, "checksum");
  t.heading_rate = r.attr<double>(n, "heading_rate");
  t.directions = r.attr<int32_t>(n, "directions");
  t.lateral_offset_cells = r.attr<int32_t>(n, "lateral_offset_cells");
  t.lateral_tables = r.attr<int32_t>(n, "lateral_tables");
  if (t.directions < 0 || t.directions > 1024) r.fail("/bounds@directions", "must be in [0, 1024]");
  if (t.lateral_offset_cells < 0 || t.lateral_offset_cells > 4096) r.fail("/bounds@lateral_offset_cells", "must be in [0, 4096]");
  if (t.lateral_tables != 0 && t.lateral_tables != 1 && t.lateral_tables != 4) r.fail("/bounds@lateral_tables", "must be 0, 1 or 4");
  const hsize_t S = classes(l);
  Data d = r.open<float>(n, "directional", 1);
  r.requireDims(d, {S * 3 * S * 3 * static_cast<hsize_t>(t.directions)}, "S x 3 x S x 3 x K values (S = headings x alphas)");
  Data la = r.open<float>(n, "lateral", 1);
  r.requireDims(la, {static_cast<hsize_t>(t.lateral_tables) * S * 3 * S * (2 * static_cast<hsize_t>(t.lateral_offset_cells) + 1)},
                "tables x S x 3 x S x (2P + 1) values");
  if (!load) return std::nullopt;
  t.directional = r.read<float>(d);
  t.lateral = r.read<float>(la);
  if (boundChecksum(t) != checksum) r.fail("/bounds@checksum", "does not match the group's values (damaged or edited file)");
  return t;
}

void checkBounds(const Library& lib, const BoundTable& t, const std::string& file) {
  auto fail = [&](const std::string& object, const std::string& problem) { throw FormatError(file, object, problem); };
  if (t.version < 1) fail("/bounds@version", "value " + std::to_string(t.version) + " must be >= 1");
  if (!(std::isfinite(t.heading_rate) && t.heading_rate >= 0.0)) fail("/bounds@heading_rate", "must be finite and >= 0");
  if (t.directions < 0 || t.directions > 1024) fail("/bounds@directions", "must be in [0, 1024]");
  if (t.lateral_offset_cells < 0 || t.lateral_offset_cells > 4096) fail("/bounds@lateral_offset_cells", "must be in [0, 4096]");
  if ((t.lateral_offset_cells == 0) != (t.lateral_tables == 0) ||
      (t.lateral_tables != 0 && t.lateral_tables != 1 && t.lateral_tables != 4)) {
    fail("/bounds@lateral_tables", "must be 1 or 4 with a lateral table (lateral_offset_cells > 0), else 0");
  }
  const std::size_t S = classes(lib.lattice);
  if (t.directional.size() != S * 3 * S * 3 * static_cast<std::size_t>(t.directions)) {
    fail("/bounds/directional", std::to_string(t.directional.size()) + " values, expected S x 3 x S x 3 x K = " +
                                    std::to_string(S * 9 * S * static_cast<std::size_t>(t.directions)));
  }
  const std::size_t lat = static_cast<std::size_t>(t.lateral_tables) * S * 3 * S * (2 * static_cast<std::size_t>(t.lateral_offset_cells) + 1);
  if (t.lateral.size() != lat) {
    fail("/bounds/lateral", std::to_string(t.lateral.size()) + " values, expected tables x S x 3 x S x (2P + 1) = " + std::to_string(lat));
  }
  for (const auto& [name, v] : {std::pair<const char*, const std::vector<float>*>{"/bounds/directional", &t.directional},
                                {"/bounds/lateral", &t.lateral}}) {
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (std::isnan((*v)[i]) || (*v)[i] < 0.0f) {
        fail(std::string(name) + "[" + std::to_string(i) + "]", "value is NaN or negative (unreachable is +inf)");
      }
    }
  }
}

}  // namespace g2t::schema::detail
